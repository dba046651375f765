#include "service/adjust/adjustment.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/adjust/alignment.hpp"
#include "service/adjust/arc_pass.hpp"
#include "service/adjust/arcs.hpp"
#include "service/adjust/continuity.hpp"
#include "service/adjust/input_check.hpp"
#include "service/adjust/normal_system.hpp"
#include "service/adjust/parallel_for.hpp"
#include "service/adjust/rest_rates.hpp"
#include "service/adjust/smoother.hpp"
#include "service/adjust/static_periods.hpp"
#include "service/adjust/statistics.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iomanip>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace geotraj::adjust {

namespace {

using Clock = std::chrono::steady_clock;

// Corrections (in std) below which a step that fails to reduce v'Pv means convergence: the
// forward-difference design matrix leaves small corrections that no step can remove (the
// "largest correction" of the iteration log, printed by tests/adjust/accuracy_test.cpp).
constexpr double kNoiseFloor = 0.05;
// Iterations allowed to stage 1 (per start); it only has to get the initial values close.
constexpr int kStage1Iterations = 8;

// The state with its attitude turned about the local vertical (down) by angle_rad.
nav::NavState rotate_heading(const nav::NavState &x, double angle_rad) {
    nav::NavState y = x;
    y.q_bn = (Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ())) * x.q_bn).normalized();
    return y;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The output interval, µs (0: every IMU sample).
int64_t output_interval_us(const AdjustConfig &config) {
    return config.output_rate_hz > 0.0 ? std::llround(1e6 / config.output_rate_hz) : 0;
}

// Everything one iteration knows at the current estimate.
struct Linearized {
    std::vector<ArcLinearization> arcs;
    NormalSystem system;
    double ltpl = 0.0; // l^T P l at the estimate = v^T P v of the current solution
    int64_t observations = 0;
    // The corrections since the design matrix (the rows' A, the arcs' J_end) was computed, when
    // it was at another estimate (a chord step's, iterate); empty: computed at this one.
    Eigen::VectorXd design_offset;
};

class Adjuster {
public:
    Adjuster(const PreparedInput &input, const AdjustConfig &config, std::vector<Arc> arcs, const ProgressLog &log,
             const CancelCheck &cancelled)
        : input_(input), config_(config), arcs_(std::move(arcs)), log_(log), cancelled_(cancelled),
          rejected_(input.dgps.size(), 0) {
        layout_.arcs = static_cast<int>(arcs_.size());
        layout_.sensor_errors = nav::imu_error_count(config.sensor_errors);
        layout_.arc_biases = config.per_arc_biases && layout_.sensor_errors >= 6 && layout_.arcs > 1 &&
                             config.accel_bias_instability_mps2 > 0.0 && config.gyro_bias_instability_radps > 0.0;
        layout_.lever_arm = config.estimate_lever_arm;
        threads_ = worker_threads(config.threads);
    }

    const UnknownLayout &layout() const { return layout_; }
    std::vector<char> &rejected() { return rejected_; }
    // While frozen, the shared unknowns (sensor errors, lever arm) are held at their values.
    void set_frozen(bool frozen) { frozen_ = frozen; }
    double pass_time() const { return pass_time_; }
    double solve_time() const { return solve_time_; }

    Linearized linearize(const Estimate &est) const { return pass(est, false); }

    // v'Pv at est from the nominal copy alone, a twentieth of a pass (the design matrix of the
    // result is zero; the misclosures, the ties' and the priors' are those linearize gives):
    // what a Levenberg-Marquardt trial step is judged by before it is linearized in full.
    double ltpl_at(const Estimate &est) const { return pass(est, true).ltpl; }

    // The linearization at est with the design matrix of `design` and the misclosures, ties and
    // process noise of a pass of the nominal copy alone: what a chord step (iterate) needs, at
    // a twentieth of a pass. design_offset is left to the caller.
    Linearized linearize_with_design(const Estimate &est, const Linearized &design) const {
        return pass(est, true, &design);
    }

    // The same linearization with the current rejections (no pass over the IMU data).
    void reassemble(const Estimate &est, Linearized &lin) const {
        const auto t0 = Clock::now();
        const PassContext ctx{input_, config_, layout_, rejected_, false};
        for (auto &a : lin.arcs) {
            accumulate_rows(ctx, a);
        }
        lin.system = NormalSystem(layout_);
        lin.ltpl = 0.0;
        lin.observations = 0;
        assemble(est, lin);
        solve_time_ += seconds_since(t0);
    }

    NormalSystem::Solution solve(const Linearized &lin, double lambda, bool with_covariance) const {
        const auto t0 = Clock::now();
        NormalSystem::Solution s = lin.system.solve(lambda, with_covariance);
        solve_time_ += seconds_since(t0);
        return s;
    }

    Estimate corrected(const Estimate &est, const Eigen::VectorXd &dy) const {
        Estimate out = est;
        for (int k = 0; k < layout_.arcs; ++k) {
            const auto ku = static_cast<std::size_t>(k);
            const int a0 = layout_.arc_offset(k);
            out.arc_initial[ku] = apply_state_correction(est.arc_initial[ku], dy.segment<9>(a0));
            if (layout_.arc_biases) {
                out.arc_bias[ku] += dy.segment<6>(a0 + kArcStates);
            }
        }
        const int s0 = layout_.shared_offset();
        for (int s = 0; s < layout_.shared_sensor_errors(); ++s) {
            const int m = layout_.shared_param(s);
            nav::set_imu_error_param(out.errors, m, nav::imu_error_param(est.errors, m) + dy[s0 + s]);
        }
        if (layout_.lever_arm) {
            out.lever_arm_b += dy.segment<3>(s0 + layout_.lever_arm_offset());
        }
        return out;
    }

    // The output pass: the trajectory with std from the covariance of the final system.
    std::vector<TrajectoryEpoch> output(const Estimate &est, const Linearized &lin, const NormalSystem::Covariance &cov,
                                        double variance_scale) const {
        const auto t0 = Clock::now();
        const PassContext ctx{input_, config_, layout_, rejected_, false};
        std::vector<std::vector<TrajectoryEpoch>> parts(arcs_.size());
        const int64_t interval = output_interval_us(config_);
        parallel_for(0, layout_.arcs, threads_, [&](int k) {
            check_cancelled();
            const auto ku = static_cast<std::size_t>(k);
            // Sigma = L L^T; a covariance that is only semi-definite at rounding level gets a
            // diagonal jitter of 1e-12 of its largest variance
            Eigen::MatrixXd joint = cov.joint(k);
            Eigen::LLT<Eigen::MatrixXd> llt(joint);
            if (llt.info() != Eigen::Success) {
                joint.diagonal().array() += 1e-12 * joint.diagonal().maxCoeff();
                llt.compute(joint);
            }
            const Eigen::MatrixXd factor = llt.matrixL();
            OutputRequest req;
            req.covariance_factor = &factor;
            req.previous = &lin.arcs[ku];
            req.interval_us = interval;
            req.include_start = k == 0 || arcs_[ku].after_break;
            req.variance_scale = variance_scale;
            req.out = &parts[ku];
            parts[ku].reserve(arcs_[ku].imu_end - arcs_[ku].imu_begin + 1);
            linearize_arc(ctx, arcs_[ku], est, k, &req);
        });
        std::vector<TrajectoryEpoch> out;
        std::size_t n = 0;
        for (const auto &p : parts) {
            n += p.size();
        }
        out.reserve(n);
        for (auto &p : parts) {
            out.insert(out.end(), p.begin(), p.end());
        }
        pass_time_ += seconds_since(t0);
        return out;
    }

    // The v'Pv the stochastic model expects of a solution: E(v'Pv) = tr(P Sigma_vv) (Koch 1999
    // eq. 3.186), the redundancy when the observations' covariance is the weights' inverse. The
    // IMU noise adds to each epoch's misclosure the wander of the true trajectory from the arc's
    // deterministic one; the arc's initial values absorb its low frequencies, so take it at the
    // Brownian-bridge time a(T - a)/T, as the output std do (arc_pass.cpp), weighted as the epoch.
    double expected_ltpl(const Linearized &lin) const {
        double extra = 0.0;
        for (std::size_t k = 0; k < arcs_.size(); ++k) {
            const ArcLinearization &a = lin.arcs[k];
            const double T = static_cast<double>(arcs_[k].end_utime - arcs_[k].start_utime) * 1e-6;
            if (T <= 0.0) {
                continue;
            }
            for (const ObservationRow &row : a.rows) {
                if (rejected_[row.dgps_index]) {
                    continue;
                }
                const double t = static_cast<double>(input_.dgps[row.dgps_index].utime - arcs_[k].start_utime) * 1e-6;
                const Matrix9d S = noise_at(a, t * (T - t) / T);
                for (int i = 0; i < row.dim; ++i) {
                    extra += row.w[i] * S(i, i);
                }
            }
        }
        return static_cast<double>(lin.observations - layout_.total()) + extra;
    }

