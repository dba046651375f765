// The input of one adjustment: the raw IMU samples and the DGPS fixes of a mission.
#pragma once

#include "service/adjust/static_periods.hpp"
#include "service/nav/dgps_fix.hpp"
#include "service/nav/imu_sample.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace geotraj::adjust {

struct AdjustInput {
    std::vector<nav::ImuSample> imu; // time-ordered raw increments
    std::vector<nav::DgpsFix> dgps;  // time-ordered antenna positions
    // Initial values of the first arc given by the user (e.g. from a previous solution),
    // replacing the alignment; its utime must be the start of the first IMU interval.
    std::optional<nav::NavState> initial_state;
};

// A stretch of time without IMU samples. Up to max_imu_gap_s it is bridged (the missing
// samples interpolated); a longer one breaks the data: the next sample starts a new arc with
// fresh initial values and no continuity tie to the arc before.
struct ImuGap {
    int64_t after_utime = 0; // last sample before the gap
    int64_t missing = 0;     // samples that were missing (bridged ones: interpolated)
    double duration_s = 0.0; // time without samples
    bool bridged = true;
};

// The extra error a bridge puts into the increments: the interpolated rates miss whatever
// the vehicle did during the gap (input_check.cpp says how much is assumed).
struct BridgeNoise {
    std::size_t imu_end = 0;  // one past the last interpolated sample
    int64_t begin_utime = 0;  // the last real sample before the gap
    int64_t end_utime = 0;    // the first real sample after it
    double f_std_mps2 = 0.0;  // error of the interpolated specific force, per axis
    double w_std_radps = 0.0; // error of the interpolated angular rate, per axis
    double gap_s = 0.0;       // time without samples (ImuGap::duration_s)
};

// The DGPS fixes of the input by what was done with them.
struct DgpsInputCounts {
    std::array<int64_t, 5> used_by_fix{}; // used fixes by geotraj.dgps_t FIX_* (index 1..4; 0 unused)
    int64_t no_position = 0;              // FIX_NONE: never an observation
    int64_t outside_imu = 0;              // before, after or inside a break of the IMU data
};

// The input after checks: short IMU gaps bridged, DGPS restricted to the IMU time span.
struct PreparedInput {
    std::vector<nav::ImuSample> imu;
    std::vector<nav::DgpsFix> dgps;
    std::vector<ImuGap> gaps;              // bridged and breaking gaps, in time order
    std::vector<std::size_t> breaks;       // index in imu of the first sample after each break
    std::vector<BridgeNoise> bridge_noise; // one per bridged gap
    int64_t imu_missing = 0;               // interpolated samples
    DgpsInputCounts dgps_counts;
    // The IMU's own sample intervals against its time stamps, (sum dt_s / elapsed - 1) in ppm
    // over the intervals without gaps; the intervals were rescaled when it mattered.
    double imu_clock_ppm = 0.0;
    bool imu_clock_corrected = false;
    std::vector<TimeSpan> static_periods; // where the vehicle stands still (static_periods.hpp)
    // The centre of the gyro-bias prior, rad/s: zero, or the bias the static periods show when
    // the gyros are too poor to show the earth rate (rest_rates.hpp).
    Eigen::Vector3d gyro_bias_prior_centre_radps = Eigen::Vector3d::Zero();
};

} // namespace geotraj::adjust
