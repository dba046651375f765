// The navigation state of the IMU centre at one instant.
#pragma once

#include "service/nav/earth.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace geotraj::nav {

struct NavState {
    int64_t utime = 0;                                        // µs, GPS time scale
    Geodetic pos;                                             // WGS84 latitude, longitude (rad), height (m)
    Eigen::Vector3d vel_n = Eigen::Vector3d::Zero();          // velocity w.r.t. earth, NED, m/s
    Eigen::Quaterniond q_bn = Eigen::Quaterniond::Identity(); // attitude, body FRD -> NED
};

} // namespace geotraj::nav