    void log(const std::string &s) const {
        if (log_) {
            log_(s);
        }
    }

    // Before each arc of a pass (from the pass's threads): stop when cancellation was asked for.
    void check_cancelled() const {
        if (cancelled_ && cancelled_()) {
            throw Cancelled("the adjustment was cancelled");
        }
    }

private:
    // One pass over the IMU data, arc by arc on the threads, and the normal system assembled.
    // With `design`, its rows' design matrix and end Jacobians replace the nominal pass's (zero).
    Linearized pass(const Estimate &est, bool nominal_only, const Linearized *design = nullptr) const {
        const auto t0 = Clock::now();
        PassContext ctx{input_, config_, layout_, rejected_, frozen_};
        ctx.nominal_only = nominal_only;
        Linearized lin{std::vector<ArcLinearization>(arcs_.size()), NormalSystem(layout_), 0.0, 0, {}};
        parallel_for(0, layout_.arcs, threads_, [&](int k) {
            check_cancelled();
            const auto ku = static_cast<std::size_t>(k);
            ArcLinearization a = linearize_arc(ctx, arcs_[ku], est, k);
            if (design != nullptr) {
                const ArcLinearization &d = design->arcs[ku];
                if (d.rows.size() != a.rows.size()) {
                    throw std::logic_error("Adjuster::pass: the design's rows are not the arc's fixes");
                }
                for (std::size_t i = 0; i < a.rows.size(); ++i) { // the same fixes in the same order
                    if (d.rows[i].dgps_index != a.rows[i].dgps_index) {
                        throw std::logic_error("Adjuster::pass: the design's rows are not the arc's fixes");
                    }
                    a.rows[i].A = d.rows[i].A;
                }
                a.J_end = d.J_end;
                accumulate_rows(ctx, a);
            }
            lin.arcs[ku] = std::move(a);
        });
        pass_time_ += seconds_since(t0);
        const auto t1 = Clock::now();
        assemble(est, lin);
        solve_time_ += seconds_since(t1);
        return lin;
    }

    // DGPS contributions of every arc plus the continuity pseudo-observations between arcs:
    // 0 = x_end(k) - x_start(k+1), weighted by the inverse of the IMU process noise over arc k.
    // Across a break of the IMU data the vehicle moved unobserved: no state tie there, and the
    // biases are tied over the arc plus the break.
    void assemble(const Estimate &est, Linearized &lin) const {
        NormalSystem &sys = lin.system;
        for (int k = 0; k < layout_.arcs; ++k) {
            const ArcLinearization &a = lin.arcs[static_cast<std::size_t>(k)];
            sys.diag(k) += a.N_aa;
            sys.border(k) += a.N_as;
            sys.shared() += a.N_ss;
            sys.rhs_arc(k) += a.n_a;
            sys.rhs_shared() += a.n_s;
            lin.ltpl += a.ltpl;
            lin.observations += a.observations;
        }
        for (int k = 0; k + 1 < layout_.arcs; ++k) {
            const ArcLinearization &a = lin.arcs[static_cast<std::size_t>(k)];
            const Arc &next = arcs_[static_cast<std::size_t>(k) + 1];
            if (!next.after_break) {
                tie_states(est, lin, k);
            }
            if (layout_.arc_biases) {
                // 0 = b(k) - b(k+1), weighted by the bias random walk over the arc,
                // variance 2 sigma^2 T / tau (Groves eq. 14.85 for T << tau)
                const double T =
                    a.noise_t_s.back() +
                    static_cast<double>(next.start_utime - arcs_[static_cast<std::size_t>(k)].end_utime) * 1e-6;
                const double tau = config_.bias_correlation_time_s;
                Eigen::Matrix<double, 6, 1> w;
                w.head<3>().setConstant(tau / (2.0 * T * std::pow(config_.accel_bias_instability_mps2, 2)));
                w.tail<3>().setConstant(tau / (2.0 * T * std::pow(config_.gyro_bias_instability_radps, 2)));
                const auto &b0 = est.arc_bias[static_cast<std::size_t>(k)];
                const auto &b1 = est.arc_bias[static_cast<std::size_t>(k) + 1];
                const Eigen::Matrix<double, 6, 1> lb = -(b0 - b1);
                for (int i = 0; i < 6; ++i) {
                    const int c = kArcStates + i;
                    sys.diag(k)(c, c) += w[i];
                    sys.diag(k + 1)(c, c) += w[i];
                    sys.lower(k)(c, c) -= w[i];
                    sys.rhs_arc(k)[c] += w[i] * lb[i];
                    sys.rhs_arc(k + 1)[c] -= w[i] * lb[i];
                    lin.ltpl += w[i] * lb[i] * lb[i];
                }
                lin.observations += 6;
            }
        }
        constrain_priors(est, lin);
    }

    // The state tie between arc k and arc k + 1.
    void tie_states(const Estimate &est, Linearized &lin, int k) const {
        NormalSystem &sys = lin.system;
        const int S = layout_.shared();
        const int B = layout_.arc_block();
        // d(next arc's initial nav state)/d(its arc block): [I 0]
        Eigen::MatrixXd E = Eigen::MatrixXd::Zero(9, B);
        E.leftCols(9).setIdentity();
        const ArcLinearization &a = lin.arcs[static_cast<std::size_t>(k)];
        const Vector9d l = -state_difference(a.end_state, est.arc_initial[static_cast<std::size_t>(k) + 1]);
        const Matrix9d W = a.noise.back().inverse();
        const Eigen::MatrixXd Ja = a.J_end.leftCols(B);
        const Eigen::MatrixXd Js = a.J_end.rightCols(S);
        sys.diag(k) += Ja.transpose() * W * Ja;
        sys.diag(k + 1) += E.transpose() * W * E;
        sys.lower(k) += -E.transpose() * W * Ja;
        sys.border(k) += Ja.transpose() * W * Js;
        sys.border(k + 1) += -E.transpose() * W * Js;
        sys.shared() += Js.transpose() * W * Js;
        sys.rhs_arc(k) += Ja.transpose() * W * l;
        sys.rhs_arc(k + 1) += -E.transpose() * W * l;
        sys.rhs_shared() += Js.transpose() * W * l;
        lin.ltpl += l.dot(W * l);
        lin.observations += 9;
    }

    void constrain_priors(const Estimate &est, Linearized &lin) const {
        NormalSystem &sys = lin.system;
        const int S = layout_.shared();
        // A-priori constraints of the sensor errors (the first arc's biases when they are per
        // arc) and of the lever arm: 0 = x - x_prior, weight 1/sigma^2.
        auto constrain = [&](double &diag, double &rhs, double value, double sigma) {
            const double w = 1.0 / (sigma * sigma);
            diag += w;
            rhs += -value * w;
            lin.ltpl += value * value * w;
            lin.observations += 1;
            if (frozen_) {
                // a weight far above any data: the correction of this unknown is ~0
                diag += 1e12 * diag;
            }
        };
        if (layout_.arc_biases) {
            for (int m = 0; m < 6; ++m) {
                const int c = kArcStates + m;
                constrain(sys.diag(0)(c, c), sys.rhs_arc(0)[c], est.arc_bias[0][m] - prior_centre(m), prior_std(m));
                for (int k = 1; k < layout_.arcs && frozen_; ++k) {
                    sys.diag(k)(c, c) += 1e12 * sys.diag(k)(c, c);
                }
            }
        }
        for (int i = 0; i < S; ++i) {
            const int m = layout_.shared_param(i);
            const double value = m >= 0 ? nav::imu_error_param(est.errors, m) - prior_centre(m)
                                        : est.lever_arm_b[i - layout_.lever_arm_offset()] -
                                              config_.lever_arm_m[i - layout_.lever_arm_offset()];
            constrain(sys.shared()(i, i), sys.rhs_shared()[i], value,
                      m >= 0 ? prior_std(m) : config_.lever_arm_prior_m);
        }
    }

