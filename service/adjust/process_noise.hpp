// How much the INS error state can wander over an arc because of IMU noise: the weights of
// the continuity pseudo-observations between arcs and the within-arc part of the reported
// standard deviations.
//
// Error state x = (dp_NED m, dv_NED m/s, psi rad, b_a m/s^2, b_g rad/s), estimate minus truth,
// psi the n-frame rotation (q_est = exp(psi) q_true). Continuous model (Groves eq. 14.63-14.65,
// short-arc form: transport-rate, earth-rate and gravity-gradient couplings dropped, as they
// act on time scales of the Schuler period, not of an arc):
//   dp' = dv,   dv' = -[f_n x] psi + C_bn (b_a + w_a),   psi' = C_bn (b_g + w_g),
//   b_a' = w_ba, b_g' = w_bg,
// with white-noise densities VRW^2, ARW^2 and 2 sigma^2 / tau for the bias random walk (the
// first-order Gauss-Markov bias over times much shorter than tau; Groves eq. 14.85).
// Discretized per step h: Phi = I + F h + (F h)^2 / 2, Q_d = (Phi Q Phi^T + Q) h / 2
// (Groves eq. 3.33, 3.46). The error of bridged samples enters as a step in the velocity and
// attitude variances (and the position the velocity error drove meanwhile) at the sample
// after the bridge.
#pragma once

#include "service/adjust/adjust_config.hpp"
#include "service/adjust/problem.hpp"
#include "service/adjust/unknowns.hpp"

#include <Eigen/Core>

#include <vector>

namespace geotraj::adjust {

// The nominal trajectory at one instant, as the noise model needs it.
struct NoiseSample {
    double t_s = 0.0;                                   // from the arc start
    Eigen::Matrix3d C_bn = Eigen::Matrix3d::Identity(); // attitude
    Eigen::Vector3d f_n = Eigen::Vector3d::Zero();      // specific force in n, m/s^2
    // Errors of bridged IMU samples since the previous sample (BridgeNoise), per axis.
    double bridged_pos_var_m2 = 0.0;
    double bridged_vel_var_m2ps2 = 0.0;
    double bridged_att_var_rad2 = 0.0;
};

// The variances per axis that one bridged gap leaves at the sample after it. The interpolated
// rates err by (f_std, w_std) all through the gap, so the errors grow with its length T, not
// with its square root: position 0.5 f T^2, velocity f T, attitude w T.
struct BridgeVariance {
    double pos_m2 = 0.0;
    double vel_m2ps2 = 0.0;
    double att_rad2 = 0.0;
};
BridgeVariance bridge_variance(const BridgeNoise &bridge);

// The 9x9 navigation block of the error covariance, starting from zero at the first sample,
// at every sample time (same length as `samples`).
std::vector<Matrix9d> propagate_process_noise(const std::vector<NoiseSample> &samples, const AdjustConfig &config);

} // namespace geotraj::adjust
