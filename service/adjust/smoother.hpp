// The last stage of the adjustment: a fixed-interval smoother of the INS error state around
// the adjusted solution, which turns the arcs' separate mechanizations into one continuous
// trajectory and brings the IMU noise into the stochastic model of the DGPS observations.
//
// Why (DESIGN.md, "The estimation"): inside an arc the least-squares solution is the
// deterministic mechanization from the arc's initial values, and the arcs are joined by
// weighted continuity pseudo-observations; so the delivered curve jumps by the tie residual
// at every join, and the DGPS residuals of an arc are correlated by the IMU noise that the
// model leaves out (sigma0, the global test and the w-tests are then wrong). Of the three
// remedies the issue names, this one is chosen because it gives both a seamless curve and
// white, correctly weighted DGPS residuals with one well-known method; collocation inside
// arcs would fix the residuals but keeps the joins' closure to distribute, and arcs as short
// as the DGPS interval multiply the unknowns by the fix count. The figures that decided are
// printed by tests/adjust/accuracy_test.cpp (NavigationFlight.SmootherRemovesTheSeamsAtArcJoins:
// the joins' steps with and without it) and tests/client/commands/third_party_flights_test.cpp
// (accuracy and honesty against the optimal smoother given the truth).
//
// Method. The converged least-squares solution (arc initial values, sensor errors, per-arc
// biases, lever arm) gives the nominal trajectory; the g-sensitive terms and the lever arm are
// held at their estimates. About it, the 21-state error model of
// error_dynamics.hpp is propagated with the IMU noise, updated at every DGPS epoch (a Kalman
// filter; Groves 2013 §3.2, §14.2), and smoothed by the Rauch-Tung-Striebel recursion
// (Rauch, Tung & Striebel 1965; Groves §3.4.2; Gelb 1974 §5.4):
//   G_k = P_f(k) Phi_k+1^T P_p(k+1)^-1,  x_s(k) = x_f(k) + G_k (x_s(k+1) - x_p(k+1)),
//   P_s(k) = P_f(k) + G_k (P_s(k+1) - P_p(k+1)) G_k^T.
// The prior of the first epoch (and of the navigation states after a break of the IMU data)
// is wide, so the result depends on the data, not on the least-squares solution it is
// linearized about. At an arc join the nominal jumps from arc k's end to arc k+1's start;
// the error state is moved by the same difference, so the corrected trajectory is continuous.
// The DGPS fixes err by white noise (their std) and by a time-correlated part carried as three
// more states (error_dynamics.hpp). Once the nominal is close, a scale-factor group the data do
// not show (Akaike's rule on its Wald statistic) is held at zero for the runs that follow.
// In the static periods (static_periods.hpp) the velocity is observed as zero once a second
// (zero-velocity updates, zupt_std_mps), and with it the gyro biases by the mean rate over
// that second less the earth rate (zero angular-rate updates, their std from the data).
// The nominal is then moved to the smoothed solution (arc initial values, per-arc biases, scale
// factors) and the smoother run again while that moves any of them by more than 0.1 std: an
// iterated smoother (Gelb 1974 §6.1), which makes the result independent of how well the
// least-squares stage converged with a poor IMU or a poor noise model; a step that does not
// shrink the correction is followed by half a step (damped Gauss-Newton), so that a heading the
// data barely see does not swing about the solution. While the nominal has moved by less than
// design_reuse_std of its std since the nodes' transitions and interval noise were computed, a
// run keeps those and walks only the observations again (the chord step of the least-squares
// stage; design_reuse_std 0: computed at every run).
// The smoothed error is kept at nodes (every DGPS epoch, every arc end, at least every second)
// and, in the output pass, smoothed again over short propagation steps between them and
// interpolated linearly to every IMU sample.
//
// Quality control is the batch's: once the nominal is close, each epoch's smoothed residual is
// tested against its covariance, T = e^T (R - H P_s H^T)^-1 e ~ chi^2(dim) at outlier_alpha
// (data snooping, Baarda 1968), in rounds (reject_outliers in smoother_nodes.hpp: the largest
// per second, and back what fits again), each followed by a run without what it rejected.
// The forward filter's own innovation test (Teunissen 2000's "local test" of the recursive
// case) was the first choice and is not used: a rejected fix makes the next prediction worse,
// so after an outage with a noise model a little optimistic it rejected every fix that
// followed (the real walk with its data sheet's noise figures: 314 of 411, 11 m off;
// tests/client/commands/third_party_flights_test.cpp). sigma0 comes from the sum of the
// normalized innovations of the epochs used, which are independent when the model is right
// (Teunissen & Salzmann 1989).
// The lever arm is tested the same way (check_lever_arm): a constant correction of it is
// estimated from the innovations by the augmented filter's regression (LeverArmRegression in
// smoother_nodes.hpp), each component held at its setting until the w-test of a bias in it
// rejects the setting, then estimated with the rest (lever_arm_step in smoother.cpp); the
// nominal moves with it, and the noise model is estimated again once it has moved by more than
// its std (a wrong lever arm makes the IMU look noisy: on the real walk, given the README's
// lever arm, the noise model came out with VRW 1.7 m/s/rt-h and the withheld fixes 0.155 m off;
// with the lever arm the data show, 0.046 m).
#pragma once

#include "service/adjust/adjust_config.hpp"
#include "service/adjust/arc_pass.hpp"
#include "service/adjust/arcs.hpp"
#include "service/adjust/error_dynamics.hpp"
#include "service/adjust/noise_estimation.hpp"
#include "service/adjust/problem.hpp"
#include "service/adjust/result.hpp"
#include "service/adjust/smoother_nodes.hpp"
#include "service/adjust/trajectory_sink.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace geotraj::adjust {

