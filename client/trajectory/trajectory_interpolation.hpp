// The pose of the IMU centre at any instant between two stored trajectory epochs.
//
// Position: cubic Hermite interpolation of latitude, longitude and height between the two
// neighbouring epochs, with the stored NED velocity as the end-point derivatives
// (latdot = v_N/(M+h), londot = v_E/((N+h) cos lat), hdot = -v_D, Groves 2013 eq. 2.111);
// its error is O(dt^4) where linear interpolation's is O(dt^2) (a dt^2/8: 11 µm for a 20 deg
// banked turn at 200 Hz). Velocity and standard deviations: linear. Attitude: spherical
// linear interpolation of the quaternions q_bn (Shoemake 1985), the shortest rotation between
// the two, so the heading crosses +-180 deg the short way; roll, pitch, yaw come from the
// interpolated quaternion (yaw in (-180, 180] deg).
#pragma once

#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "storage/solution.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <span>

namespace geotraj::client {

struct InterpolatedPose {
    int64_t utime = 0; // µs, GPS time scale
    nav::Geodetic pos; // IMU centre, WGS84
    Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_bn = Eigen::Quaterniond::Identity(); // body FRD -> NED
    nav::Euler rpy;                                           // from q_bn; yaw in (-pi, pi]
    Eigen::Vector3d std_pos_ned_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d std_vel_ned_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d std_rpy_rad = Eigen::Vector3d::Zero();
};

// The stored epoch itself as a pose.
InterpolatedPose pose_of(const storage::TrajectoryEpochRow &epoch);

// The pose at utime between epochs a and b; requires a.utime <= utime <= b.utime and
// a.utime < b.utime (std::invalid_argument otherwise).
InterpolatedPose interpolate_between(const storage::TrajectoryEpochRow &a, const storage::TrajectoryEpochRow &b,
                                     int64_t utime);

// The pose at utime from epochs in increasing utime: the epoch itself at a stored time,
// interpolated between its two neighbours otherwise; nullopt when utime lies before the first
// or after the last epoch (or there are none).
std::optional<InterpolatedPose> interpolate(std::span<const storage::TrajectoryEpochRow> epochs, int64_t utime);

} // namespace geotraj::client
