// Points rigidly attached to the body (e.g. the GNSS antenna at lever arm l_b from the IMU
// centre): exact position and velocity through ECEF, valid for any lever-arm length.
#pragma once

#include "service/nav/earth.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace geotraj::nav {

// The geodetic position at offset d_n (m, resolved in the NED frame at pos) from pos:
// x^e = x^e(pos) + C_n^e d_n, then back to geodetic (exact; no small-offset approximation).
Geodetic offset_geodetic(const Geodetic &pos, const Eigen::Vector3d &d_n);

// The position of the point at lever arm l_b (body FRD, m): the lever arm resolved in n is C_bn l_b.
Geodetic lever_arm_position(const Geodetic &imu_pos, const Eigen::Matrix3d &C_bn, const Eigen::Vector3d &l_b);

// The earth-referenced velocity of that point, resolved in the NED frame at the point:
// v_a^e = v^e + C_b^e (w_eb^b x l_b), w_eb^b = w_ib^b - C_nb w_ie^n (derivative of
// x_a^e = x^e + C_b^e l_b with dC_b^e/dt = C_b^e [w_eb^b x]), then rotated with C_e^n at the point.
Eigen::Vector3d lever_arm_velocity_n(const Geodetic &imu_pos, const Eigen::Vector3d &vel_n, const Eigen::Matrix3d &C_bn,
                                     const Eigen::Vector3d &w_ib_b, const Eigen::Vector3d &l_b);

} // namespace geotraj::nav