// Before the noise model is estimated (and in the least-squares stage that gives the smoother
// its nominal), only errors this improbable are rejected, each test over the median test's
// scale (median_test_scale in statistics.hpp).
constexpr double kGrossErrorAlpha = 1e-7;

// An estimate of the noise model to start from: its model and the inverse curvature its steps
// ended with (NoiseEstimate::full_inverse_curvature).
struct NoiseStart {
    NoiseModel model;
    NoiseCurvature inverse_curvature = NoiseCurvature::Zero();
};

struct SmootherSetup {
    const PreparedInput &input;
    const AdjustConfig &config;
    const std::vector<Arc> &arcs;
    const UnknownLayout &layout;
    const Estimate &estimate;           // the adjusted solution: the nominal trajectory
    int64_t output_interval_us = 0;     // 0 = every IMU sample
    std::function<void()> check_cancel; // called before each arc of a pass (from its thread); may throw
    int threads = 1;                    // the arcs' walks run this many at a time
    // With noise_model estimate: an earlier adjustment's estimate (its noise_end) for the first
    // runs and the first estimate to start from; none: the settings' values, the estimate from
    // them or from the grade's figures the data fit better (best_noise_start).
    const NoiseStart *noise_start = nullptr;
    // With noise_model estimate: told each noise estimate and its std (the quasi-Newton steps'),
    // whether the adjustment is to be run again with it (adjustment.cpp: the least-squares stage
    // was weighed with a noise model the data reject). When it is, the smoother stops there
    // (SmootherResult::superseded): its further runs, about a nominal that model's adjustment
    // replaces, would all be done again about the new one.
    std::function<bool(const NoiseModel &, const NoiseModelStd &)> readjust_with;
    // With noise_model estimate, no noise_start and readjust_with: stop after the first noise
    // estimate, superseded when readjust_with says so, and at its start, before any estimate, when
    // that is the settings' figures rather than a grade's (best_noise_start after the first run
    // and its gross-error screen). adjustment.cpp asks so of a poor least-squares fit: whether the
    // data reject the noise model it was weighed with.
    bool first_estimate_only = false;
};

// What the output pass needs of a smoother run: the smoothed nodes, the nominal they are
// about, the noise model and the factor of the output variances.
struct SmoothedNodes {
    std::vector<Node> nodes;
    std::vector<std::size_t> arc_start; // the node of each arc's start
    Estimate estimate;                  // the nominal of the last run
    NoiseDensities q{};
    double variance_scale = 1.0;
};

struct SmootherResult {
    SmoothedNodes smoothed;              // for write_smoothed_trajectory
    std::vector<DgpsResidual> residuals; // of every DGPS fix used, in time order
    std::vector<char> rejected;          // per DGPS fix
    int64_t observations = 0;            // DGPS components of the accepted epochs
    int64_t redundancy = 0;              // observations minus the states the data had to fix
    double omega = 0.0;                  // sum of nu^T S^-1 nu over the accepted epochs
    double variance_scale = 1.0;         // sigma0^2 when the std were scaled a posteriori
    Eigen::Vector3d residual_rms_ned_m = Eigen::Vector3d::Zero();
    NoiseModel noise;        // the noise model used: estimated (noise_model estimate) or the settings'
    NoiseModelStd noise_std; // its std when estimated
    int noise_iterations = 0;
    bool noise_converged = false;
    std::array<bool, kNoiseGroups> noise_held{}; // held at their settings by the model selection
    // The grade whose typical figures the estimate started from, when the data fit them better
    // than the settings' (best_noise_start); none: the settings' or setup.noise_start.
    std::optional<ImuGrade> noise_start_grade;
    // The last estimate (noise_model estimate), for an adjustment that starts from it.
    std::optional<NoiseStart> noise_end;
    // The scale factors (accelerometer x y z, gyro x y z) as the smoother estimated them, with
    // their std; a group held at zero (Akaike's rule, smoother.cpp) has std 0.
    Eigen::Matrix<double, 6, 1> scale_factors = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> scale_factor_std = Eigen::Matrix<double, 6, 1>::Zero();
    std::array<bool, 2> scales_held{}; // accelerometer, gyro
    int64_t zupt_used = 0;             // zero-velocity updates (static periods), rejected included
    int64_t zupt_rejected = 0;
    // The lever arm of the last run's nominal: the settings' (or the least-squares stage's
    // estimate) unless the smoother moved it (lever_arm_step in smoother.cpp), with its std.
    Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();
    Eigen::Vector3d lever_arm_std = Eigen::Vector3d::Zero();
    bool lever_arm_moved = false;
    int relinearizations = 0;        // smoother runs, each about the nominal the one before smoothed
    double largest_correction = 0.0; // of the last run, in std: below 0.1 when the runs converged
    // Stopped at a noise estimate for a new adjustment (SmootherSetup::readjust_with):
    // of the above only noise, noise_std, noise_iterations, noise_converged, noise_held,
    // noise_start_grade and noise_end are set. With SmootherSetup::first_estimate_only and not
    // superseded, at most those are set: no nodes, nothing to write.
    bool superseded = false;
};

// Throws AdjustError when the smoother cannot run (an innovation covariance that is not
// positive). The output std are scaled by sigma0^2 when the global test fails upward (the
// rule of the least-squares stage). The trajectory itself comes from write_smoothed_trajectory.
SmootherResult smooth_trajectory(const SmootherSetup &setup);

// The output pass: every output epoch of the smoothed trajectory to the sink, in time order
// (the arcs walked `setup.threads` at a time, at most that many arcs' epochs held). The setup's
// estimate is ignored: the nominal is the smoothed nodes'.
void write_smoothed_trajectory(const SmootherSetup &setup, const SmoothedNodes &smoothed, const TrajectorySink &sink);

} // namespace geotraj::adjust
