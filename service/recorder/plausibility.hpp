// Value checks of a single sample: finite numbers within physically plausible ranges.
#pragma once

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>

#include <string>

namespace geotraj::recorder {

// Limits: 0 < dt <= 1 s; |angular rate| <= 50 rad/s and |specific force| <= 500 m/s^2
// (dtheta, dvel divided by dt); a positive utime, a non-negative seq and a non-empty source.
// Returns what is wrong ("dvel[2] is nan"), or an empty string for a good sample.
std::string implausible(const geotraj::imu_t &msg);

// Latitude within [-90, 90] deg, longitude within [-180, 360] deg, height within
// [-1000, 100000] m, std within (0, 1000] m, velocity within 1000 m/s with std in (0, 100],
// fix_type 0..4, num_sats >= 0, positive utime, non-negative seq, non-empty source.
std::string implausible(const geotraj::dgps_t &msg);

} // namespace geotraj::recorder
