// What the IMU shows at rest: the mean specific force and angular rate over static periods
// (static_periods.hpp), whether that rate is the earth rate (gyros good enough to gyrocompass),
// and otherwise the gyro bias it shows.
//
// At rest the gyros measure the earth rate plus their bias, w_b = C_bn^T w_ie^n + b. Gyros far
// better than the earth rate (15 deg/h) show it: the component along the vertical (the mean
// specific force points up) is w_ie sin lat and the horizontal magnitude w_ie cos lat (Groves
// §5.6.2). A MEMS gyro's bias of hundreds of deg/h hides it, and then the mean rate less the
// vertical earth rate is the bias to within the horizontal earth rate (at most w_ie cos lat,
// heading-dependent): far better than a prior about zero of 100 deg/h.
#pragma once

#include "service/adjust/static_periods.hpp"
#include "service/nav/imu_sample.hpp"

#include <Eigen/Core>

#include <optional>
#include <span>
#include <vector>

namespace geotraj::adjust {

struct RestMeans {
    Eigen::Vector3d f_b = Eigen::Vector3d::Zero(); // mean specific force, body axes, m/s^2
    Eigen::Vector3d w_b = Eigen::Vector3d::Zero(); // mean angular rate w_ib^b, rad/s
    double w_std_radps = 0.0;                      // std of the mean rate (all axes), from the samples' own scatter
    double duration_s = 0.0;                       // of the samples used
};

// The means over the IMU samples (time ordered) whose intervals end inside the spans (sorted,
// disjoint), weighted by the sample intervals.
RestMeans rest_means(std::span<const nav::ImuSample> imu, const std::vector<TimeSpan> &spans);

// Whether the mean rate at rest is the earth rate at latitude lat_rad: its vertical component
// and its horizontal magnitude match within 0.2 w_ie (3 deg/h) plus 3 std of the mean. At 3 deg/h
// a heading error of about 11 deg / cos lat follows from gyrocompassing (Groves eq. 5.104).
bool shows_earth_rate(const RestMeans &rest, double lat_rad);

// The gyro bias a rest shows: the mean rate less the vertical earth rate, rad/s.
Eigen::Vector3d gyro_bias_at_rest(const RestMeans &rest, double lat_rad);

// The gyro bias the static periods show when none of them shows the earth rate (each is tested
// on its own: the horizontal earth rate in body axes turns with the heading, so periods at
// other headings would cancel it in a common mean): the periods' gyro_bias_at_rest weighted by
// their durations. None when there is no period or one shows the earth rate (the gyros are good).
std::optional<Eigen::Vector3d> poor_gyro_bias_at_rest(std::span<const nav::ImuSample> imu,
                                                      const std::vector<TimeSpan> &periods, double lat_rad);

} // namespace geotraj::adjust
