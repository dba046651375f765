// The IMU sensor-error model of the paper (Seifert & Kleusberg §4, eq. 15-18):
// per axis, measured = (1 + scale) * true + bias (+ g-sensitive gyro drift) + noise.
// Only the deterministic part lives here; noise is the simulator's business.
#pragma once

#include "service/nav/imu_sample.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace geotraj::nav {

// The deterministic sensor errors of one IMU, all in the body FRD axes, SI units.
struct ImuErrors {
    Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero(); // B0 of eq. 18, m/s^2
    Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero(); // D0 of eq. 17, rad/s
    Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();     // kappa_A of eq. 15, dimensionless
    Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();      // kappa_G of eq. 16, dimensionless
    // g-sensitive gyro drift of eq. 17, row = gyro axis: columns 0-2 are c1..c3 (rad/s per
    // m/s^2 of specific force a1, a2, a3), columns 3-5 are c4..c6 (rad/s per (m/s^2)^2 of
    // a1*a3, a1*a2, a2*a3). The magnetic terms c7..c9 are not modelled (no magnetometer).
    Eigen::Matrix<double, 3, 6> gyro_g_sens = Eigen::Matrix<double, 3, 6>::Zero();
};

// Which parameters an estimation treats as unknowns.
enum class ImuErrorSet {
    None,      // no sensor errors estimated
    Bias,      // accel_bias, gyro_bias: 6
    BiasScale, // + accel_scale, gyro_scale: 12
    Full,      // + the 18 g-sensitive terms: 30
};

// Number of parameters of a set, and their names in the fixed order used by
// imu_error_param / set_imu_error_param, e.g. "accel_bias_x", "gyro_scale_z", "gyro_g_c4_y".
int imu_error_count(ImuErrorSet set);
std::vector<std::string> imu_error_names(ImuErrorSet set);

// Reads or writes parameter `index` (0 <= index < imu_error_count(ImuErrorSet::Full)) in SI units.
double imu_error_param(const ImuErrors &e, int index);
void set_imu_error_param(ImuErrors &e, int index, double value);

// The SI unit of parameter `index`, for display ("m/s^2", "rad/s", "1", ...).
std::string imu_error_unit(int index);

// Raw increments of an IMU with errors e, from the true increments (eq. 15-17 integrated
// over the sample interval, the errors being constant over it):
//   dvel_raw   = (1 + kappa_A) dvel + B0 dt
//   dtheta_raw = (1 + kappa_G) dtheta + (D0 + c(a)) dt,   a = dvel/dt
ImuSample apply_imu_errors(const ImuSample &truth, const ImuErrors &e);

// The exact inverse of apply_imu_errors: the corrected increments from raw ones.
ImuSample remove_imu_errors(const ImuSample &raw, const ImuErrors &e);

} // namespace geotraj::nav
