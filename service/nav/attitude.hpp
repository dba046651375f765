// Attitude representations and their conversions. Convention throughout geotraj:
// C_bn = C_b^n rotates body FRD vectors into local NED, v_n = C_bn v_b; the quaternion
// q_bn represents the same rotation (Eigen's Hamilton convention). Euler angles are
// roll, pitch, yaw of the ZYX sequence: C_bn = Rz(yaw) Ry(pitch) Rx(roll)
// (Titterton & Weston 2004 eq. 3.47; Groves 2013 eq. 2.22).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace geotraj::nav {

// Roll, pitch, yaw in rad.
struct Euler {
    double roll_rad = 0.0;
    double pitch_rad = 0.0;
    double yaw_rad = 0.0;
};

// C_b^n from roll, pitch, yaw (Titterton & Weston eq. 3.47).
Eigen::Matrix3d euler_to_dcm(const Euler &e);

// Roll, pitch, yaw from C_b^n (Titterton & Weston eq. 3.66); yaw in (-pi, pi].
// Pitch uses atan2 with the horizontal norm so it stays accurate near +-90 deg.
Euler dcm_to_euler(const Eigen::Matrix3d &C_bn);

Eigen::Quaterniond euler_to_quat(const Euler &e);
Euler quat_to_euler(const Eigen::Quaterniond &q_bn);

// The quaternion of a rotation vector phi (axis * angle): q = (cos |phi|/2, sin(|phi|/2) phi/|phi|)
// (Groves eq. 2.36 / Titterton & Weston eq. 11.28); a Taylor series below 1e-3 rad.
Eigen::Quaterniond rotvec_to_quat(const Eigen::Vector3d &phi);

// The rotation vector of a unit quaternion, angle in [0, pi].
Eigen::Vector3d quat_to_rotvec(const Eigen::Quaterniond &q);

// The skew-symmetric matrix [v x], so that skew(a) b = a x b (the paper's Omega(w)).
Eigen::Matrix3d skew(const Eigen::Vector3d &v);

// An angle wrapped into (-pi, pi].
double wrap_pi(double angle_rad);

} // namespace geotraj::nav
