// The exterior orientation of a camera or scanner rigidly mounted on the IMU: the position of
// its projection centre and the rotation of its image frame into a local mapping frame, as
// photogrammetry software takes it (omega, phi, kappa).
//
// Frames (all right-handed):
//   b  body, FRD: x forward, y right, z down (the IMU's frame, as everywhere in geotraj).
//   s  sensor mount frame: the frame the boresight angles refer to. With zero boresight it
//      coincides with b, so a nadir camera has x forward, y right and z down along its
//      viewing direction.
//   i  photogrammetric image (camera) frame: x_i = x_s (the image's x axis, forward), y_i = -y_s
//      (left), z_i = -z_s (up, out of the lens: the camera looks along -z_i); C_i^s = Rx(180 deg),
//      the image frame of Bäumker & Heimes 2001.
//   n  local NED at the sensor position; m  the mapping frame: local ENU (East, North, Up) at the
//      sensor position, C_n^m = [[0 1 0] [1 0 0] [0 0 -1]].
// Boresight (roll, pitch, yaw of the ZYX sequence): C_s^b = Rz(yaw) Ry(pitch) Rx(roll).
// Lever arm l_b: the sensor's projection centre minus the IMU centre, body FRD, metres; the
// sensor is at x^e = x^e_imu + C_n^e C_b^n l_b (the lever-arm relation r_a = r_b + C_b l_ba of
// Groves 2013 ch. 2, evaluated exactly through ECEF by nav::lever_arm_position).
// Rotation image -> mapping frame (Bäumker & Heimes 2001):
//   R = C_i^m = C_n^m C_b^n C_s^b C_i^s,   x_m = R x_i,
// factored as R = R_x(omega) R_y(phi) R_z(kappa) with the elementary rotations
//   R_x(w) = [[1 0 0] [0 cos w -sin w] [0 sin w cos w]], R_y, R_z likewise (the rotation
// R_omega,phi,kappa of Kraus 2007, Photogrammetry: Geometry from Images and Laser Scans):
//   R = [[ cp ck,            -cp sk,             sp   ]
//        [ co sk + so sp ck,  co ck - so sp sk, -so cp ]
//        [ so sk - co sp ck,  so ck + co sp sk,  co cp ]],
// so phi = asin(R13), omega = atan2(-R23, R33), kappa = atan2(-R12, R11) (phi in [-90, 90] deg).
// Level flight towards north with zero boresight gives omega = phi = 0, kappa = 90 deg; towards
// east kappa = 0: kappa = 90 deg - yaw for a level aircraft.
// The sensor's roll, pitch, yaw are those of C_s^n = C_b^n C_s^b (the sensor frame in NED).
//
// In a projected CRS the mapping frame is the grid frame g instead (x easting, y northing,
// z up; client/trajectory/map_frame.hpp): R = C_i^g = R_z(gamma) C_i^m, gamma the grid
// convergence at the sensor, and omega/phi/kappa are factored from it in the same way, so
// kappa refers to grid north. For a level sensor with heading psi (true north), the grid
// azimuth of its x axis is psi - gamma and kappa = 90 deg - (psi - gamma).
#pragma once

#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace geotraj::client {

struct SensorMount {
    Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero(); // sensor minus IMU centre, body FRD, m
    nav::Euler boresight;                                    // sensor mount frame -> body: C_s^b
};

struct OmegaPhiKappa {
    double omega_rad = 0.0;
    double phi_rad = 0.0;
    double kappa_rad = 0.0;
};

struct ExteriorOrientation {
    nav::Geodetic pos;                                  // the sensor's projection centre, WGS84
    Eigen::Matrix3d R_im = Eigen::Matrix3d::Identity(); // image frame -> local ENU at pos
    OmegaPhiKappa opk;                                  // R_im = R_x(omega) R_y(phi) R_z(kappa)
    nav::Euler rpy;                                     // sensor mount frame in NED at pos, yaw in (-pi, pi]
};

// R_x(omega) R_y(phi) R_z(kappa).
Eigen::Matrix3d opk_to_matrix(const OmegaPhiKappa &opk);
// The inverse of opk_to_matrix for a rotation matrix.
OmegaPhiKappa matrix_to_opk(const Eigen::Matrix3d &R);

// C_n^m: local NED -> local ENU.
Eigen::Matrix3d ned_to_enu();
// C_i^s: photogrammetric image frame -> sensor mount frame, Rx(180 deg).
Eigen::Matrix3d image_to_mount();

// The exterior orientation of the sensor from the IMU centre's position and attitude C_b^n.
ExteriorOrientation exterior_orientation(const nav::Geodetic &imu_pos, const Eigen::Quaterniond &q_bn,
                                         const SensorMount &mount);

// Omega, phi, kappa of the image frame in the grid frame of a projected CRS whose grid
// convergence at the sensor is convergence_rad: R_x(omega) R_y(phi) R_z(kappa) = R_z(gamma) R_im.
OmegaPhiKappa grid_opk(const ExteriorOrientation &eo, double convergence_rad);

// Standard deviations of omega, phi, kappa (in local ENU for convergence_rad = 0, else in the
// grid frame) from those of the IMU's roll, pitch, yaw taken as uncorrelated, by the law of
// error propagation (Koch 1999, Parameter Estimation and Hypothesis Testing, §2.6):
// sigma_opk^2 = diag(J diag(sigma_rpy^2) J^T), J = d(omega, phi, kappa)/d(roll, pitch, yaw) by
// central differences. The lever arm and boresight are taken as exact.
Eigen::Vector3d opk_std_rad(const Eigen::Quaterniond &q_bn, const Eigen::Vector3d &std_rpy_rad,
                            const SensorMount &mount, double convergence_rad);

} // namespace geotraj::client
