#include "service/nav/lever_arm.hpp"

#include <Eigen/Geometry>

namespace geotraj::nav {

Geodetic offset_geodetic(const Geodetic &pos, const Eigen::Vector3d &d_n) {
    const Eigen::Vector3d x_e = geodetic_to_ecef(pos) + C_ne(pos.lat_rad, pos.lon_rad) * d_n;
    return ecef_to_geodetic(x_e);
}

Geodetic lever_arm_position(const Geodetic &imu_pos, const Eigen::Matrix3d &C_bn, const Eigen::Vector3d &l_b) {
    return offset_geodetic(imu_pos, C_bn * l_b);
}

Eigen::Vector3d lever_arm_velocity_n(const Geodetic &imu_pos, const Eigen::Vector3d &vel_n, const Eigen::Matrix3d &C_bn,
                                     const Eigen::Vector3d &w_ib_b, const Eigen::Vector3d &l_b) {
    const Eigen::Vector3d w_eb_b = w_ib_b - C_bn.transpose() * earth_rate_n(imu_pos.lat_rad);
    const Eigen::Vector3d v_a_n = vel_n + C_bn * w_eb_b.cross(l_b); // still in the n-frame at the IMU
    const Geodetic ant = lever_arm_position(imu_pos, C_bn, l_b);
    // C_e^n(antenna) C_n^e(IMU): the two n-frames differ by about |l| / R (~1e-6 rad)
    return C_ne(ant.lat_rad, ant.lon_rad).transpose() * (C_ne(imu_pos.lat_rad, imu_pos.lon_rad) * v_a_n);
}

} // namespace geotraj::nav
