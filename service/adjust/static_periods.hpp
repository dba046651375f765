// Static periods: the spans where the vehicle stands still, found from the IMU and the DGPS
// together (a still DGPS track alone does not tell a vehicle turning in place, and still IMU
// data alone do not tell a smooth cruise).
//
// The IMU data are cut into windows of about 1 s. A window is static when
//  1. the DGPS track is still: the antenna speed (dgps_track.hpp) at every fix from 1 s before
//     the window to 1 s after it is below 0.2 m/s, and there is such a fix;
//  2. the IMU does not turn: the mean angular rate is within twice the earth rate (another
//     attitude) plus three times the a-priori gyro bias (its drift) plus three std of the mean
//     (from the window's own scatter) of the rest rate, the median mean rate of the windows
//     that pass 1 (a consumer gyro's bias of 0.2 deg/s is no turn);
//  3. the IMU does not move more than the vehicle at rest: the scatter (sum of the per-axis
//     variances) of the angular rate and of the specific force in the window is not larger
//     than the median scatter of the windows that pass 1, by an F test at 0.001 (the
//     log of an F(v1, v2) ratio is nearly normal with variance 2/v1 + 2/v2; Fisher's z,
//     Johnson, Kotz & Balakrishnan 1995 §27.5). The rest level is the data's, so the test
//     needs no noise figures: vibration of a running engine at rest is rest.
// Runs of at least two static windows form a period.
#pragma once

#include "service/nav/dgps_fix.hpp"
#include "service/nav/imu_sample.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace geotraj::adjust {

struct TimeSpan {
    int64_t begin_utime = 0;
    int64_t end_utime = 0;
};

// The static periods of the IMU data imu (time ordered) with the fixes dgps, in time order.
std::vector<TimeSpan> find_static_periods(std::span<const nav::ImuSample> imu, std::span<const nav::DgpsFix> dgps,
                                          double gyro_bias_prior_radps);

// The period t lies in (periods sorted and disjoint, as find_static_periods gives them), or null.
const TimeSpan *period_at(const std::vector<TimeSpan> &periods, int64_t t);

// True when t lies in one of the periods.
bool in_periods(const std::vector<TimeSpan> &periods, int64_t t);

} // namespace geotraj::adjust