    // The a-priori value of sensor-error parameter m: zero but for the gyro biases a rest shows.
    double prior_centre(int m) const { return m >= 3 && m < 6 ? input_.gyro_bias_prior_centre_radps[m - 3] : 0.0; }

    // The a-priori std of sensor-error parameter m.
    double prior_std(int m) const {
        if (m < 3) {
            return config_.accel_bias_prior_mps2;
        }
        if (m < 6) {
            return config_.gyro_bias_prior_radps;
        }
        if (m < 12) {
            return config_.scale_prior;
        }
        return config_.g_sens_prior;
    }

    const PreparedInput &input_;
    const AdjustConfig &config_;
    std::vector<Arc> arcs_;
    const ProgressLog &log_;
    const CancelCheck &cancelled_;
    UnknownLayout layout_;
    std::vector<char> rejected_;
    int threads_ = 1;
    bool frozen_ = false;
    mutable double pass_time_ = 0.0;
    mutable double solve_time_ = 0.0;
};

struct IterationResult {
    bool converged = false;
    int iterations = 0;
    std::string note;
};

// The largest |v_i| / std_i of a vector over the unknowns, and its index.
struct LargestRatio {
    double ratio = 0.0;
    int index = 0;
};

LargestRatio largest_in_std(const UnknownLayout &layout, const Eigen::VectorXd &v,
                            const NormalSystem::Covariance &cov) {
    LargestRatio r;
    for (int i = 0; i < layout.total(); ++i) {
        const double ratio = std::abs(v[i]) / std::max(cov.std(layout, i), 1e-300);
        if (ratio > r.ratio) {
            r = {ratio, i};
        }
    }
    return r;
}

// The largest correction the undamped normal equations of lin propose, in std.
double largest_correction_std(const Adjuster &adj, const Linearized &lin) {
    const NormalSystem::Solution s = adj.solve(lin, 0.0, true);
    return largest_in_std(adj.layout(), s.dy, s.covariance).ratio;
}

// Gauss-Newton with Levenberg-Marquardt damping: a trial step is kept when it does not
// increase v^T P v; otherwise lambda grows tenfold and the step is recomputed from the same
// normal equations. `lin` ends at the final estimate.
// While the estimate stays within reuse_std of where the design matrix was computed, the steps
// reuse it and only the nominal copy is mechanized (the chord or simplified Newton method;
// Dennis & Schnabel 1983 §5.4, Kelley 1995 §5.4): they converge at the rate the matrix differs
// from the current one, and to where A_0^T P v = 0 instead of A^T P v = 0, a difference of the
// order of that rate times the residuals; so the least-squares stage ends with the design matrix
// at its solution (adjust_once). Within a few std the problem is linear to about a percent: after
// one epoch is rejected from a converged solution, the first step moves it by about 2 std and the
// next by 1-2 % of that. A reused matrix whose step does not at least halve the one before, or
// whose step v'Pv rejects, is computed again at the estimate.
IterationResult iterate(const Adjuster &adj, Estimate &est, Linearized &lin, int max_iterations, double tolerance,
                        double reuse_std) {
    IterationResult r;
    double lambda = 0.0;
    double last_worst = 1e300; // of the step taken before
    const UnknownLayout &layout = adj.layout();
    while (r.iterations < max_iterations) {
        const NormalSystem::Solution sol = adj.solve(lin, lambda, lambda == 0.0);
        // The stop test on the undamped quantities: a damped step and the damped covariance are
        // both shrunk by about 1/(1 + lambda), and their ratio would stop the iterations early.
        const NormalSystem::Solution undamped = lambda == 0.0 ? sol : adj.solve(lin, 0.0, true);
        const LargestRatio largest = largest_in_std(layout, undamped.dy, undamped.covariance);
        const double worst = largest.ratio;
        const int worst_i = largest.index;
        // the trial's distance from where the design matrix was computed, in std
        const Eigen::VectorXd offset =
            lin.design_offset.size() > 0 ? Eigen::VectorXd(lin.design_offset + sol.dy) : sol.dy;
        const double drift = largest_in_std(layout, offset, undamped.covariance).ratio;
        if (worst < tolerance && r.iterations > 0) {
            // the step the current normal equations propose is negligible: converged
            r.converged = true;
            return r;
        }
        Estimate trial = adj.corrected(est, sol.dy);
        // Undamped, a step is mostly taken: linearized at once, with the design matrix it was
        // computed from while that is close. Damped (after a step that was not), it is judged by
        // its v'Pv from the nominal copy alone and linearized in full only when taken (the same
        // v'Pv: the nominal copy is mechanized alike either way).
        std::optional<Linearized> trial_lin;
        const bool reused = lin.design_offset.size() > 0;
        if (lambda == 0.0 && reuse_std > 0.0 && drift <= reuse_std && !(reused && worst > 0.5 * last_worst)) {
            trial_lin = adj.linearize_with_design(trial, lin);
            trial_lin->design_offset = offset;
        } else if (lambda == 0.0) {
            trial_lin = adj.linearize(trial);
        }
        const double trial_ltpl = trial_lin ? trial_lin->ltpl : adj.ltpl_at(trial);
        auto take = [&] {
            est = std::move(trial);
            lin = trial_lin ? std::move(*trial_lin) : adj.linearize(est);
        };
        ++r.iterations;
        std::ostringstream msg;
        msg << "iteration " << r.iterations << ": v'Pv " << lin.ltpl << " -> " << trial_ltpl << ", largest correction "
            << worst << " std";
        const bool finite = std::isfinite(trial_ltpl);
        if (finite && std::abs(trial_ltpl - lin.ltpl) <= 1e-8 * lin.ltpl && worst < 1.0) {
            // v'Pv no longer changes beyond rounding: the remaining corrections are the noise of
            // the numerical derivatives, and further steps cannot improve the solution
            adj.log(msg.str() + ": v'Pv stationary, converged");
            if (trial_ltpl <= lin.ltpl) {
                take();
            }
            r.converged = true;
            return r;
        }
        if (finite && trial_ltpl <= lin.ltpl * (1.0 + 1e-9) + 1e-12) {
            take();
            last_worst = worst;
            lambda = lambda > 1e-7 ? lambda / 10.0 : 0.0;
            adj.log(msg.str() + (lambda > 0.0 ? " (damped)" : ""));
        } else if (reused && lambda == 0.0) {
            // the step of a reused design matrix: the matrix at the estimate before any damping
            adj.log(msg.str() + ": rejected, the design matrix computed again");
            lin = adj.linearize(est);
        } else if (worst < kNoiseFloor) {
            // a step of a few hundredths of a std that does not reduce v'Pv: the iterations
            // have reached the noise of the numerical derivatives
            adj.log(msg.str() + ": not better, at the noise floor, converged");
            r.converged = true;
            return r;
        } else {
            adj.log(msg.str() + ": rejected, more damping");
            lambda = lambda == 0.0 ? 1e-3 : lambda * 10.0;
            if (lambda > 1e8) {
                if (worst < tolerance) { // no further decrease possible, already at the minimum
                    r.converged = true;
                    return r;
                }
                throw AdjustError("the iterations diverge: no step reduces v'Pv (" + std::to_string(lin.ltpl) +
                                  ") even with strong damping; the initial values are too far off or the data "
                                  "are inconsistent");
            }
        }
        const int B = layout.arc_block();
        const std::string name = worst_i < layout.shared_offset()
                                     ? "arc " + std::to_string(worst_i / B) + " " + arc_state_name(worst_i % B)
                                     : shared_name(layout, worst_i - layout.shared_offset());
        r.note = "the largest correction in the last iteration was " + std::to_string(worst) + " std (" + name + ")";
    }
    return r;
}

// Standardized residuals of one observation row: w_i = v_i / sqrt(Qvv_ii), and the test
// statistic of the whole epoch T = v^T Qvv^-1 v (chi^2 with dim degrees of freedom), with
// Qvv = P^-1 -/+ A Sigma A^T (minus for observations in the adjustment, plus for rejected
// ones, whose residual is a prediction; Koch 1999 eq. 3.111, Teunissen 2000 §4.6).
struct EpochTest {
    Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
    double T = 0.0;
};

