// The noise model from the data: variance component estimation over the smoother's nodes
// (smoother_nodes.hpp), each step a filter run with the current variances and one backward
// pass over its innovations.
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
// alg. 6.1, 3.1). The gradient is exact and costs one backward pass, by Fisher's identity
// (the score of the marginal likelihood is the expected complete-data score; Shumway &
// Stoffer 1982, eq. 12 and 13) in the disturbance smoother's form (de Jong 1989; Koopman
// 1993; noise_score), which needs neither Q^-1 nor a difference of the smoothed moments of the
// noise, nor the smoothed states: r_k and N_k below come from the fast state smoother's
// recursions (Durbin & Koopman 2012 eq. 4.44, 4.69):
//   d ln L / d q_g = 1/2 sum_k [r_k^T U_gk r_k - tr(U_gk N_k)],
//     r_k = P_p^-1 (z_s - z_p), N_k = P_p^-1 (P_p - P_s) P_p^-1 at the node interval k ends in,
//     U_gk the noise of group g per unit density over interval k,
//   d ln L / d r_g = 1/2 sum_i [(e_i^2 + (H P_s H^T)_ii) / (r_g^2 var_i) - 1 / r_g],
// and the DGPS errors' stationary prior at the first node adds 1/2 [E(e_0^2) / var_0 - 1] per
// axis in phi of its walk (var_0 = q tau / 2).
// The curvature is taken by differences of that gradient at the start (the quasi-Newton steps
// update its inverse) and, for the std of the estimate kept, at the end (noise_model_std:
// std(theta) = theta std(phi) from its inverse). The steps stop once no component's last and
// next expected change exceeds a tenth of its std (the step test in the variables' scale;
// Dennis & Schnabel 1983 §7.2): the data do not tell closer estimates apart.
//
// The start: the likelihood is flat in phi where a group's noise is far below what the others
// put in the states (exp(phi) -> 0), so that steps from a start decades off can settle there,
// with that noise set to nothing. The smoother's first estimate starts from the candidate the
// data fit best (best_noise_start): the settings' values and each IMU grade's typical noise
// figures (adjust_config.hpp) at the settings' correlation time; when the adjustment is run
// again with an estimated model, from that estimate and its curvature (smoother.hpp).
//
// The time-correlated DGPS errors are then selected by Akaike's rule (Akaike 1974) in its
// likelihood-ratio form: each walk, vertical then horizontal, is held at its setting (the model
// fitted again without it) unless it raises ln L by more than its one parameter. White fixes let
// a free walk fit the noise of the few correlation times a short flight holds, and a walk the
// fixes do not have leaves the low frequencies of the trajectory to the IMU alone.
#pragma once

#include "service/adjust/noise_model.hpp"
#include "service/adjust/smoother_nodes.hpp"

#include <array>
#include <vector>

namespace geotraj::adjust {

// The inverse curvature of the objective in phi (the noise groups, then the DGPS factors).
using NoiseCurvature = Eigen::Matrix<double, kNoiseGroups + kDgpsGroups, kNoiseGroups + kDgpsGroups>;

// ln L of the nodes' innovations (filter_nodes) with the settings' q and r, its gradient in
// phi = ln theta (the noise groups, then the DGPS factors; the not-fixed and zero-velocity
// factors, which are held, zero) and the DGPS components per group it counted. Leaves the nodes
// filtered, not smoothed.
using NoiseGradient = Eigen::Matrix<double, kNoiseGroups + kDgpsGroups, 1>;
struct NoiseScore {
    double log_likelihood = 0.0;
    NoiseGradient gradient = NoiseGradient::Zero();
    std::array<int64_t, kDgpsGroups> r_count{};
};
NoiseScore noise_score(std::vector<Node> &nodes, const FilterSettings &settings);

struct NoiseEstimate {
    NoiseModel model;
    NoiseModelStd std;
    int iterations = 0;
    bool converged = false;
    std::array<bool, kNoiseGroups> held{}; // groups held at their settings by the model selection
    // of the model with every group free, at its estimate: where an estimate about a nominal
    // moved a little (the smoother's next run, or the next adjustment's smoother) can start
    // instead of taking the curvature by differences again
    NoiseCurvature full_inverse_curvature = NoiseCurvature::Zero();
};

// Estimates the noise model starting from `start`, with the prior about `centre` (the
// settings' values). `settings` gives the state prior and the innovation test of the filter
// runs; its q and r are replaced. Leaves the nodes filtered with one of the models it tried
// (the last of the model selection's): filter and smooth them again with the estimate before
// they are used.
// `start_curvature`, when given, is the first inverse curvature of the quasi-Newton steps
// (an earlier estimate's full_inverse_curvature). The std in the result are the quasi-Newton
// steps' (their inverse curvature is built up by the steps): noise_model_std gives those of the
// curvature, for the estimate that is kept.
NoiseEstimate estimate_noise_model(std::vector<Node> &nodes, const FilterSettings &settings, const NoiseModel &start,
                                   const NoiseModel &centre, const NoiseCurvature *start_curvature = nullptr);

// Of the candidate starts of an estimate (e.g. the settings' values and the IMU grades' typical
// figures), the one with the highest objective (ln L with the prior about `centre`), one filter
// run each. The likelihood is flat in phi where a group's noise is far below what the others
// put in the states (exp(phi) -> 0), so a gradient method from a start decades off can settle
// on such a plateau, with the group's noise set to nothing, instead of in the basin of the
// data's level. Leaves the nodes filtered with the last candidate. Throws
// std::invalid_argument without candidates.
std::size_t best_noise_start(std::vector<Node> &nodes, const FilterSettings &settings,
                             const std::vector<NoiseModel> &candidates, const NoiseModel &centre);

// The std of `model`, an estimate of estimate_noise_model whose selection held the groups
// `held`: std(theta) = theta std(phi) from the inverse of the objective's curvature at it, taken
// by differences of the exact gradient. Leaves the nodes filtered with a model a difference
// step away: filter and smooth them again before they are used.
NoiseModelStd noise_model_std(std::vector<Node> &nodes, const FilterSettings &settings, const NoiseModel &model,
                              const NoiseModel &centre, const std::array<bool, kNoiseGroups> &held);

} // namespace geotraj::adjust
