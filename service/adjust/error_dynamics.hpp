// The 21-state INS error model about a nominal trajectory, for the smoother (smoother.hpp).
//
// Error state x = nominal minus truth: position dp (NED metres at the nominal), velocity dv
// (NED m/s), the n-frame attitude error psi (rad, q_nominal = exp(psi) q_true), the
// accelerometer and gyro bias errors db_a (m/s^2), db_g (rad/s) and scale-factor errors
// dk_a, dk_g (1) of the sensor errors the nominal mechanization removed. The corrected
// specific force (f_meas - b) / (1 + k) errs by -db - diag(f_b) dk (paper eq. 15-16 to first
// order), the angular rate likewise. Psi-angle form (Groves 2013 eq. 14.63-14.65, Titterton &
// Weston 2004 eq. 12.18-12.20):
//   dp'   = dv
//   dv'   = -[f_n x] psi - (2 w_ie + w_en) x dv + (2 g / R) dp_D e_D
//           - C_bn (db_a + diag(f_b) dk_a + w_a)
//   psi'  = -w_in x psi - C_bn (db_g + diag(w_ib_b) dk_g + w_g)
//   db_a' = -w_ba,  db_g' = -w_bg,  dk_a' = dk_g' = 0
// The biases are random walks with the density 2 sigma^2 / tau of a first-order Gauss-Markov
// bias over times much shorter than tau (Groves eq. 14.85), as the ties between arcs use. The
// horizontal Schuler terms and the velocity terms of psi' (both ~ 1/R) are dropped: they act
// over the Schuler period (84 min), and the smoother is pinned by DGPS far more often.
//
//
// The last three states are the time-correlated part e of the DGPS position errors (NED,
// metres): a fix is antenna + e + white noise, e a first-order Gauss-Markov process
//   e' = -e / tau_d + w_d,   E[w_d w_d^T] = 2 sigma_d^2 / tau_d   (Gelb 1974 §3.8; Groves eq. 3.61),
// with one correlation time tau_d and the variances sigma_d^2 of the horizontal and the vertical
// axes. Carrier-phase positions wander over seconds to minutes (multipath, the receiver's own
// filter, residual atmosphere), so consecutive fixes at 1-10 Hz are not independent; with e
// left out, that wander can only be explained as IMU noise, and the filter then trusts the
// IMU too little wherever fixes are missing.
//
// Process noise by group, each per unit density, so that a noise model with scaled densities
// is a weighted sum of fixed matrices (noise_estimation.hpp needs this): the white noise
// w_a (VRW^2), w_g (ARW^2), the bias random walks w_ba, w_bg, and the DGPS error walks w_d of
// the horizontal and the vertical axes. Sensor noise is taken isotropic, so
// C_bn (s^2 I) C_bn^T = s^2 I in n.
#pragma once

#include "service/adjust/adjust_config.hpp"

#include <Eigen/Core>

#include <array>

namespace geotraj::adjust {

inline constexpr int kErrorStates = 24;
// The first state of each block.
inline constexpr int kSensorErrorStates = 9; // biases and scale factors, 12 states
inline constexpr int kDgpsErrorStates = 21;  // the DGPS position errors, 3 states
using ErrorVector = Eigen::Matrix<double, kErrorStates, 1>;
using ErrorMatrix = Eigen::Matrix<double, kErrorStates, kErrorStates>;

// The noise groups: velocity random walk, angle random walk, accelerometer and gyro bias
// random walk, the horizontal and the vertical DGPS error walk.
enum NoiseGroup {
    kVrw = 0,
    kArw = 1,
    kAccelBiasWalk = 2,
    kGyroBiasWalk = 3,
    kDgpsHorizontalWalk = 4,
    kDgpsVerticalWalk = 5
};
inline constexpr int kNoiseGroups = 6;

// Densities of the noise groups: (m/s)^2/s, rad^2/s, (m/s^2)^2/s, (rad/s)^2/s, m^2/s, m^2/s.
using NoiseDensities = std::array<double, kNoiseGroups>;

// The densities the settings give: VRW^2, ARW^2 and 2 sigma^2 / tau for the biases and the
// DGPS errors.
NoiseDensities noise_densities(const AdjustConfig &config);

// The nominal trajectory over one propagation step, as the error model needs it.
struct NominalStep {
    double h_s = 0.0;                                   // step length
    Eigen::Matrix3d C_bn = Eigen::Matrix3d::Identity(); // attitude in the step
    Eigen::Vector3d f_n = Eigen::Vector3d::Zero();      // mean specific force over the step, m/s^2
    Eigen::Vector3d f_b = Eigen::Vector3d::Zero();      // the same in the body frame
    Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();   // mean angular rate over the step, rad/s
    Eigen::Vector3d w_ie_n = Eigen::Vector3d::Zero();   // earth rate, rad/s
    Eigen::Vector3d w_en_n = Eigen::Vector3d::Zero();   // transport rate, rad/s
    double gravity_mps2 = 9.8;
    double radius_m = 6.371e6; // sqrt(M N) + h
};

// The states the IMU noise reaches: the navigation states and the biases.
inline constexpr int kDrivenStates = 15;
using DrivenMatrix = Eigen::Matrix<double, kDrivenStates, kDrivenStates>;

// The process noise of a step or of an interval between the smoother's nodes, per unit
// density of each group, in the blocks it can reach: the IMU groups the first 15 states, each
// DGPS error walk only the three DGPS states (which couple to nothing); the scale factors have
// none. A quarter of the full matrices, and the walks, the filter, the smoother and the noise
// estimation stream through them.
struct IntervalNoise {
    std::array<DrivenMatrix, 4> imu;           // kVrw .. kGyroBiasWalk
    std::array<Eigen::Matrix3d, 2> dgps;       // kDgpsHorizontalWalk, kDgpsVerticalWalk
    DrivenMatrix fixed = DrivenMatrix::Zero(); // bridged IMU samples; the prior after a break
    IntervalNoise() {
        for (DrivenMatrix &m : imu) {
            m.setZero();
        }
        for (Eigen::Matrix3d &m : dgps) {
            m.setZero();
        }
    }
};

// The transition and the noise of each group over one step.
struct ErrorTransition {
    ErrorMatrix Phi = ErrorMatrix::Identity();
    IntervalNoise Q; // per unit density (no fixed part)
};

// The error model over one step of length h with the nominal taken as constant (its attitude at the
// step's end, its mean specific force and rate): Phi = exp(F h) to third order in its power series,
// I + F h + (F h)^2 / 2 + (F h)^3 / 6 (Groves 2013 eq. 3.33 carried one term further; the third is
// the first that takes a gyro bias into position), the DGPS errors' decay exactly, and
// Q_g = int_0^h Phi(s) G_g G_g^T Phi(s)^T ds (Van Loan 1978) by Simpson's rule, exact for a white
// noise through one integration; dgps_tau_s is the correlation time of the DGPS errors.
ErrorTransition error_transition(const NominalStep &step, double dgps_tau_s);

} // namespace geotraj::adjust
