// One strapdown IMU sample as the sensor outputs it.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace geotraj::nav {

struct ImuSample {
    int64_t utime = 0;                                  // end of the interval, µs, GPS time scale
    double dt_s = 0.0;                                  // interval length, s
    Eigen::Vector3d dtheta_b = Eigen::Vector3d::Zero(); // integral of w_ib^b over the interval, rad, FRD
    Eigen::Vector3d dvel_b = Eigen::Vector3d::Zero();   // integral of f^b over the interval, m/s, FRD
};

} // namespace geotraj::nav
