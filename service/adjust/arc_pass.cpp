#include "service/adjust/arc_pass.hpp"

#include "service/adjust/process_noise.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/lever_arm.hpp"
#include "service/nav/lockstep.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

namespace geotraj::adjust {

nav::NavState interpolate_state(const nav::NavState &a, const nav::NavState &b, int64_t t) {
    if (t >= b.utime) {
        return b;
    }
    if (t <= a.utime) {
        return a;
    }
    const double T = static_cast<double>(b.utime - a.utime) * 1e-6;
    const double s = static_cast<double>(t - a.utime) * 1e-6 / T;
    // Cubic Hermite basis (position from a, with the end velocities as tangents).
    const double h10 = s * s * s - 2.0 * s * s + s;
    const double h01 = -2.0 * s * s * s + 3.0 * s * s;
    const double h11 = s * s * s - s * s;
    const Eigen::Vector3d d_ned = position_difference_ned(b.pos, a.pos);
    const Eigen::Vector3d offset = h10 * T * a.vel_n + h01 * d_ned + h11 * T * b.vel_n;
    Vector9d dx = Vector9d::Zero();
    dx.head<3>() = offset;
    nav::NavState x = apply_state_correction(a, dx);
    x.utime = t;
    x.vel_n = (1.0 - s) * a.vel_n + s * b.vel_n;
    x.q_bn = a.q_bn.slerp(s, b.q_bn);
    return x;
}

Eigen::Vector3d euler_std(const Eigen::Quaterniond &q_bn, const Eigen::Matrix3d &cov_psi) {
    const nav::Euler e = nav::quat_to_euler(q_bn);
    const double sy = std::sin(e.yaw_rad), cy = std::cos(e.yaw_rad);
    const double sp = std::sin(e.pitch_rad), cp = std::cos(e.pitch_rad);
    // psi = M (droll, dpitch, dyaw): the three Euler axes resolved in n.
    Eigen::Matrix3d M;
    M.col(0) << cp * cy, cp * sy, -sp;
    M.col(1) << -sy, cy, 0.0;
    M.col(2) << 0.0, 0.0, 1.0;
    const Eigen::Matrix3d Minv = M.inverse();
    const Eigen::Matrix3d cov = Minv * cov_psi * Minv.transpose();
    return cov.diagonal().cwiseMax(0.0).cwiseSqrt();
}

Matrix9d noise_at(const ArcLinearization &lin, double tau_s) {
    if (lin.noise.empty()) {
        return Matrix9d::Zero();
    }
    // the last entry at or before tau (the first when tau precedes them all)
    const auto it = std::upper_bound(lin.noise_t_s.begin() + 1, lin.noise_t_s.end(), tau_s);
    return lin.noise[static_cast<std::size_t>(it - lin.noise_t_s.begin()) - 1];
}

namespace {

// The copies of one arc: 0 = nominal, 1..9 = the initial-state perturbations,
// 10.. = one per sensor-error parameter; col[c] is the local column (arc block, then
// shared) that copy c differentiates.
struct Copies {
    nav::LockstepCopies ins;
    std::vector<double> step; // perturbation of copy c (unused for 0)
    std::vector<int> col;
};

Copies make_copies(const nav::NavState &x0, const nav::ImuErrors &errors, const UnknownLayout &layout, bool states_only,
                   bool nominal_only, nav::Scheme scheme) {
    const int n_err = states_only || nominal_only ? 0 : layout.sensor_errors;
    const int n = nominal_only ? 1 : 1 + kArcStates + n_err;
    std::vector<nav::NavState> initial{x0};
    std::vector<nav::ImuErrors> copy_errors(static_cast<std::size_t>(n), errors);
    std::vector<double> step{0.0};
    std::vector<int> col{-1};
    for (int j = 0; j < kArcStates && !nominal_only; ++j) {
        initial.push_back(perturb_state(x0, j, arc_state_step(j)));
        step.push_back(arc_state_step(j));
        col.push_back(j);
    }
    for (int m = 0; m < n_err; ++m) {
        const std::size_t idx = std::size_t{1} + kArcStates + static_cast<std::size_t>(m);
        nav::set_imu_error_param(copy_errors[idx], m, nav::imu_error_param(errors, m) + sensor_error_step(m));
        initial.push_back(x0);
        step.push_back(sensor_error_step(m));
        col.push_back(layout.local_param_column(m));
    }
    return Copies{nav::LockstepCopies(initial, copy_errors, scheme), std::move(step), std::move(col)};
}

// The states of all copies at time t (interpolated between their last two states).
std::vector<nav::NavState> states_at(const Copies &c, int64_t t) {
    std::vector<nav::NavState> out;
    out.reserve(c.ins.size());
    for (std::size_t k = 0; k < c.ins.size(); ++k) {
        out.push_back(interpolate_state(c.ins.previous(k), c.ins.state(k), t));
    }
    return out;
}

// d(state)/d(unknowns) from the copies' differences to the nominal: 9 x (9 + shared).
Eigen::Matrix<double, 9, Eigen::Dynamic> state_jacobian(const std::vector<nav::NavState> &x, const Copies &c,
                                                        const UnknownLayout &layout) {
    Eigen::Matrix<double, 9, Eigen::Dynamic> J =
        Eigen::Matrix<double, 9, Eigen::Dynamic>::Zero(9, layout.arc_block() + layout.shared());
    for (std::size_t k = 1; k < x.size(); ++k) {
        J.col(c.col[k]) = state_difference(x[k], x[0]) / c.step[k];
    }
    return J;
}

// One DGPS epoch: the misclosure at the nominal's predicted antenna position (and velocity),
// the design matrix from every copy's prediction differenced to copy 0's (the nominal itself,
// or the reference of copies mechanized in coarser steps: DesignSteps).
ObservationRow observation_row(const PassContext &ctx, const Estimate &est, std::size_t j, const nav::NavState &nominal,
                               const std::vector<nav::NavState> &x, const Copies &c, const Eigen::Vector3d &w_ib_b) {
    const nav::DgpsFix &fix = ctx.input.dgps[j];
    const UnknownLayout &layout = ctx.layout;
    const bool with_vel = fix.has_velocity && ctx.config.use_dgps_velocity;
    ObservationRow row;
    row.dgps_index = j;
    row.dim = with_vel ? 6 : 3;
    row.A = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, layout.arc_block() + layout.shared());
    const Eigen::Vector3d &l_b = est.lever_arm_b;