EpochTest epoch_test(const ObservationRow &row, const Eigen::MatrixXd &joint, bool included) {
    const int d = row.dim;
    const Eigen::MatrixXd A = row.A.topRows(d);
    Eigen::MatrixXd Q = A * joint * A.transpose();
    if (included) {
        Q = -Q;
    }
    Q.diagonal() += row.w.head(d).cwiseInverse();
    const Eigen::VectorXd v = -row.l.head(d);
    EpochTest t;
    double w_squared = 0.0; // the T of uncorrelated components, where Q is not positive definite
    for (int i = 0; i < d; ++i) {
        t.w[i] = Q(i, i) > 0.0 ? v[i] / std::sqrt(Q(i, i)) : 0.0;
        w_squared += t.w[i] * t.w[i];
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Q);
    t.T = ldlt.info() == Eigen::Success && ldlt.isPositive() ? v.dot(ldlt.solve(v)) : w_squared;
    return t;
}

// sigma0 and the global test of v'Pv (or the sum of the normalized innovations) against
// chi^2(redundancy) at significance alpha (Koch 1999 §4.1.5), from sum.redundancy.
void set_global_test(AdjustSummary &sum, double statistic, double alpha) {
    sum.global_test_statistic = statistic;
    sum.sigma0 = sum.redundancy > 0 ? std::sqrt(statistic / static_cast<double>(sum.redundancy)) : 0.0;
    sum.global_test_passed = false;
    if (sum.redundancy > 0) {
        const double r = static_cast<double>(sum.redundancy);
        sum.global_test_lower = chi2_quantile(alpha / 2.0, r);
        sum.global_test_upper = chi2_quantile(1.0 - alpha / 2.0, r);
        sum.global_test_passed = statistic >= sum.global_test_lower && statistic <= sum.global_test_upper;
    }
}

// The noise model in the units of the settings: a density q = c^2 s^2 shown as s, its std by
// linear propagation, s_std = q_std / (2 sqrt(q)) / c.
std::vector<EstimatedParameter> noise_parameters(const NoiseModel &m, const NoiseModelStd &sd,
                                                 const AdjustConfig &config) {
    constexpr double kDegPerRad = 180.0 / M_PI;
    const double tau = config.bias_correlation_time_s;
    std::vector<EstimatedParameter> out;
    auto add = [&](const std::string &name, double q, double q_std, double factor, const std::string &unit) {
        const double s = std::sqrt(std::max(q, 0.0));
        out.push_back({name, s * factor, s > 0.0 ? q_std / (2.0 * s) * factor : 0.0, unit});
    };
    add("vrw", m.q[kVrw], sd.q[kVrw], 60.0, "m/s/sqrt(h)");
    add("arw", m.q[kArw], sd.q[kArw], kDegPerRad * 60.0, "deg/sqrt(h)");
    // the bias walk density 2 sigma^2 / tau as the instability sigma at the set correlation time
    add("accel_bias_instability", m.q[kAccelBiasWalk] * tau / 2.0, sd.q[kAccelBiasWalk] * tau / 2.0, 1e5, "mGal");
    add("gyro_bias_instability", m.q[kGyroBiasWalk] * tau / 2.0, sd.q[kGyroBiasWalk] * tau / 2.0, kDegPerRad * 3600.0,
        "deg/h");
    // the DGPS error walk 2 sigma^2 / tau_d likewise, at the set dgps_correlation_time_s
    const double tau_d = config.dgps_correlation_time_s;
    add("dgps_correlated_std_horizontal", m.q[kDgpsHorizontalWalk] * tau_d / 2.0,
        sd.q[kDgpsHorizontalWalk] * tau_d / 2.0, 1.0, "m");
    add("dgps_correlated_std_vertical", m.q[kDgpsVerticalWalk] * tau_d / 2.0, sd.q[kDgpsVerticalWalk] * tau_d / 2.0,
        1.0, "m");
    const std::array<const char *, kDgpsGroups> names = {
        "dgps_std_factor_horizontal",           "dgps_std_factor_vertical",           "dgps_std_factor_velocity",
        "dgps_std_factor_horizontal_not_fixed", "dgps_std_factor_vertical_not_fixed", "zupt_std_factor"};
    for (std::size_t g = 0; g < kDgpsGroups; ++g) {
        if (sd.r_count[g] > 0 || (config.noise_model == NoiseModelMode::Fixed && g < kHorizontalNotFixed)) {
            add(names[g], m.r[g], sd.r[g], 1.0, "");
        }
    }
    return out;
}

} // namespace

