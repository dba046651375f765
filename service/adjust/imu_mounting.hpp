// How the IMU sits in the body: the rotation C_sb = C_s^b from the sensor axes into body
// forward-right-down, f_b = C_sb f_s, applied to every increment before the adjustment
// (prepare_input), so `geotraj adjust`, the worker and reprocessing all see body-frame data.
// The lever arm, the output attitude and the estimated sensor errors are then in the body
// frame, not the sensor's.
//
// Two settings give it (service/adjust/adjust_config.hpp):
//   imu_axes "-y,-x,-z"  an axis map: which signed sensor axis is body forward, right and down
//                        (row i of C_sb is that unit vector); each axis once, determinant +1;
//   imu_mounting_deg     roll, pitch, yaw of the body frame relative to the sensor frame, the
//                        way roll, pitch, yaw give a vehicle's attitude relative to NED: turning
//                        the sensor axes by yaw about z, then pitch about the new y, then roll
//                        about the new x gives the body axes; C_sb = Groves's Euler_to_CTM
//                        (Groves 2013 §2.2.2, the transpose of nav::euler_to_dcm's Rz Ry Rx).
//                        Note the sign: a sensor whose x axis points 10 deg right of forward
//                        takes yaw -10 (the body is turned back by 10 deg from the sensor).
// Both together: the axis map first, then the Euler rotation from the axis-mapped frame into
// the body, C_sb = C(imu_mounting_deg) C(imu_axes): the map for the coarse orientation of the
// box, the angles for a calibrated residual misalignment of a few degrees.
#pragma once

#include "service/nav/imu_sample.hpp"

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace geotraj::adjust {

struct ImuMounting {
    Eigen::Matrix3d axes_sb = Eigen::Matrix3d::Identity(); // the axis map (imu_axes)
    Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();   // roll, pitch, yaw (imu_mounting_deg)
};

// C_sb = C(euler) axes_sb.
Eigen::Matrix3d sensor_to_body(const ImuMounting &m);

// Whether the sensor axes are the body axes (no rotation to apply).
bool is_identity(const ImuMounting &m);

// The axis map of "-y,-x,-z": three of x, y, z, each once, each with an optional sign, for
// body forward, right, down. Throws std::invalid_argument saying what is wrong (the caller
// names the setting).
Eigen::Matrix3d parse_imu_axes(std::string_view text);

// "-y,-x,-z" of an axis map (for messages and the summary).
std::string format_imu_axes(const Eigen::Matrix3d &axes_sb);

// Rotates the increments of every sample into the body frame: dtheta_b = C_sb dtheta_s,
// dvel_b = C_sb dvel_s (a constant rotation commutes with the integration over the interval).
void mount_imu(std::vector<nav::ImuSample> &imu, const ImuMounting &m);

} // namespace geotraj::adjust
