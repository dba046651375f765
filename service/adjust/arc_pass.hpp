// One pass over the IMU data of one arc: the nominal mechanization and its perturbed copies
// in lockstep (paper §3.2: "perturb one unknown at a time, re-run the mechanization,
// difference"), giving the arc's contribution to the normal equations without storing a
// dense design matrix, the end state with its Jacobian for the continuity to the next arc,
// and, on the output pass, the trajectory with its standard deviations.
#pragma once

#include "service/adjust/adjust_config.hpp"
#include "service/adjust/arcs.hpp"
#include "service/adjust/problem.hpp"
#include "service/adjust/result.hpp"
#include "service/adjust/unknowns.hpp"

#include <Eigen/Core>

#include <vector>

namespace geotraj::adjust {

// The current values of all unknowns.
struct Estimate {
    std::vector<nav::NavState> arc_initial; // initial state of each arc
    nav::ImuErrors errors;                  // the sensor errors (biases: of the first arc)
    // With per-arc biases: accelerometer (m/s^2) then gyro (rad/s) biases of each arc.
    std::vector<Eigen::Matrix<double, 6, 1>> arc_bias;
    Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();
};

// The sensor errors in force during arc k.
nav::ImuErrors arc_errors(const Estimate &est, const UnknownLayout &layout, int k);

// One DGPS epoch linearized: misclosure l = observed - computed, design rows A over
// (arc block, shared), weights w = 1/sigma^2; dim = 3 (position) or 6 (with velocity).
struct ObservationRow {
    std::size_t dgps_index = 0;
    int dim = 3;
    Eigen::Matrix<double, 6, Eigen::Dynamic> A;
    Eigen::Matrix<double, 6, 1> l = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
};

struct ArcLinearization {
    // Contributions of the arc's DGPS observations: N = A^T P A, n = A^T P l, l^T P l.
    Eigen::MatrixXd N_aa;
    Eigen::MatrixXd N_as;
    Eigen::MatrixXd N_ss;
    Eigen::VectorXd n_a;
    Eigen::VectorXd n_s;
    double ltpl = 0.0;
    int64_t observations = 0;
    std::vector<ObservationRow> rows;

    // The state at the end of the arc and d(end)/d(arc block, shared unknowns), 9 x (B + S).
    nav::NavState end_state;
    Eigen::Matrix<double, 9, Eigen::Dynamic> J_end;

    // Process-noise covariance from the arc start, one per second of the arc (and the end).
    std::vector<double> noise_t_s;
    std::vector<Matrix9d> noise;
};

// What the output pass needs to turn each epoch into a TrajectoryEpoch.
struct OutputRequest {
    // Lower Cholesky factor L of the joint covariance of (arc block, shared), Sigma = L L^T
    const Eigen::MatrixXd *covariance_factor = nullptr;
    const ArcLinearization *previous = nullptr; // for the within-arc process noise
    int64_t interval_us = 0;                    // 0 = every IMU sample
    bool include_start = false;                 // also output the arc's initial state
    double variance_scale = 1.0;                // sigma0^2 when the std are scaled a posteriori
    std::vector<TrajectoryEpoch> *out = nullptr;
};

struct PassContext {
    const PreparedInput &input;
    const AdjustConfig &config;
    const UnknownLayout &layout;
    const std::vector<char> &rejected; // per DGPS fix: excluded as an outlier (rows are still formed)
    bool states_only = false;          // no copies for the shared unknowns (their columns stay zero)
    bool nominal_only = false;         // the nominal copy alone: the misclosures and v'Pv, no design matrix
};

// Recomputes the normal-equation contributions from the stored rows, e.g. after outliers
// were rejected (no new pass over the IMU data needed).
void accumulate_rows(const PassContext &ctx, ArcLinearization &lin);

ArcLinearization linearize_arc(const PassContext &ctx, const Arc &arc, const Estimate &estimate, int arc_index,
                               const OutputRequest *output = nullptr);

// The process-noise covariance at time tau_s from the arc start: the table entry at or before it.
Matrix9d noise_at(const ArcLinearization &lin, double tau_s);

// The state at time t between two consecutive mechanization states: cubic Hermite in
// position (using the velocities), linear in velocity, slerp in attitude.
nav::NavState interpolate_state(const nav::NavState &a, const nav::NavState &b, int64_t t_utime);

// Roll, pitch, yaw std from the covariance of psi (Titterton & Weston eq. 3.52 linearized:
// psi = roll' C_bn e_x (after yaw, pitch) + pitch' Rz(yaw) e_y + yaw' e_z).
Eigen::Vector3d euler_std(const Eigen::Quaterniond &q_bn, const Eigen::Matrix3d &cov_psi);

} // namespace geotraj::adjust