namespace {

// The lever arm as the smoother has it, when it estimated or moved it: the parameters list it
// (lever_arm_x y z, after the sensor errors) with the smoother's std.
void update_lever_arm(AdjustResult &result, const SmootherResult &sm) {
    result.lever_arm_m = sm.lever_arm_b;
    const char *names[] = {"lever_arm_x", "lever_arm_y", "lever_arm_z"};
    for (int i = 0; i < 3; ++i) {
        auto p = std::find_if(result.parameters.begin(), result.parameters.end(),
                              [&](const EstimatedParameter &e) { return e.name == names[i]; });
        if (p == result.parameters.end()) {
            result.parameters.push_back({names[i], 0.0, 0.0, "m"});
            p = std::prev(result.parameters.end());
        }
        p->value = sm.lever_arm_b[i];
        p->std = sm.lever_arm_std[i];
    }
}

// The scale factors of the result (parameters and sensor_errors) as the smoother estimated them.
void update_scale_factors(AdjustResult &result, const SmootherResult &sm) {
    const auto names = nav::imu_error_names(nav::ImuErrorSet::BiasScale);
    for (EstimatedParameter &p : result.parameters) {
        for (int m = 6; m < 12; ++m) {
            if (p.name == names[static_cast<std::size_t>(m)]) {
                p.value = sm.scale_factors[m - 6];
                p.std = sm.scale_factor_std[m - 6];
            }
        }
    }
    result.sensor_errors.accel_scale = sm.scale_factors.head<3>();
    result.sensor_errors.gyro_scale = sm.scale_factors.tail<3>();
}

// At most one epoch per IMU sample, or per output interval.
std::size_t epoch_bound(const std::vector<nav::ImuSample> &imu, const AdjustConfig &config) {
    if (imu.empty()) {
        return 0;
    }
    if (config.output_rate_hz <= 0.0) {
        return imu.size() + 1;
    }
    const double span_s = static_cast<double>(imu.back().utime - imu.front().utime) * 1e-6;
    return std::min(imu.size() + 1, static_cast<std::size_t>(std::max(span_s, 0.0) * config.output_rate_hz) + 2);
}

// What the output pass of a solution needs once it is the one chosen: the prepared input (shared
// by all the solutions of a run) with this solution's static periods and gyro-bias centre, its
// arcs and layout, and the smoothed nodes (or, without the smoother, the arcs' trajectory).
struct PendingOutput {
    PreparedInput *input = nullptr;
    std::vector<TimeSpan> static_periods;
    Eigen::Vector3d gyro_bias_prior_centre_radps = Eigen::Vector3d::Zero();
    AdjustConfig config;
    std::vector<Arc> arcs;
    UnknownLayout layout;
    SmoothedNodes smoothed;                  // with the smoother
    std::vector<TrajectoryEpoch> trajectory; // without
};

// The settings with the noise model the smoother estimated, for the components the data
// determined (std below half the value) that differ from the settings by more than a factor
// of 2 in std; nullopt when there is none.
std::optional<AdjustConfig> with_estimated_noise(const AdjustConfig &config, const NoiseModel &model,
                                                 const NoiseModelStd &sd) {
    AdjustConfig next = config;
    const NoiseDensities set = noise_densities(config);
    bool changed = false;
    const double tau = config.bias_correlation_time_s;
    for (int g = 0; g <= kGyroBiasWalk; ++g) { // the DGPS error walks are the smoother's alone
        const auto gu = static_cast<std::size_t>(g);
        const double q = model.q[gu];
        if (!(sd.q[gu] < 0.5 * q) || std::abs(std::log(q / set[gu])) < std::log(4.0)) {
            continue;
        }
        changed = true;
        switch (g) {
        case kVrw:
            next.vrw_mps_per_sqrt_s = std::sqrt(q);
            break;
        case kArw:
            next.arw_rad_per_sqrt_s = std::sqrt(q);
            break;
        case kAccelBiasWalk:
            next.accel_bias_instability_mps2 = std::sqrt(q * tau / 2.0);
            break;
        default: // kGyroBiasWalk
            next.gyro_bias_instability_radps = std::sqrt(q * tau / 2.0);
            break;
        }
    }
    if (!changed) {
        return std::nullopt; // the same settings again would give the same solution
    }
    return next;
}

// A solution of adjust_once: its result without the trajectory, and what writes that.
struct Candidate {
    AdjustResult result;
    std::unique_ptr<PendingOutput> output;
    std::optional<NoiseStart> noise_end; // the smoother's last noise estimate (noise_model estimate)
    // Stopped at a noise estimate of the smoother, which the adjustment is to be run again with
    // (adjust_once's `readjust`): only its noise model, iterations and times are set.
    bool superseded = false;
};

// One solution from the prepared input `in` (prepare_input of `input` with settings that
// prepare it as `config` would: the grades' presets and the estimated noise model do not
// change it); sets in's static periods and gyro-bias centre for this config. With `readjust`,
// the smoother stops at a noise estimate when with_estimated_noise, given the quasi-Newton
// steps' std, would have the adjustment run again with it (Candidate::superseded).
Candidate adjust_once(const AdjustInput &input, PreparedInput &in, const AdjustConfig &config, const ProgressLog &log,
                      const CancelCheck &cancelled, const NoiseStart *noise_start = nullptr, bool readjust = false) {
    const auto t_start = Clock::now();
    validate(config);
    in.gyro_bias_prior_centre_radps.setZero();
    in.static_periods = find_static_periods(in.imu, in.dgps, config.gyro_bias_prior_radps);
    // gyros too poor to show the earth rate: their biases start from, and are held to their
    // prior about, what the rest shows (rest_rates.hpp)
    const std::optional<Eigen::Vector3d> rest_bias =
        in.dgps.empty() ? std::nullopt : poor_gyro_bias_at_rest(in.imu, in.static_periods, in.dgps.front().pos.lat_rad);
    if (rest_bias) {
        in.gyro_bias_prior_centre_radps = *rest_bias;
    }
    std::vector<Arc> arcs = make_arcs(in, config.arc_length_s);
    Adjuster adj(in, config, arcs, log, cancelled);
    const UnknownLayout &layout = adj.layout();

    check_stretches(in, arcs);
    // Redundancy before any work: DGPS components plus continuity must exceed the unknowns.
    int64_t n_obs = int64_t{9} * (layout.arcs - 1 - static_cast<int64_t>(in.breaks.size()));
    for (const auto &f : in.dgps) {
        n_obs += f.has_velocity && config.use_dgps_velocity ? 6 : 3;
    }
    if (n_obs <= layout.total()) {
        throw AdjustError("too few DGPS epochs: " + std::to_string(in.dgps.size()) + " epochs give " +
                          std::to_string(n_obs) + " observations for " + std::to_string(layout.total()) +
                          " unknowns (" + std::to_string(layout.arcs) + " arcs of 9 initial values and " +
                          std::to_string(layout.shared()) + " sensor errors / lever arm)");
    }

    AdjustResult result;
    auto pending = std::make_unique<PendingOutput>();
    AdjustSummary &sum = result.summary;
    // The smoother stopped at a noise estimate that the adjustment is to be run again with
    // (readjust): this adjustment's figures and that estimate.
    auto superseded_by = [&](SmootherResult &sm, Clock::time_point t_smooth) {
        sum.smoother_time_s = seconds_since(t_smooth);
        sum.noise_iterations = sm.noise_iterations;
        sum.noise_converged = sm.noise_converged;
        sum.noise_start = sm.noise_start_grade ? to_string(*sm.noise_start_grade) : "";
        sum.mechanization_time_s = adj.pass_time();
        sum.solve_time_s = adj.solve_time();
        sum.processing_time_s = seconds_since(t_start);
        result.noise_model = sm.noise;
        result.noise_model_std = sm.noise_std;
        return Candidate{std::move(result), nullptr, std::move(sm.noise_end), true};
    };
    std::function<bool(const NoiseModel &, const NoiseModelStd &)> readjust_with;
    if (readjust) {
        readjust_with = [&config](const NoiseModel &m, const NoiseModelStd &sd) {
            return with_estimated_noise(config, m, sd).has_value();
        };
    }
    // the smoother about a least-squares solution `nominal` of this adjustment (which outlives it)
    auto smoother_setup = [&](const Estimate &nominal) {
        return SmootherSetup{in,
                             config,
                             arcs,
                             layout,
                             nominal,
                             output_interval_us(config),
                             [&] { adj.check_cancelled(); },
                             worker_threads(config.threads),
                             noise_start,
                             readjust_with};
    };
    sum.static_periods = in.static_periods;
    sum.gyro_bias_at_rest_radps = rest_bias;
    Estimate est;
    est.lever_arm_b = config.lever_arm_m;
    est.errors.gyro_bias_radps = in.gyro_bias_prior_centre_radps;
    if (layout.arc_biases) {
        Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
        b.tail<3>() = in.gyro_bias_prior_centre_radps;
        est.arc_bias.assign(arcs.size(), b);
    }
    for (std::size_t k = 0; k < arcs.size(); ++k) {
        if (k == 0 && input.initial_state) {
            est.arc_initial.push_back(*input.initial_state);
            sum.alignment_method = "given by the user";
            continue;
        }
        const Alignment a =
            align_at(in.imu, stretch_fixes(in, arcs, k), in.static_periods, arcs[k].start_utime, config.lever_arm_m);
        est.arc_initial.push_back(a.state);
        if (k == 0) {
            sum.alignment_method = a.method;
        }
    }
    adj.log("initial values: " + sum.alignment_method + "; " + std::to_string(arcs.size()) + " arcs, " +
            std::to_string(layout.total()) + " unknowns");

    // Stage 1: the initial values alone, sensor errors held at their start values. Far-off
    // initial values (degrees of heading) otherwise leak into the sensor errors in the first,
    // most nonlinear steps and the iterations can settle in a wrong minimum. Stage 2: all
    // unknowns. Heading is the one initial value whose error can be arbitrarily large
    // (gyrocompassing with poor gyros, a wrong alignment), and a start 180 deg off sits on a
    // saddle of v'Pv: when the two stages end with a poor fit, starts turned by 90, 180 and
    // 270 deg are solved too and the best is kept.
    if (config.initial_heading_offset_rad != 0.0) {
        for (auto &x : est.arc_initial) {
            x = rotate_heading(x, config.initial_heading_offset_rad);
        }
    }
    struct Start { // a start after stage 1
        Estimate est;
        int iterations = 0;
        double ltpl = 0.0;     // v'Pv at the end of stage 1
        double variance = 0.0; // v'Pv per degree of freedom there
    };
    struct Attempt {
        Estimate est;
        Linearized lin;
        IterationResult it;
        double stage1_ltpl = 0.0;
        double stage1_variance = 0.0;
        double fit = 0.0; // v'Pv per degree of freedom
    };
    // the degrees of freedom of a linearization, at least 1
    auto dof_of = [&](const Linearized &l) {
        return std::max<double>(static_cast<double>(l.observations - layout.total()), 1.0);
    };
    // the design matrix reused where a smoother relinearizes about the solution (iterate)
    const double reuse_std = config.smoother ? config.design_reuse_std : 0.0;
    auto stage1 = [&](Estimate e) {
        adj.set_frozen(true);
        Linearized l0 = adj.linearize(e);
        const IterationResult r0 = iterate(adj, e, l0, kStage1Iterations, 0.1, reuse_std);
        adj.set_frozen(false);
        return Start{std::move(e), r0.iterations, l0.ltpl, l0.ltpl / dof_of(l0)};
    };
    auto stage2 = [&](Start s0) {
        Linearized l = adj.linearize(s0.est);
        IterationResult r = iterate(adj, s0.est, l, config.max_iterations, config.convergence_tolerance, reuse_std);
        r.iterations += s0.iterations;
        const double fit = l.ltpl / dof_of(l);
        return Attempt{std::move(s0.est), std::move(l), r, s0.ltpl, s0.variance, fit};
    };
    Attempt best = stage2(stage1(est));
    sum.iterations += best.it.iterations;
    // A start from a wrong heading misses by metres to kilometres in the turns: the heading search
    // runs when v'Pv fails the global test's upper bound about the v'Pv the stochastic model
    // expects (expected_ltpl), v'Pv taken as that expectation times chi^2(f)/f. The turned starts
    // are judged by stage 1 (the initial values alone, the cheap passes): only the one that fits
    // best there is solved in full, if it beats the start's stage 1 by more than one parameter's
    // worth (the chi^2(1) quantile at the fit's own variance factor; a start turned into the same
    // minimum differs by rounding).
    const double dof = dof_of(best.lin);
    const double poor_above =
        adj.expected_ltpl(best.lin) / dof * chi2_quantile(1.0 - config.global_test_alpha / 2.0, dof);
    adj.log("solved from the initial values: v'Pv " + std::to_string(best.lin.ltpl) + "; a heading search above " +
            std::to_string(poor_above));
    if (config.heading_search && best.lin.ltpl > poor_above) {
        const double better_by = best.stage1_variance * chi2_quantile(1.0 - config.global_test_alpha, 1.0);
        std::optional<Start> turned;
        for (int turn = 1; turn < 4; ++turn) {
            Estimate e = est;
            for (auto &x : e.arc_initial) {
                x = rotate_heading(x, turn * M_PI / 2.0);
            }
            Start a = stage1(std::move(e));
            sum.iterations += a.iterations;
            adj.log("heading search: start turned by " + std::to_string(90 * turn) + " deg: v'Pv " +
                    std::to_string(a.ltpl) + " after stage 1 (the start's " + std::to_string(best.stage1_ltpl) + ")");
            if (a.ltpl < (turned ? turned->ltpl : best.stage1_ltpl - better_by)) {
                turned = std::move(a);
            }
        }
        if (turned) {
            turned->iterations = 0; // counted above
            Attempt a = stage2(std::move(*turned));
            sum.iterations += a.it.iterations;
            adj.log("heading search: the best turned start solved: v'Pv per degree of freedom " +
                    std::to_string(a.fit) + " (the start's " + std::to_string(best.fit) + ")");
            if (a.fit < best.fit) {
                best = std::move(a);
            }
        }
    }
    if (readjust && noise_start == nullptr && best.lin.ltpl > poor_above && config.smoother &&
        config.noise_model == NoiseModelMode::Estimate) {
        // A poor fit that the heading search has not mended may be a noise model that does not
        // fit the IMU (navigation-grade defaults on a MEMS unit weigh the ties decades too tight).
        // That is tested before the outlier rounds: the smoother's first run about this solution
        // and the likelihood of each grade's typical figures, the start of its noise estimate.
        // When a grade's figures fit better than the settings', the estimate follows; when it
        // differs clearly from the settings, the adjustment is run again with it, and outlier
        // rounds under the settings would only have tested the data against a model they reject.
        // (Before the heading search, a start far off looks like a noisy IMU as well.)
        const auto t_probe = Clock::now();
        SmootherSetup probe = smoother_setup(best.est); // noise_start is null here
        probe.first_estimate_only = true;
        try {
            SmootherResult sm = smooth_trajectory(probe);
            if (sm.superseded) {
                adj.log("the noise model the data show is not the settings': the adjustment is to be run again "
                        "with it");
                return superseded_by(sm, t_probe);
            }
        } catch (const AdjustError &e) {
            // about a solution before its outlier rounds; the smoother runs again after them
            adj.log(std::string("the noise model's test about the first solution failed: ") + e.what());
        }
    }
    est = std::move(best.est);
    Linearized lin = std::move(best.lin);
    IterationResult it = best.it;
    // Outlier test per DGPS epoch: T ~ chi^2(dim) at significance outlier_alpha. With the
    // smoother the epochs are tested on its smoothed residuals, whose covariance has the IMU
    // noise in it (smoother.hpp), and this stage only takes out the gross errors that would
    // pull the nominal the smoother starts from.
    const double alpha = config.smoother ? kGrossErrorAlpha : config.outlier_alpha;
    const double t_crit3 = chi2_quantile(1.0 - alpha, 3.0);
    const double t_crit6 = chi2_quantile(1.0 - alpha, 6.0);
    const double t_median3 = chi2_quantile(0.5, 3.0), t_median6 = chi2_quantile(0.5, 6.0);
    const double mask_s = config.arc_length_s > 0.0 ? std::min(config.arc_length_s, 10.0) : 10.0;
    NormalSystem::Covariance cov;
    std::vector<EpochTest> tests(in.dgps.size());
    int rejection_iterations = 0;
    bool reaccepted = false;
    for (int round = 0;; ++round) {
        if (round > 0) {
            it = iterate(adj, est, lin, config.max_iterations - rejection_iterations, config.convergence_tolerance,
                         reuse_std);
            sum.iterations += it.iterations;
            rejection_iterations += it.iterations;
        }
        cov = adj.solve(lin, 0.0, true).covariance;

        struct Candidate {
            double ratio; // T / critical value
            std::size_t j;
        };
        std::vector<Candidate> cand, back;
        std::vector<double> to_median; // of the included epochs: T over its chi^2 median
        for (int k = 0; k < layout.arcs; ++k) {
            const Eigen::MatrixXd joint = cov.joint(k);
            for (const ObservationRow &row : lin.arcs[static_cast<std::size_t>(k)].rows) {
                tests[row.dgps_index] = epoch_test(row, joint, !adj.rejected()[row.dgps_index]);
                if (!adj.rejected()[row.dgps_index]) {
                    to_median.push_back(tests[row.dgps_index].T / (row.dim == 3 ? t_median3 : t_median6));
                }
            }
        }
        // Tested over the scale the median test shows: with a noise model too tight for the
        // IMU (the settings' before the smoother has estimated one) every epoch's test is
        // inflated alike, and the test at face value would reject the largest misfits of the
        // model, round after round, until the iterations ran out.
        const double scale = median_test_scale(std::move(to_median));
        for (const auto &a : lin.arcs) {
            for (const ObservationRow &row : a.rows) {
                const bool included = !adj.rejected()[row.dgps_index];
                const double ratio = tests[row.dgps_index].T / (scale * (row.dim == 3 ? t_crit3 : t_crit6));
                if (included && ratio > 1.0) {
                    cand.push_back({ratio, row.dgps_index});
                } else if (!included && ratio < 1.0) {
                    back.push_back({ratio, row.dgps_index});
                }
            }
        }
        if (!it.converged) {
            break;
        }
        if (cand.empty() || round >= config.max_rejection_rounds) {
            // Once no new outliers show, or the rounds are used up, epochs rejected in an earlier
            // round whose prediction now fits are taken back (a neighbouring outlier or the
            // misfit of a not yet rejected one had made them look bad); once. Without this step
            // at the round limit the result would report as outliers epochs its own test passes.
            if (back.empty() || reaccepted) {
                break;
            }
            for (const Candidate &c : back) {
                adj.rejected()[c.j] = 0;
            }
            reaccepted = true;
            adj.log("re-accepted " + std::to_string(back.size()) + " DGPS epochs rejected earlier");
        } else {
            // Reject the largest statistic first; an outlier inflates its neighbours', so skip
            // candidates within mask_s of one rejected in this round.
            std::sort(cand.begin(), cand.end(),
                      [](const Candidate &a, const Candidate &b) { return a.ratio > b.ratio; });
            std::vector<int64_t> taken;
            for (const Candidate &c : cand) {
                const int64_t t = in.dgps[c.j].utime;
                const bool near = std::any_of(taken.begin(), taken.end(), [&](int64_t u) {
                    return std::abs(static_cast<double>(u - t)) * 1e-6 < mask_s;
                });
                if (!near) {
                    adj.rejected()[c.j] = 1;
                    taken.push_back(t);
                }
            }
            ++sum.rejection_rounds;
            adj.log("rejection round " + std::to_string(sum.rejection_rounds) + ": " + std::to_string(taken.size()) +
                    " DGPS epochs rejected (T > " + std::to_string(scale) + " x chi2 quantile " +
                    std::to_string(t_crit3) + ")");
        }
        adj.reassemble(est, lin);
        if (rejection_iterations >= config.max_iterations) {
            it.converged = false;
            break;
        }
    }
    if (lin.design_offset.size() > 0) {
        // The solution reported (its sensor errors, their std): the design matrix at it, and the
        // paper's full steps from there while they are not negligible (iterate).
        lin = adj.linearize(est);
        if (largest_correction_std(adj, lin) >= config.convergence_tolerance) {
            const IterationResult fin =
                iterate(adj, est, lin, std::max(1, config.max_iterations - rejection_iterations),
                        config.convergence_tolerance, 0.0);
            sum.iterations += fin.iterations;
            it.converged = it.converged && fin.converged;
        }
        cov = adj.solve(lin, 0.0, true).covariance;
    }

    // Quality figures
    sum.converged = it.converged;
    sum.arcs = layout.arcs;
    sum.unknowns = layout.total();
    sum.observations = lin.observations;
    sum.redundancy = lin.observations - layout.total();
    set_global_test(sum, lin.ltpl, config.global_test_alpha);
    // The a-priori std are reported unless the data say they are too optimistic.
    sum.std_scaled_by_sigma0 = sum.redundancy > 0 && lin.ltpl > sum.global_test_upper;
    const double variance_scale = sum.std_scaled_by_sigma0 ? sum.sigma0 * sum.sigma0 : 1.0;

    // Residuals per DGPS epoch
    Eigen::Vector3d sq = Eigen::Vector3d::Zero();
    for (const auto &a : lin.arcs) {
        for (const ObservationRow &row : a.rows) {
            DgpsResidual res;
            res.utime = in.dgps[row.dgps_index].utime;
            res.v_ned_m = -row.l.head<3>();
            res.w = tests[row.dgps_index].w.head<3>();
            res.test_statistic = tests[row.dgps_index].T;
            res.rejected = adj.rejected()[row.dgps_index] != 0;
            if (res.rejected) {
                ++sum.dgps_rejected;
            } else {
                sq += res.v_ned_m.cwiseAbs2();
            }
            result.residuals.push_back(res);
        }
    }
    sum.dgps_epochs = static_cast<int>(in.dgps.size());
    const int accepted = sum.dgps_epochs - sum.dgps_rejected;
    sum.residual_rms_ned_m = accepted > 0 ? Eigen::Vector3d((sq / accepted).cwiseSqrt()) : Eigen::Vector3d::Zero();

    // Estimated parameters. Per-arc biases are reported as their mission mean with the mean
    // of the arcs' std; the per-arc values are in result.arc_biases.
    const double vs = variance_scale;
    auto shared_std = [&](int s) { return std::sqrt(vs * std::max(cov.shared(s, s), 0.0)); };
    nav::ImuErrors reported = est.errors;
    if (layout.arc_biases) {
        Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero(), mean_std = mean;
        for (int k = 0; k < layout.arcs; ++k) {
            const auto ku = static_cast<std::size_t>(k);
            ArcBias ab;
            ab.start_utime = arcs[ku].start_utime;
            ab.value = est.arc_bias[ku];
            for (int i = 0; i < 6; ++i) {
                ab.std[i] = std::sqrt(vs * std::max(cov.arc[ku](kArcStates + i, kArcStates + i), 0.0));
            }
            mean += ab.value / layout.arcs;
            mean_std += ab.std / layout.arcs;
            result.arc_biases.push_back(ab);
        }
        reported.accel_bias_mps2 = mean.head<3>();
        reported.gyro_bias_radps = mean.tail<3>();
        const auto names = nav::imu_error_names(nav::ImuErrorSet::Bias);
        for (int m = 0; m < 6; ++m) {
            result.parameters.push_back(
                {names[static_cast<std::size_t>(m)], mean[m], mean_std[m], nav::imu_error_unit(m)});
        }
    }
    for (int s = 0; s < layout.shared(); ++s) {
        const int m = layout.shared_param(s);
        if (m >= 0) {
            result.parameters.push_back(
                {shared_name(layout, s), nav::imu_error_param(est.errors, m), shared_std(s), nav::imu_error_unit(m)});
        } else {
            const int i = s - layout.lever_arm_offset();
            result.parameters.push_back({shared_name(layout, s), est.lever_arm_b[i], shared_std(s), "m"});
        }
    }
    result.sensor_errors = reported;
    result.lever_arm_m = est.lever_arm_b;

    std::string selection_note;
    std::optional<NoiseStart> noise_end;
    if (config.smoother) {
        // The last stage: the trajectory, the residuals, their tests and sigma0 from the
        // smoother about the adjusted solution (smoother.hpp).
        const auto t_smooth = Clock::now();
        SmootherResult sm = smooth_trajectory(smoother_setup(est));
        if (sm.superseded) {
            return superseded_by(sm, t_smooth);
        }
        pending->smoothed = std::move(sm.smoothed);
        result.residuals = std::move(sm.residuals);
        sum.observations = sm.observations;
        sum.redundancy = sm.redundancy;
        set_global_test(sum, sm.omega, config.global_test_alpha);
        sum.std_scaled_by_sigma0 = sm.variance_scale != 1.0;
        sum.residual_rms_ned_m = sm.residual_rms_ned_m;
        sum.dgps_rejected = static_cast<int>(std::count(sm.rejected.begin(), sm.rejected.end(), 1));
        sum.smoother_time_s = seconds_since(t_smooth);
        sum.noise_model = config.noise_model == NoiseModelMode::Estimate ? "estimated" : "fixed";
        sum.noise_iterations = sm.noise_iterations;
        sum.noise_converged = sm.noise_converged;
        sum.noise_start = sm.noise_start_grade ? to_string(*sm.noise_start_grade) : "";
        noise_end = std::move(sm.noise_end);
        sum.noise = noise_parameters(sm.noise, sm.noise_std, config);
        sum.smoother_runs = sm.relinearizations;
        sum.zupt_used = sm.zupt_used;
        sum.zupt_rejected = sm.zupt_rejected;
        sum.smoother_largest_correction = sm.largest_correction;
        // The solution is the smoother's: it has converged when its relinearizations settled,
        // however the least-squares stage that started it ended.
        const bool settled_runs = sm.largest_correction < 0.1;
        if (!it.converged && settled_runs) {
            it.note += "; the smoother's relinearizations settled (" + std::to_string(sm.relinearizations) +
                       " runs), so the solution converged";
        }
        sum.converged = settled_runs;
        result.noise_model = sm.noise;
        result.noise_model_std = sm.noise_std;
        // the scale factors as the smoother has them (held at zero when the data do not show them)
        const char *walks[] = {"horizontal", "vertical"};
        for (int g = kDgpsHorizontalWalk; g <= kDgpsVerticalWalk; ++g) {
            if (sm.noise_held[static_cast<std::size_t>(g)]) {
                selection_note +=
                    std::string(selection_note.empty() ? "" : "; ") + "the " + walks[g - kDgpsHorizontalWalk] +
                    " time-correlated DGPS error is held at its setting: the data do not show it (Akaike's rule)";
            }
        }
        if (sm.lever_arm_moved) {
            update_lever_arm(result, sm);
            if (!config.estimate_lever_arm) {
                std::string moved;
                for (int i = 0; i < 3; ++i) {
                    if (sm.lever_arm_std[i] > 0.0) {
                        char buf[160];
                        std::snprintf(buf, sizeof buf, "%s%c %.3f m, not %.3f m (std %.3f m)",
                                      moved.empty() ? "" : "; ", "xyz"[i], sm.lever_arm_b[i], config.lever_arm_m[i],
                                      sm.lever_arm_std[i]);
                        moved += buf;
                    }
                }
                selection_note += std::string(selection_note.empty() ? "" : "; ") +
                                  "the data reject the lever arm set: the solution uses the components they show (" +
                                  moved + "; check_lever_arm)";
            }
        }
        if (nav::imu_error_count(config.sensor_errors) >= 12) {
            update_scale_factors(result, sm);
            const char *held[] = {"accelerometer", "gyro"};
            for (int g = 0; g < 2; ++g) {
                if (sm.scales_held[static_cast<std::size_t>(g)]) {
                    selection_note += std::string(selection_note.empty() ? "" : "; ") + "the " + held[g] +
                                      " scale factors are held at zero: the data do not show them (Akaike's rule)";
                }
            }
        }
    } else {
        pending->trajectory = adj.output(est, lin, cov, variance_scale);
    }

    sum.imu_samples = static_cast<int64_t>(in.imu.size()) - in.imu_missing;
    sum.imu_missing = in.imu_missing;
    sum.imu_gaps = in.gaps;
    sum.input = input_figures(in);
    std::ostringstream note;
    if (!it.converged) {
        note << "the least-squares stage did not converge in " << sum.iterations << " iterations: " << it.note << ". ";
    }
    if (config.smoother && !sum.converged) {
        note << "the smoother's relinearizations did not settle: the last moved the solution by "
             << sum.smoother_largest_correction << " std. ";
    }
    if (!selection_note.empty()) {
        note << selection_note << ". ";
    }
    if (rest_bias) {
        const Eigen::Vector3d b = *rest_bias * 180.0 / M_PI * 3600.0;
        std::ostringstream bias;
        bias << std::fixed << std::setprecision(1) << b.x() << " " << b.y() << " " << b.z();
        note << "the gyro biases start from the rate at rest, " << bias.str()
             << " deg/h (the gyros do not show the earth rate). ";
    }
    note << describe_input(in);
    sum.message = note.str();
    sum.mechanization_time_s = adj.pass_time();
    sum.solve_time_s = adj.solve_time();
    sum.processing_time_s = seconds_since(t_start);
    pending->input = &in;
    pending->static_periods = in.static_periods;
    pending->gyro_bias_prior_centre_radps = in.gyro_bias_prior_centre_radps;
    pending->config = config;
    pending->arcs = std::move(arcs);
    pending->layout = layout;
    return Candidate{std::move(result), std::move(pending), std::move(noise_end)};
}

// The output pass of the chosen solution: its trajectory to the sink (or into the result),
// the continuity figures from the same stream; the output's inputs are released after.
void deliver(Candidate &c, const TrajectorySink &sink) {
    const auto t0 = Clock::now();
    PendingOutput &p = *c.output;
    PreparedInput &in = *p.input; // as the solution had it
    in.static_periods = p.static_periods;
    in.gyro_bias_prior_centre_radps = p.gyro_bias_prior_centre_radps;
    AdjustResult &result = c.result;
    AdjustSummary &sum = result.summary;
    const AdjustConfig &config = p.config;
    // consecutive epochs across a break of the IMU data are not one trajectory
    const double output_interval_s = config.output_rate_hz > 0.0 ? 1.0 / config.output_rate_hz : 0.0;
    ContinuityMeter meter(config.max_imu_gap_s + output_interval_s);
    sum.trajectory_epochs = 0;
    if (!sink) {
        result.trajectory.reserve(epoch_bound(in.imu, config));
    }
    const TrajectorySink emit = [&](const TrajectoryEpoch &e) {
        meter.add(e);
        ++sum.trajectory_epochs;
        if (sink) {
            sink(e);
        } else {
            result.trajectory.push_back(e);
        }
    };
    if (config.smoother) {
        const SmootherSetup setup{in,
                                  config,
                                  p.arcs,
                                  p.layout,
                                  p.smoothed.estimate,
                                  output_interval_us(config),
                                  {},
                                  worker_threads(config.threads),
                                  nullptr,
                                  {}};
        write_smoothed_trajectory(setup, p.smoothed, emit);
    } else {
        for (const TrajectoryEpoch &e : p.trajectory) {
            emit(e);
        }
    }
    sum.continuity = meter.summary();
    c.output.reset();
    sum.output_time_s = seconds_since(t0);
    sum.processing_time_s += sum.output_time_s;
}

Candidate adjust_with_noise_model(const AdjustInput &input, PreparedInput &in, const AdjustConfig &config,
                                  const ProgressLog &log, const CancelCheck &cancelled) {
    // The least-squares stage weighs its continuity ties by the noise model; when the estimated
    // one differs clearly from the settings, adjust again with it, the smoother starting from it.
    // The first adjustment is then only the nominal of that estimate: its smoother stops at it.
    const bool estimated = config.smoother && config.noise_model == NoiseModelMode::Estimate;
    Candidate first = adjust_once(input, in, config, log, cancelled, nullptr, estimated);
    if (!estimated) {
        return first;
    }
    const std::optional<AdjustConfig> next =
        with_estimated_noise(config, first.result.noise_model, first.result.noise_model_std);
    if (!next) {
        if (first.superseded) { // stopped by this very test on the same model
            throw std::logic_error("adjust_with_noise_model: a superseded adjustment without a next one");
        }
        return first;
    }
    if (log) {
        log("adjusting again with the estimated noise model");
    }
    first.output.reset(); // not the solution: its input and nodes go before the second's are made
    // the smoother's noise estimate from the first's (its model and curvature), not anew
    Candidate second_c = adjust_once(input, in, *next, log, cancelled, first.noise_end ? &*first.noise_end : nullptr);
    AdjustResult &second = second_c.result;
    AdjustSummary &s = second.summary;
    const AdjustSummary &f = first.result.summary;
    s.iterations += f.iterations;
    s.noise_iterations += f.noise_iterations;
    if (s.noise_start.empty()) {
        s.noise_start = f.noise_start; // the second starts from the first's estimate
    }
    s.processing_time_s += f.processing_time_s;
    s.mechanization_time_s += f.mechanization_time_s;
    s.solve_time_s += f.solve_time_s;
    s.smoother_time_s += f.smoother_time_s;
    s.message = "adjusted twice: the second time with the noise model estimated in the first. " + s.message;
    return second_c;
}

// A solution the settings suit: the smoother keeps at least 95 % of the DGPS epochs and its
// relinearizations settled (a poorer IMU than the settings assume makes the filter reject the
// epochs that would show it).
bool settled(const AdjustSummary &s) {
    return s.dgps_rejected <= 0.05 * s.dgps_epochs && s.smoother_largest_correction < 1.0;
}

} // namespace