    const Eigen::Matrix3d C_nominal = nominal.q_bn.toRotationMatrix();
    const nav::Geodetic antenna = nav::lever_arm_position(nominal.pos, C_nominal, l_b);
    // misclosure, observed minus computed, NED metres at the computed antenna
    row.l.head<3>() = position_difference_ned(fix.pos, antenna);
    const double scale = ctx.config.dgps_std_scale;
    row.w.head<3>() = (scale * fix.std_ned_m).cwiseAbs2().cwiseInverse();
    if (with_vel) {
        row.l.tail<3>() = fix.vel_n - nav::lever_arm_velocity_n(nominal.pos, nominal.vel_n, C_nominal, w_ib_b, l_b);
        row.w.tail<3>() = (scale * fix.std_vel_ned_mps).cwiseAbs2().cwiseInverse();
    }
    const Eigen::Matrix3d C0 = x[0].q_bn.toRotationMatrix();
    for (std::size_t k = 1; k < x.size(); ++k) {
        const Eigen::Matrix3d Ck = x[k].q_bn.toRotationMatrix();
        const Eigen::Index col = c.col[k];
        row.A.block<3, 1>(0, col) = (position_difference_ned(x[k].pos, x[0].pos) + (Ck - C0) * l_b) / c.step[k];
        if (with_vel) {
            const Eigen::Vector3d v = x[k].vel_n + Ck * w_ib_b.cross(l_b);
            row.A.block<3, 1>(3, col) = (v - (x[0].vel_n + C0 * w_ib_b.cross(l_b))) / c.step[k];
        }
    }
    if (layout.lever_arm) {
        // the lever arm enters linearly: d(x_ant)/d(l_b) = C_bn, d(v_ant)/d(l_b) = C_bn [w x]
        const Eigen::Index col = layout.arc_block() + layout.lever_arm_offset();
        row.A.block<3, 3>(0, col) = C_nominal;
        if (with_vel) {
            row.A.block<3, 3>(3, col) = C_nominal * nav::skew(w_ib_b);
        }
    }
    return row;
}

void accumulate(ArcLinearization &lin, const ObservationRow &row) {
    const int d = row.dim;
    const auto B = lin.N_aa.rows();
    const auto A = row.A.topRows(d);
    const auto Aa = A.leftCols(B);
    const auto As = A.rightCols(A.cols() - B);
    const Eigen::VectorXd w = row.w.head(d);
    const Eigen::VectorXd l = row.l.head(d);
    const Eigen::MatrixXd WAa = w.asDiagonal() * Aa;
    const Eigen::MatrixXd WAs = w.asDiagonal() * As;
    lin.N_aa += Aa.transpose() * WAa;
    lin.N_as += WAa.transpose() * As;
    lin.N_ss += As.transpose() * WAs;
    lin.n_a += WAa.transpose() * l;
    lin.n_s += WAs.transpose() * l;
    lin.ltpl += l.dot(w.cwiseProduct(l));
    lin.observations += d;
}

// The bridged IMU gap that time t lies in, or nullptr.
const BridgeNoise *bridge_containing(const std::vector<BridgeNoise> &bridges, int64_t t) {
    const auto it = std::upper_bound(bridges.begin(), bridges.end(), t,
                                     [](int64_t u, const BridgeNoise &n) { return u < n.end_utime; });
    return it != bridges.end() && it->begin_utime < t ? &*it : nullptr;
}

TrajectoryEpoch output_epoch(const std::vector<nav::NavState> &x, const Copies &c, const UnknownLayout &layout,
                             const OutputRequest &req, const Arc &arc, bool arc_has_gap,
                             const std::vector<BridgeNoise> &bridges) {
    TrajectoryEpoch e;
    e.state = x[0];
    const auto J = state_jacobian(x, c, layout);
    // J Sigma J^T as (J L)(J L)^T: half the work of the plain product at every epoch
    const Eigen::Matrix<double, 9, Eigen::Dynamic> JL = J * req.covariance_factor->triangularView<Eigen::Lower>();
    Matrix9d cov = JL * JL.transpose();
    // Within the arc the IMU noise makes the true trajectory wander from the arc's
    // deterministic one; DGPS all along the arc pins it at both ends, so take the noise
    // accumulated over the Brownian-bridge time (t - t_s)(t_e - t)/T. An arc with a DGPS gap
    // of more than 5 s (an outage) is pinned only by its fixes on one side and the soft
    // continuity ties: there take the noise accumulated since the arc start.
    const double T = static_cast<double>(arc.end_utime - arc.start_utime) * 1e-6;
    const double a = static_cast<double>(x[0].utime - arc.start_utime) * 1e-6;
    if (req.previous != nullptr && T > 0.0) {
        double tau = a * (T - a) / T;
        if (arc_has_gap) {
            tau = std::max(tau, a);
        }
        cov += noise_at(*req.previous, tau);
    }
    if (const BridgeNoise *b = bridge_containing(bridges, x[0].utime)) {
        // Inside a bridged gap the interpolated rates err by (f_std, w_std) since the gap's start
        // (after it, the process noise carries the step the whole gap left).
        const double u = static_cast<double>(x[0].utime - b->begin_utime) * 1e-6;
        cov.block<3, 3>(0, 0).diagonal().array() += std::pow(0.5 * b->f_std_mps2 * u * u, 2);
        cov.block<3, 3>(3, 3).diagonal().array() += std::pow(b->f_std_mps2 * u, 2);
        cov.block<3, 3>(6, 6).diagonal().array() += std::pow(b->w_std_radps * u, 2);
    }
    cov *= req.variance_scale;
    e.std_pos_ned_m = cov.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    e.std_vel_ned_mps = cov.diagonal().segment<3>(3).cwiseMax(0.0).cwiseSqrt();
    e.std_rpy_rad = euler_std(x[0].q_bn, cov.block<3, 3>(6, 6));
    return e;
}

// The raw samples summed into the steps of the copies that build the design matrix, each at
// least 1/design_rate_hz long (to the nearest sample). The sums are exact increments of the
// longer interval; what the steps lose is the coning and sculling within them, alike in every
// copy, so that the copies' differences, the partial derivatives, keep to the second order in
// that loss. The sensor errors linear in the increments and the interval (biases, scale factors,
// the g-sensitive terms in the specific force) enter the sums exactly; those in products of its
// components (c4..c6 of eq. 17) do not, and with them the copies run at every sample
// (linearize_arc). The misclosures come from the nominal at every sample.
class DesignSteps {
public:
    explicit DesignSteps(double design_rate_hz) : step_s_(design_rate_hz > 0.0 ? 1.0 / design_rate_hz : 0.0) {}
    // Whether steps of this length sum two samples of interval dt_s at least (add completes a
    // step at step_s_ - dt_s / 2).
    bool sums(double dt_s) const { return step_s_ > 1.5 * dt_s * (1.0 + 1e-9); }
    // Adds a raw sample; true once the step is complete (then take it).
    bool add(const nav::ImuSample &s) {
        sum_.utime = s.utime;
        sum_.dt_s += s.dt_s;
        sum_.dtheta_b += s.dtheta_b;
        sum_.dvel_b += s.dvel_b;
        ++samples_;
        return sum_.dt_s >= step_s_ - 0.5 * s.dt_s;
    }
    bool empty() const { return samples_ == 0; }
    nav::ImuSample take() {
        nav::ImuSample out = sum_;
        sum_ = {};
        samples_ = 0;
        return out;
    }

private:
    double step_s_;
    nav::ImuSample sum_;
    int samples_ = 0;
};

void reset_normals(const UnknownLayout &layout, ArcLinearization &lin) {
    const int B = layout.arc_block(), S = layout.shared();
    lin.N_aa = Eigen::MatrixXd::Zero(B, B);
    lin.N_as = Eigen::MatrixXd::Zero(B, S);
    lin.N_ss = Eigen::MatrixXd::Zero(S, S);
    lin.n_a = Eigen::VectorXd::Zero(B);
    lin.n_s = Eigen::VectorXd::Zero(S);
    lin.ltpl = 0.0;
    lin.observations = 0;
}

} // namespace

