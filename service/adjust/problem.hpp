// The input of one adjustment: the raw IMU samples and the DGPS fixes of a mission.
#pragma once

#include "service/nav/dgps_fix.hpp"
#include "service/nav/imu_sample.hpp"

#include "service/nav/nav_state.hpp"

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

// A run of IMU samples missing from the input (sequence gap), bridged by interpolation.
struct ImuGap {
    int64_t after_utime = 0; // last sample before the gap
    int64_t missing = 0;     // samples that were missing
};

// The input after checks: IMU gaps bridged, DGPS restricted to the IMU time span.
struct PreparedInput {
    std::vector<nav::ImuSample> imu;
    std::vector<nav::DgpsFix> dgps;
    std::vector<ImuGap> gaps;
    int64_t imu_missing = 0;
};

} // namespace geotraj::adjust
