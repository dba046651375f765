// The recorded samples of a mission, as stored: angles in rad (the messages carry degrees
// for DGPS positions; the recorder converts), times in µs on the GPS time scale.
#pragma once

#include <array>
#include <cstdint>

namespace geotraj::storage {

// One strapdown IMU sample (geotraj.imu_t): increments over the interval ending at utime.
struct ImuRow {
    int64_t mission_id = 0;
    int64_t utime = 0; // end of the sampling interval; unique within a mission
    int64_t seq = 0;
    double dt_s = 0.0;
    std::array<double, 3> dtheta_rad{}; // body FRD x, y, z
    std::array<double, 3> dvel_mps{};   // body FRD x, y, z

    bool operator==(const ImuRow &) const = default;
};

// One DGPS fix of the antenna (geotraj.dgps_t).
struct DgpsRow {
    int64_t mission_id = 0;
    int64_t utime = 0; // unique within a mission
    int64_t seq = 0;
    double lat_rad = 0.0; // WGS84 geodetic
    double lon_rad = 0.0;
    double h_m = 0.0;                  // ellipsoidal height
    std::array<double, 3> std_ned_m{}; // position std N, E, D
    bool has_velocity = false;
    std::array<double, 3> vel_ned_mps{};     // meaningful when has_velocity
    std::array<double, 3> std_vel_ned_mps{}; // meaningful when has_velocity
    int fix_type = 0;                        // geotraj.dgps_t FIX_NONE .. FIX_FIXED (0..4)
    int num_sats = 0;

    bool operator==(const DgpsRow &) const = default;
};

} // namespace geotraj::storage
