// The noise model from the data: variance component estimation over the smoother's nodes
// (smoother_nodes.hpp), each step a filter and smoother run with the current variances.
//
// The unknowns are the densities of the six noise groups (error_dynamics.hpp: VRW^2, ARW^2,
// the accelerometer and gyro bias random walks, the horizontal and vertical DGPS error walks)
// and factors on the DGPS variances of three groups of the fixed fixes (horizontal, vertical,
// velocity; noise_model.hpp), theta, estimated in phi = ln theta by maximum
// likelihood of the filter's innovations (Schweppe 1965; the prediction-error form of the
// likelihood), with a weak log-normal prior about the settings' values (three decades, 1
// sigma) that keeps components the flight does not excite where the settings put them:
//   maximize  ln L(phi) - |phi - phi_0|^2 / (2 s^2),   s = ln 1000,
// by quasi-Newton steps (BFGS with a backtracking line search; Nocedal & Wright 2006,
// alg. 6.1, 3.1). The gradient is exact and costs one smoother pass, by Fisher's identity
// (the score of the marginal likelihood is the expected complete-data score; Shumway &
// Stoffer 1982, eq. 12 and 13):
//   d ln L / d q_g = 1/2 sum_k [tr(W_k U_gk W_k E_k) - tr(W_k U_gk)],
//     W_k = Q_k^-1, U_gk the noise of group g per unit density over interval k,
//     E_k = E[w_k w_k^T | all] = w_s w_s^T + P_s(k+1) - P_s(k+1) G_k^T Phi^T - Phi G_k P_s(k+1)
//           + Phi P_s(k) Phi^T (w_k = z_k+1 - Phi z_k - shift; the lag-one covariance
//           P_s(k+1) G_k^T),
//   d ln L / d r_g = 1/2 sum_i [(e_i^2 + (H P_s H^T)_ii) / (r_g^2 var_i) - 1 / r_g],
// and the DGPS errors' stationary prior at the first node adds 1/2 [E(e_0^2) / var_0 - 1] per
// axis in phi of its walk (var_0 = q tau / 2).
// The curvature is taken by differences of that gradient at the start and at the end; the
// reported std come from its inverse at the end (std(theta) = theta std(phi)).
#pragma once

#include "service/adjust/noise_model.hpp"
#include "service/adjust/smoother_nodes.hpp"

#include <array>
#include <vector>

namespace geotraj::adjust {

struct NoiseEstimate {
    NoiseModel model;
    NoiseModelStd std;
    int iterations = 0;
    bool converged = false;
};

// Estimates the noise model starting from `start`, with the prior about `centre` (the
// settings' values). `settings` gives the state prior and the innovation test of the filter
// runs; its q and r are replaced. Leaves the nodes filtered and smoothed with the estimate.
NoiseEstimate estimate_noise_model(std::vector<Node> &nodes, const FilterSettings &settings, const NoiseModel &start,
                                   const NoiseModel &centre);

} // namespace geotraj::adjust
