// The unknowns of the adjustment and how they perturb a navigation state.
//
// Per arc, the 9 initial values of the INS (paper eq. 3, 8). They are parametrized as an
// error state about the current estimate: position offsets north, east, down in metres,
// velocity offsets in m/s, and a small rotation psi of the n-frame attitude in rad,
// q_bn' = exp(psi) q_bn. This is the paper's (lat, lon, h, vn, ve, vd, yaw, pitch, roll)
// reparametrized so that all columns are in comparable units and attitude has no
// singularity at pitch +-90 deg; roll, pitch, yaw and their std are reported at the edges.
// After the arcs, the shared unknowns: the IMU sensor errors of the configured set
// (paper §4, eq. 15-18), then optionally the antenna lever arm (3, body FRD, m).
#pragma once

#include "service/nav/imu_errors.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace geotraj::adjust {

inline constexpr int kArcStates = 9;
using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

struct UnknownLayout {
    int arcs = 1;
    int sensor_errors = 0;   // count of the configured ImuErrorSet
    bool arc_biases = false; // the 6 biases are per arc (tied by continuity), not shared
    bool lever_arm = false;

    // Unknowns of one arc: its 9 initial values, then (with arc_biases) the accelerometer
    // and gyro biases of the arc.
    int arc_block() const { return kArcStates + (arc_biases ? 6 : 0); }
    // Sensor errors in the shared block: all of them, or those after the biases.
    int shared_sensor_errors() const { return sensor_errors - (arc_biases ? 6 : 0); }
    int shared() const { return shared_sensor_errors() + (lever_arm ? 3 : 0); }
    int total() const { return arc_block() * arcs + shared(); }
    int arc_offset(int k) const { return arc_block() * k; }
    int shared_offset() const { return arc_block() * arcs; }
    int lever_arm_offset() const { return shared_sensor_errors(); } // within the shared block
    // The column of sensor-error parameter m in one arc's local columns (arc block, then shared).
    int local_param_column(int m) const {
        return arc_biases && m < 6 ? kArcStates + m : arc_block() + m - (arc_biases ? 6 : 0);
    }
    // The sensor-error parameter of a shared index (-1 for the lever arm).
    int shared_param(int shared_index) const {
        return shared_index < shared_sensor_errors() ? shared_index + (arc_biases ? 6 : 0) : -1;
    }
};

// Names of the unknowns for messages: "arc 3 position north", "gyro_bias_z", "lever_arm_x".
std::string arc_state_name(int component); // 0..8 initial values, 9..14 the arc's biases
std::string shared_name(const UnknownLayout &layout, int shared_index);

// Perturbation sizes of the numerical design matrix (paper §3.2, eq. 13-14). Each is large
// enough that its effect on the state at the end of an arc (>= 1e-3 m) is far above the
// rounding of the state (about 1e-9 m, 1e-15 rad), so the difference quotient keeps
// >= 6 significant digits, and small enough that the neglected second-order term is below
// 1e-4 of the first (the problem is close to linear in these units):
//   position 1 m, velocity 0.01 m/s, attitude 1e-5 rad;
//   accelerometer bias 1e-4 m/s^2 (10 mGal), gyro bias 1e-7 rad/s (0.02 deg/h),
//   scale factors 1e-4 (100 ppm), g-sensitive terms 1e-7 rad/s per m/s^2 (or per (m/s^2)^2).
double arc_state_step(int component);
double sensor_error_step(int parameter);

// The state moved by delta along one error-state component.
nav::NavState perturb_state(const nav::NavState &x, int component, double delta);
// The state moved by a whole error-state vector.
nav::NavState apply_state_correction(const nav::NavState &x, const Vector9d &dx);

// a minus b as an error state resolved at b: NED metres, m/s, and the rotation psi with
// q_a = exp(psi) q_b (rad).
Vector9d state_difference(const nav::NavState &a, const nav::NavState &b);

// The position part only, NED metres at b.
Eigen::Vector3d position_difference_ned(const nav::Geodetic &a, const nav::Geodetic &b);

} // namespace geotraj::adjust