std::size_t expected_trajectory_epochs(const AdjustInput &input, const AdjustConfig &config) {
    return epoch_bound(input.imu, config);
}

AdjustResult run_adjustment(AdjustInput input, const AdjustConfig &config, const ProgressLog &log,
                            const CancelCheck &cancelled, const TrajectorySink &sink) {
    validate(config);
    // the input prepared once (its IMU samples moved, not copied): the solutions below differ
    // in settings that do not change it; of `input` only the initial state is used after this
    PreparedInput in = prepare_input(std::move(input), config);
    Candidate best = adjust_with_noise_model(input, in, config, log, cancelled);
    AdjustSummary &bs = best.result.summary; // the same object whichever candidate is moved in
    bs.imu_grade = config.imu_grade ? to_string(*config.imu_grade) : "";
    const bool try_poorer_grades =
        !config.imu_grade && config.smoother && config.noise_model == NoiseModelMode::Estimate && !settled(bs);
    if (try_poorer_grades) {
        // No grade was named and the settings do not suit the IMU: the presets of poorer grades
        // in turn, until one does; the solution that keeps the most DGPS epochs otherwise.
        double spent_s = bs.processing_time_s;
        std::string tried = "the settings as given left " + std::to_string(bs.dgps_rejected) + " of " +
                            std::to_string(bs.dgps_epochs) + " DGPS epochs rejected";
        for (ImuGrade g : {ImuGrade::Tactical, ImuGrade::Mems, ImuGrade::Consumer}) {
            AdjustConfig c = config;
            apply_imu_grade(c, g);
            if (log) {
                log(tried + "; adjusting with the " + to_string(g) + " preset");
            }
            Candidate r = adjust_with_noise_model(input, in, c, log, cancelled);
            AdjustSummary &rs = r.result.summary;
            rs.imu_grade = to_string(g);
            spent_s += rs.processing_time_s;
            const bool better = rs.dgps_rejected < bs.dgps_rejected || settled(rs);
            tried += ", the " + to_string(g) + " preset " + std::to_string(rs.dgps_rejected);
            if (better) {
                best = std::move(r);
            }
            if (settled(bs)) {
                break;
            }
        }
        bs.processing_time_s = spent_s;
        bs.message = "no imu_grade set: " + tried + "; the solution is the " +
                     (bs.imu_grade.empty() ? "settings'" : bs.imu_grade + " preset's") + ". " + bs.message;
    }
    deliver(best, sink);
    return std::move(best.result);
}

} // namespace geotraj::adjust