nav::ImuErrors arc_errors(const Estimate &est, const UnknownLayout &layout, int k) {
    nav::ImuErrors e = est.errors;
    if (layout.arc_biases) {
        const auto &b = est.arc_bias[static_cast<std::size_t>(k)];
        e.accel_bias_mps2 = b.head<3>();
        e.gyro_bias_radps = b.tail<3>();
    }
    return e;
}

void accumulate_rows(const PassContext &ctx, ArcLinearization &lin) {
    reset_normals(ctx.layout, lin);
    for (const ObservationRow &row : lin.rows) {
        if (!ctx.rejected[row.dgps_index]) {
            accumulate(lin, row);
        }
    }
}

ArcLinearization linearize_arc(const PassContext &ctx, const Arc &arc, const Estimate &est, int arc_index,
                               const OutputRequest *output) {
    const UnknownLayout &layout = ctx.layout;
    const auto &imu = ctx.input.imu;
    const auto &dgps = ctx.input.dgps;

    ArcLinearization lin;
    reset_normals(layout, lin);

    nav::NavState x0 = est.arc_initial[static_cast<std::size_t>(arc_index)];
    x0.utime = arc.start_utime;
    // The copies that differentiate; in steps of 1/design_rate_hz when that sums samples (then a
    // nominal of their own steps is their copy 0, and the nominal of the misclosures is
    // mechanized apart at every sample), else at every sample with the nominal as their copy 0.
    const nav::ImuErrors errors = arc_errors(est, layout, arc_index);
    const bool errors_linear_in_increments =
        ctx.config.sensor_errors != nav::ImuErrorSet::Full && errors.gyro_g_sens.rightCols<3>().isZero(0.0);
    DesignSteps design_steps(ctx.config.design_rate_hz);
    const bool coarse = !ctx.nominal_only && output == nullptr && errors_linear_in_increments &&
                        arc.imu_end > arc.imu_begin && design_steps.sums(imu[arc.imu_begin].dt_s);
    Copies c = make_copies(x0, errors, layout, ctx.states_only, ctx.nominal_only, ctx.config.scheme);
    std::optional<nav::LockstepCopies> fine;
    if (coarse) {
        fine.emplace(std::span<const nav::NavState>(&x0, 1), std::span<const nav::ImuErrors>(&errors, 1),
                     ctx.config.scheme);
    }
    const nav::LockstepCopies &nominal = fine ? *fine : c.ins; // its copy 0
    auto nominal_at = [&](int64_t t) { return interpolate_state(nominal.previous(0), nominal.state(0), t); };

    std::size_t j = arc.dgps_begin;
    // DGPS at the arc's start (first arc of a stretch only): the initial states themselves.
    std::vector<nav::NavState> x_now;
    auto current_states = [&]() {
        x_now.clear();
        for (std::size_t k = 0; k < c.ins.size(); ++k) {
            x_now.push_back(c.ins.state(k));
        }
    };
    Eigen::Vector3d w_ib_b = imu[arc.imu_begin].dtheta_b / imu[arc.imu_begin].dt_s;
    while (j < arc.dgps_end && dgps[j].utime <= arc.start_utime) {
        current_states();
        lin.rows.push_back(observation_row(ctx, est, j, nominal.state(0), x_now, c, w_ib_b));
        if (!ctx.rejected[j]) {
            accumulate(lin, lin.rows.back());
        }
        ++j;
    }
    // Times (s from the arc start) of the included DGPS fixes, for the outage std.
    std::vector<double> fix_t;
    if (output != nullptr) {
        for (std::size_t i = arc.dgps_begin; i < arc.dgps_end; ++i) {
            if (!ctx.rejected[i]) {
                fix_t.push_back(static_cast<double>(dgps[i].utime - arc.start_utime) * 1e-6);
            }
        }
    }
    const double arc_T = static_cast<double>(arc.end_utime - arc.start_utime) * 1e-6;
    // Whether the arc's DGPS leave a gap of more than 5 s (its start and end included).
    bool has_gap = fix_t.empty();
    for (std::size_t i = 0; i <= fix_t.size() && !fix_t.empty(); ++i) {
        const double from = i == 0 ? 0.0 : fix_t[i - 1];
        const double to = i == fix_t.size() ? arc_T : fix_t[i];
        has_gap = has_gap || to - from > 5.0;
    }
    const auto &bridges = ctx.input.bridge_noise;
    if (output != nullptr && output->include_start) {
        current_states();
        output->out->push_back(output_epoch(x_now, c, layout, *output, arc, has_gap, bridges));
    }

    // Nominal trajectory samples for the process noise, one per second.
    std::vector<NoiseSample> noise_samples;
    noise_samples.push_back({0.0, x0.q_bn.toRotationMatrix(), Eigen::Vector3d::Zero()});
    Eigen::Vector3d dv_acc = Eigen::Vector3d::Zero();
    double dt_acc = 0.0;
    double bridged_pos_var = 0.0, bridged_vel_var = 0.0, bridged_att_var = 0.0;
    auto bridge = std::upper_bound(bridges.begin(), bridges.end(), arc.imu_begin,
                                   [](std::size_t i, const BridgeNoise &b) { return i < b.imu_end; });

    int64_t last_output_slot = -1;
    for (std::size_t i = arc.imu_begin; i < arc.imu_end; ++i) {
        const nav::ImuSample &s = imu[i];
        if (fine) {
            fine->advance(s);
            if (design_steps.add(s)) {
                c.ins.advance(design_steps.take());
            }
        } else {
            c.ins.advance(s);
        }
        w_ib_b = s.dtheta_b / s.dt_s;

        while (j < arc.dgps_end && dgps[j].utime <= s.utime) {
            if (!design_steps.empty()) { // a step ends at the fix's sample
                c.ins.advance(design_steps.take());
            }
            lin.rows.push_back(
                observation_row(ctx, est, j, nominal_at(dgps[j].utime), states_at(c, dgps[j].utime), c, w_ib_b));
            if (!ctx.rejected[j]) {
                accumulate(lin, lin.rows.back());
            }
            ++j;
        }

        dv_acc += s.dvel_b;
        dt_acc += s.dt_s;
        if (bridge != bridges.end() && bridge->imu_end == i + 1) {
            const BridgeVariance v = bridge_variance(*bridge);
            bridged_pos_var += v.pos_m2;
            bridged_vel_var += v.vel_m2ps2;
            bridged_att_var += v.att_rad2;
            ++bridge;
        }
        const double t_rel = static_cast<double>(s.utime - arc.start_utime) * 1e-6;
        if (t_rel >= noise_samples.back().t_s + 1.0 || i + 1 == arc.imu_end) {
            const Eigen::Matrix3d C = nominal.state(0).q_bn.toRotationMatrix();
            noise_samples.push_back({t_rel, C, C * dv_acc / dt_acc, bridged_pos_var, bridged_vel_var, bridged_att_var});
            dv_acc.setZero();
            dt_acc = 0.0;
            bridged_pos_var = bridged_vel_var = bridged_att_var = 0.0;
        }

        if (output != nullptr) {
            const int64_t slot = output->interval_us > 0 ? s.utime / output->interval_us : static_cast<int64_t>(i);
            if (slot != last_output_slot) {
                last_output_slot = slot;
                current_states();
                output->out->push_back(output_epoch(x_now, c, layout, *output, arc, has_gap, bridges));
            }
        }
    }
    noise_samples.front().f_n = noise_samples.size() > 1 ? noise_samples[1].f_n : Eigen::Vector3d::Zero();

    if (!design_steps.empty()) {
        c.ins.advance(design_steps.take());
    }
    current_states();
    lin.end_state = nominal.state(0);
    lin.J_end = state_jacobian(x_now, c, layout);
    lin.noise = propagate_process_noise(noise_samples, ctx.config);
    for (const auto &ns : noise_samples) {
        lin.noise_t_s.push_back(ns.t_s);
    }
    return lin;
}

} // namespace geotraj::adjust
