#include "service/adjust/smoother.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/adjust/column_product.hpp"
#include "service/adjust/noise_estimation.hpp"
#include "service/adjust/parallel_for.hpp"
#include "service/adjust/process_noise.hpp"
#include "service/adjust/smoother_nodes.hpp"
#include "service/adjust/statistics.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/imu_errors.hpp"
#include "service/nav/lever_arm.hpp"
#include "service/nav/mechanization.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <memory>
#include <optional>
#include <vector>

namespace geotraj::adjust {

namespace {

// An outlier pulls the smoothed residuals of its neighbours too: of the epochs above the
// test, one per this window is rejected in a round (reject_outliers).
constexpr int64_t kOutlierWindowUs = 1'000'000;
// The nominal is moved to the smoothed solution and the smoother run again while a correction
// exceeds this fraction of its std, at most this many times in all.
constexpr double kRelinearizeBelow = 0.1;
constexpr int kMaxRelinearizations = 10;
// A full relinearization step counts as progress when it shrinks the correction below this
// fraction of the one before; otherwise the next step is halved.
constexpr double kMinShrink = 0.7;
// The noise model is estimated in the first runs, and again at most kExtraNoiseEstimates
// times when what it was fitted to changed (outliers taken out, the lever arm moved): it
// changes little once the nominal is close, and each estimate costs tens of filter and
// smoother runs over the nodes.
constexpr int kNoiseEstimatePasses = 2;
constexpr int kExtraNoiseEstimates = 2;
constexpr double kNoiseRefitShare = 0.01; // of the DGPS fixes taken out or back since the fit

// A propagation step ends at a node, after kMaxStep_s, or once the body has turned by
// kMaxStepTurn_rad since the step began, but lasts kMinStep_s at least (to the nearest IMU
// sample). The error model takes the nominal of a step as one (the attitude at its end, the mean
// specific force and rate over it; error_transition), which is right while the attitude holds:
// 0.25 deg is what a 5 deg/s turn moves it in 50 ms. Where it holds, the steps composed over a
// node interval are within 2e-3 of the exact model at kMaxStep_s (error_transition_test), and
// the output, which interpolates the smoothed errors between steps, samples the std's rise
// between 1-Hz DGPS epochs four times. The least length bounds the steps to 100 a second at any
// IMU rate (a device swung by hand turns faster than 5 deg/s most of the time): within it even a
// 100 deg/s swing turns the attitude by 1 deg, and the step's one attitude errs by half that in
// the sensor errors' couplings.
constexpr double kMaxStep_s = 0.25;
constexpr double kMinStep_s = 0.01;
constexpr double kMaxStepTurn_rad = 0.25 * M_PI / 180.0;
// A node (where the filter keeps its values) at least this often, s.
constexpr double kNodeInterval_s = 1.0;
// Zero-velocity updates at most this often, s: the sway of a vehicle at rest (wind, people,
// engines) is correlated over about a second, so updates closer together are not independent.
constexpr double kZuptInterval_s = 1.0;

// The scale-factor groups (accelerometer, gyro) taken out of the model (hold_insignificant_scales),
// the first state of each, and the group's nominal in est.
using ScaleGroupsHeld = std::array<bool, 2>;
constexpr std::array<int, 2> kScaleGroupState = {15, 18};
Eigen::Vector3d &scale_group(nav::ImuErrors &e, std::size_t g) { return g == 0 ? e.accel_scale : e.gyro_scale; }

// The prior of the navigation states where the data start (and after a break): wide against
// any error of the least-squares solution it is linearized about, so the data decide. The
// sensor errors have the a-priori std of the adjustment about zero; those the configured
// set does not estimate, and the held scale-factor groups, are held (a std of 1e-3 of their
// unit). The DGPS errors start with the stationary std of their process (set by the noise
// model, FilterSettings).
ErrorVector prior_std(const AdjustConfig &config, const ScaleGroupsHeld &held = {}) {
    const ErrorVector u = state_units();
    const int n = nav::imu_error_count(config.sensor_errors);
    ErrorVector s;
    s << 10, 10, 10, 1, 1, 1, 0.02, 0.02, 0.1, Eigen::Vector3d::Constant(config.accel_bias_prior_mps2),
        Eigen::Vector3d::Constant(config.gyro_bias_prior_radps),
        Eigen::Matrix<double, 6, 1>::Constant(config.scale_prior), Eigen::Vector3d::Zero();
    for (int i = kSensorErrorStates; i < kDgpsErrorStates; ++i) {
        const bool held_group = (held[0] && i >= kScaleGroupState[0] && i < kScaleGroupState[0] + 3) ||
                                (held[1] && i >= kScaleGroupState[1] && i < kScaleGroupState[1] + 3);
        if (i - kSensorErrorStates >= n || held_group) {
            s[i] = 1e-3 * u[i];
        }
    }
    return s;
}

// Model selection for the scale factors, by Akaike's rule (Akaike 1974): a group of k
// parameters lowers the expected error of the solution only when its non-centrality exceeds
// k, i.e. when the Wald statistic T = s^T P^-1 s of its smoothed estimate s (covariance P)
// exceeds 2k. A navigation-grade IMU's scale factors, a few ppm, are not seen over a few turns;
// estimated all the same, their noise (tens of ppm) turns every heading change into a heading
// error. Groups below the rule are held at zero (and their nominal set to zero in est);
// returns whether any was.
bool hold_insignificant_scales(const Node &first, Estimate &est, ScaleGroupsHeld &held) {
    const ErrorVector u = state_units();
    bool any = false;
    for (std::size_t g = 0; g < held.size(); ++g) {
        const int i = kScaleGroupState[g];
        Eigen::Vector3d &nominal = scale_group(est.errors, g);
        // the truth's estimate is the nominal minus its smoothed error (nominal already moved by it)
        const Eigen::Vector3d s = nominal.cwiseQuotient(u.segment<3>(i));
        const Eigen::Matrix3d P = first.P_s.block<3, 3>(i, i);
        const double T = s.dot(P.ldlt().solve(s));
        if (T < 2.0 * 3.0) {
            held[g] = true;
            nominal.setZero();
            any = true;
        }
    }
    return any;
}

// D^-1 Phi D, element by element (Phi_ij u_j / u_i), so that rows of the identity stay exactly
// that (transition_product's shape).
ErrorMatrix scaled_transition(const ErrorMatrix &Phi, const ErrorVector &u) {
    ErrorMatrix out;
    for (int j = 0; j < kErrorStates; ++j) {
        for (int i = 0; i < kErrorStates; ++i) {
            out(i, j) = Phi(i, j) == 0.0 ? 0.0 : Phi(i, j) * (u[j] / u[i]);
        }
    }
    return out;
}

// D^-1 Q D^-1 for each block of a step's noise.
IntervalNoise scaled_noise(const IntervalNoise &Q, const ErrorVector &u) {
    const Eigen::Matrix<double, kDrivenStates, 1> driven = u.head<kDrivenStates>().cwiseInverse();
    const Eigen::Vector3d dgps = u.tail<3>().cwiseInverse();
    IntervalNoise out;
    for (std::size_t g = 0; g < Q.imu.size(); ++g) {
        out.imu[g] = driven.asDiagonal() * Q.imu[g] * driven.asDiagonal();
    }
    for (std::size_t g = 0; g < Q.dgps.size(); ++g) {
        out.dgps[g] = dgps.asDiagonal() * Q.dgps[g] * dgps.asDiagonal();
    }
    out.fixed = driven.asDiagonal() * Q.fixed * driven.asDiagonal();
    return out;
}

// One propagation step of the walk, in scaled units.
struct Step {
    int64_t end_utime = 0;
    ErrorMatrix Phi;
    IntervalNoise Q; // the fixed part: the bridged samples'
};

// What a walk reports at a node.
struct WalkNode {
    NodeKind kind = NodeKind::Step;
    int64_t utime = 0;
    ErrorVector shift = ErrorVector::Zero(); // Join, Break
    double gap_s = 0.0;                      // Break: time without IMU data
    std::vector<Observation> obs;
};

// The sensor errors of arc k in the order of the error state: biases, then scale factors.
Eigen::Matrix<double, 12, 1> arc_sensor_errors(const Estimate &est, const UnknownLayout &layout, int k) {
    const nav::ImuErrors e = arc_errors(est, layout, k);
    Eigen::Matrix<double, 12, 1> b;
    b << e.accel_bias_mps2, e.gyro_bias_radps, e.accel_scale, e.gyro_scale;
    return b;
}

// The observation of DGPS fix j at the nominal state x (at the fix's time).
Observation make_observation(const SmootherSetup &s, std::size_t j, const nav::NavState &x,
                             const Eigen::Vector3d &w_ib_b, const ErrorVector &u) {
    const nav::DgpsFix &fix = s.input.dgps[j];
    const Eigen::Vector3d &l_b = s.estimate.lever_arm_b;
    const Eigen::Matrix3d C = x.q_bn.toRotationMatrix();
    const double scale = s.config.dgps_std_scale;
    Observation o;
    o.dgps = j;
    o.fixed = fix.fix_type == 4; // geotraj.dgps_t FIX_FIXED
    // antenna = p + C_bn l: with p_true = p - dp and C_true = (I - [psi x]) C_bn,
    // antenna_true - antenna = -dp + [(C_bn l) x] psi
    o.y.head<3>() = position_difference_ned(fix.pos, nav::lever_arm_position(x.pos, C, l_b));
    o.H.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
    o.H.block<3, 3>(0, 6) = nav::skew(C * l_b);
    o.H.block<3, 3>(0, kDgpsErrorStates).setIdentity(); // the fix errs by its correlated error too
    o.G.topRows<3>() = C;                               // with l_true = l + b: + C_bn b
    o.var.head<3>() = (scale * fix.std_ned_m).cwiseAbs2();
    if (fix.has_velocity && s.config.use_dgps_velocity) {
        o.dim = 6;
        const Eigen::Vector3d v_ant = nav::lever_arm_velocity_n(x.pos, x.vel_n, C, w_ib_b, l_b);
        o.y.tail<3>() = fix.vel_n - v_ant;
        o.H.block<3, 3>(3, 3) = -Eigen::Matrix3d::Identity();
        o.H.block<3, 3>(3, 6) = nav::skew(v_ant - x.vel_n);
        // v_ant = v + C_bn (w_eb^b x l) (lever_arm_velocity_n): + C_bn [w x] b, the earth rate
        // (7e-5 rad/s) left out of w
        o.G.bottomRows<3>() = C * nav::skew(w_ib_b);
        o.var.tail<3>() = (scale * fix.std_vel_ned_mps).cwiseAbs2();
    }
    o.H = o.H * u.asDiagonal();
    return o;
}

// The zero-velocity update at the nominal state x in a static period: y = 0 - v_n, and with
// v_true = v_n - dv, y = -dv.
Observation zero_velocity_observation(const nav::NavState &x, double std_mps, const ErrorVector &u) {
    Observation o;
    o.zero_velocity = true;
    o.y.head<3>() = -x.vel_n;
    o.H.block<3, 3>(0, 3) = -Eigen::Matrix3d::Identity();
    o.var.head<3>().setConstant(std_mps * std_mps);
    o.H = o.H * u.asDiagonal();
    return o;
}

// The angular rates of a static period since the last zero-velocity update, for the zero
// angular-rate update that goes with it (zero_rate_rows).
struct RestRates {
    Eigen::Vector3d dtheta_b = Eigen::Vector3d::Zero(); // sum of the raw increments, rad
    Eigen::Vector3d dvel_b = Eigen::Vector3d::Zero();   // sum of the raw increments, m/s
    Eigen::Vector3d sum_w = Eigen::Vector3d::Zero();    // sum of the samples' rates, rad/s
    Eigen::Vector3d sum_w2 = Eigen::Vector3d::Zero();   // sum of their squares
    double dt_s = 0.0;
    int n = 0;

    void add(const nav::ImuSample &sample) {
        const Eigen::Vector3d w = sample.dtheta_b / sample.dt_s;
        dtheta_b += sample.dtheta_b;
        dvel_b += sample.dvel_b;
        sum_w += w;
        sum_w2 += w.cwiseAbs2();
        dt_s += sample.dt_s;
        ++n;
    }
};

// The zero angular-rate update (Groves 2013 §15.3.3) added to the zero-velocity update o: at
// rest the body turns with the earth, w_ib^b = C_nb_true w_ie^n. With C_true = (I - [psi x]) C_bn
// that is C_bn^T w_ie^n - C_bn^T [w_ie^n x] psi, and the window's mean rate corrected by the
// nominal sensor errors is that plus b_true - b_nominal. So y = mean - C_bn^T w_ie^n
// = -(gyro bias error) - C_bn^T [w_ie^n x] psi (the second term is gyrocompassing, which
// matters only for gyros far better than the earth rate). Its variance is that of the window's
// mean: the rates' own scatter s^2 / n (the gyro noise as installed), at least ARW^2 / T (white
// rate noise of density ARW; quantized rates at rest can have no scatter at all). The heading
// does not show in the zero-velocity updates, and this is what fixes the z-gyro bias, and so
// the heading drift, at rest.
void add_zero_rate_rows(Observation &o, const RestRates &r, const nav::ImuErrors &errors, double arw_rad_per_sqrt_s,
                        const Eigen::Matrix3d &C_bn, const Eigen::Vector3d &w_ie_n, const ErrorVector &u) {
    nav::ImuSample window;
    window.dt_s = r.dt_s;
    window.dtheta_b = r.dtheta_b;
    window.dvel_b = r.dvel_b;
    const nav::ImuSample corrected = nav::remove_imu_errors(window, errors);
    const double n = static_cast<double>(r.n);
    const Eigen::Vector3d mean = r.sum_w / n;
    const Eigen::Vector3d scatter = ((r.sum_w2 - n * mean.cwiseAbs2()) / (n - 1.0)).cwiseMax(0.0);
    o.dim = 6;
    o.y.tail<3>() = corrected.dtheta_b / r.dt_s - C_bn.transpose() * w_ie_n;
    o.H.block<3, 3>(3, 6) = -C_bn.transpose() * nav::skew(w_ie_n) * u.segment<3>(6).asDiagonal();
    o.H.block<3, 3>(3, kSensorErrorStates + 3) =
        -Eigen::Matrix3d::Identity() * u.segment<3>(kSensorErrorStates + 3).asDiagonal();
    o.var.tail<3>() = (scatter / n).cwiseMax(arw_rad_per_sqrt_s * arw_rad_per_sqrt_s / r.dt_s);
}

// The walk along the nominal trajectory over arc k: the mechanization of the arc from its
// adjusted initial values with its sensor errors, reported to the visitor as samples
// (v.sample), propagation steps (v.step) and nodes (v.node). The start of a stretch also goes
// to v.start (its initial state, before its node). A join's shift has its sensor-error part;
// the navigation part needs the end of arc k - 1 and is left zero for the caller to set
// (join_shift). Returns the arc's last nominal state.
template <typename Visitor> nav::NavState walk_arc(const SmootherSetup &s, std::size_t k, Visitor &v) {
    const auto &imu = s.input.imu;
    const auto &dgps = s.input.dgps;
    const auto &bridges = s.input.bridge_noise;
    const ErrorVector u = state_units();
    if (s.check_cancel) {
        s.check_cancel();
    }
    const Arc &arc = s.arcs[k];
    const int ki = static_cast<int>(k);
    nav::NavState x0 = s.estimate.arc_initial[k];
    x0.utime = arc.start_utime;
    const nav::ImuErrors errors = arc_errors(s.estimate, s.layout, ki);
    nav::InsState ins = nav::ins_start(x0);

    WalkNode start;
    start.utime = arc.start_utime;
    const bool stretch_start = k == 0 || arc.after_break;
    if (k == 0) {
        start.kind = NodeKind::Start;
    } else {
        // error = nominal - truth: moving the nominal by d moves the error by d
        start.kind = arc.after_break ? NodeKind::Break : NodeKind::Join;
        start.shift.segment<12>(kSensorErrorStates) =
            arc_sensor_errors(s.estimate, s.layout, ki) - arc_sensor_errors(s.estimate, s.layout, ki - 1);
        start.gap_s = static_cast<double>(arc.start_utime - s.arcs[k - 1].end_utime) * 1e-6;
    }
    std::size_t j = arc.dgps_begin;
    Eigen::Vector3d w_ib_b = imu[arc.imu_begin].dtheta_b / imu[arc.imu_begin].dt_s;
    if (stretch_start) {
        while (j < arc.dgps_end && dgps[j].utime <= arc.start_utime) {
            start.obs.push_back(make_observation(s, j, x0, w_ib_b, u));
            ++j;
        }
        v.start(x0);
    }
    v.node(start);

    auto bridge = std::upper_bound(bridges.begin(), bridges.end(), arc.imu_begin,
                                   [](std::size_t i, const BridgeNoise &b) { return i < b.imu_end; });
    double step_h = 0.0, since_node = 0.0;
    // the second of rest being gathered, and the last one complete, not yet observed
    RestRates rest;
    std::optional<RestRates> rest_done;
    Eigen::Vector3d f_dt = Eigen::Vector3d::Zero(), dv_b = Eigen::Vector3d::Zero(), dth_b = dv_b;
    DrivenMatrix Q_bridge = DrivenMatrix::Zero();
    for (std::size_t i = arc.imu_begin; i < arc.imu_end; ++i) {
        const nav::ImuSample &sample = imu[i];
        nav::mechanize(ins, sample, errors, s.config.scheme);
        w_ib_b = sample.dtheta_b / sample.dt_s;
        const Eigen::Matrix3d C = ins.nav.q_bn.toRotationMatrix();
        f_dt += C * sample.dvel_b;
        dv_b += sample.dvel_b;
        dth_b += sample.dtheta_b;
        step_h += sample.dt_s;
        since_node += sample.dt_s;
        bool bridge_ends = false;
        if (bridge != bridges.end() && bridge->imu_end == i + 1) {
            // the interpolated rates err by the same amount all through the gap
            const BridgeVariance v = bridge_variance(*bridge);
            Q_bridge.block<3, 3>(0, 0).diagonal().array() += v.pos_m2;
            Q_bridge.block<3, 3>(3, 3).diagonal().array() += v.vel_m2ps2;
            Q_bridge.block<3, 3>(6, 6).diagonal().array() += v.att_rad2;
            ++bridge;
            bridge_ends = true;
        }
        v.sample(ins.nav);

        WalkNode node;
        node.utime = sample.utime;
        while (j < arc.dgps_end && dgps[j].utime <= sample.utime) {
            node.obs.push_back(
                make_observation(s, j, interpolate_state(ins.nav_prev, ins.nav, dgps[j].utime), w_ib_b, u));
            ++j;
        }
        const bool at_node = !node.obs.empty() || i + 1 == arc.imu_end || since_node >= kNodeInterval_s - 1e-9;
        // Each whole second of rest (counted from the period's start, so the windows do not
        // depend on where the nodes fall) gives one zero-velocity and zero angular-rate update,
        // at the next node.
        if (in_periods(s.input.static_periods, sample.utime)) {
            rest.add(sample);
            if (rest.dt_s >= kZuptInterval_s - 1e-9) {
                rest_done = rest;
                rest = RestRates{};
            }
        } else {
            rest = RestRates{};
            rest_done.reset();
        }
        if (at_node && rest_done && s.config.zupt_std_mps > 0.0) {
            node.obs.push_back(zero_velocity_observation(ins.nav, s.config.zupt_std_mps, u));
            if (rest_done->n > 2) {
                add_zero_rate_rows(node.obs.back(), *rest_done, errors, s.config.arw_rad_per_sqrt_s, C,
                                   nav::earth_rate_n(ins.nav.pos.lat_rad), u);
            }
            rest_done.reset();
        }
        // the net turn of the body since the step began (the sum of the increments: a vibration
        // that comes back does not end a step); a bridged gap's noise goes in where the gap ends
        const bool turned =
            step_h >= kMinStep_s - 0.5 * sample.dt_s && dth_b.squaredNorm() >= kMaxStepTurn_rad * kMaxStepTurn_rad;
        if (at_node || bridge_ends || turned || step_h >= kMaxStep_s - 1e-9) {
            if constexpr (Visitor::kNeedsSteps) {
                NominalStep ns;
                ns.h_s = step_h;
                ns.C_bn = C;
                ns.f_n = f_dt / step_h;
                ns.f_b = dv_b / step_h;
                ns.w_ib_b = dth_b / step_h;
                ns.w_ie_n = nav::earth_rate_n(ins.nav.pos.lat_rad);
                ns.w_en_n = nav::transport_rate_n(ins.nav.pos.lat_rad, ins.nav.pos.h_m, ins.nav.vel_n);
                ns.gravity_mps2 = nav::normal_gravity(ins.nav.pos.lat_rad, ins.nav.pos.h_m);
                const nav::Radii r = nav::radii(ins.nav.pos.lat_rad);
                ns.radius_m = std::sqrt(r.M_m * r.N_m) + ins.nav.pos.h_m;
                ErrorTransition t = error_transition(ns, s.config.dgps_correlation_time_s);
                t.Q.fixed = Q_bridge;
                Step st;
                st.end_utime = sample.utime;
                st.Phi = scaled_transition(t.Phi, u);
                st.Q = scaled_noise(t.Q, u);
                v.step(st);
            }
            step_h = 0.0;
            f_dt.setZero();
            dv_b.setZero();
            dth_b.setZero();
            Q_bridge.setZero();
        }
        if (at_node) {
            since_node = 0.0;
            v.node(node);
        }
    }
    return ins.nav;
}

// The navigation part of the shift at the join into arc k (k > 0, not after a break): from
// the end of arc k - 1 to arc k's start, scaled.
Vector9d join_shift(const SmootherSetup &s, std::size_t k, const nav::NavState &prev_end) {
    nav::NavState x0 = s.estimate.arc_initial[k];
    x0.utime = s.arcs[k].start_utime;
    return state_difference(x0, prev_end).cwiseQuotient(state_units().head<9>());
}

// One walk over all arcs in time order, the arcs `threads` at a time: each arc is walked into
// its own visitor (make(k)), and the visitors are handed to merge(k, visitor, end of arc k - 1
// or nullptr) in arc order. With more than one thread, a wave's merges run on a thread of their
// own while the next wave is walked (the output's sink formats and stores the epochs of one
// wave while the next is computed), so that at most two waves' visitor state is held beside
// what the merges keep; the merges are still one at a time and in arc order. What a merge throws
// is rethrown after the next wave's walk (unless that walk throws first).
template <typename Make, typename Merge>
void walk_in_waves(const SmootherSetup &s, int threads, Make make, Merge merge) {
    using Visitor = decltype(make(0));
    struct Wave {
        int k0 = 0;
        std::vector<Visitor> visitors;
        std::vector<nav::NavState> ends;
    };
    const int arcs = static_cast<int>(s.arcs.size());
    const int wave = std::max(1, threads);
    nav::NavState prev_end;
    auto merge_wave = [&](Wave &w) {
        for (std::size_t i = 0; i < w.visitors.size(); ++i) {
            const int k = w.k0 + static_cast<int>(i);
            merge(k, w.visitors[i], k > 0 ? &prev_end : nullptr);
            prev_end = w.ends[i];
        }
    };
    std::unique_ptr<Wave> merged; // the wave being merged
    std::future<void> merging;    // its merges, beside the next wave's walk
    for (int k0 = 0; k0 < arcs; k0 += wave) {
        const int k1 = std::min(arcs, k0 + wave);
        Wave w{k0, {}, std::vector<nav::NavState>(static_cast<std::size_t>(k1 - k0))};
        w.visitors.reserve(static_cast<std::size_t>(k1 - k0));
        for (int k = k0; k < k1; ++k) {
            w.visitors.push_back(make(k));
        }
        parallel_for(k0, k1, wave, [&](int k) {
            const auto i = static_cast<std::size_t>(k - k0);
            w.ends[i] = walk_arc(s, static_cast<std::size_t>(k), w.visitors[i]);
        });
        if (merging.valid()) {
            merging.get(); // the wave before merged (what its merges threw, rethrown)
        }
        if (wave > 1) {
            merged = std::make_unique<Wave>(std::move(w));
            merging = std::async(std::launch::async, [&] { merge_wave(*merged); });
        } else {
            merge_wave(w);
        }
    }
    if (merging.valid()) {
        merging.get();
    }
}

// At most as many nodes as the walk makes: one per DGPS epoch, one per second, two per arc.
std::size_t node_count_bound(const SmootherSetup &s) {
    if (s.input.imu.empty()) {
        return 0;
    }
    const double span_s = static_cast<double>(s.input.imu.back().utime - s.input.imu.front().utime) * 1e-6;
    return s.input.dgps.size() + static_cast<std::size_t>(span_s / kNodeInterval_s) + 2 * s.arcs.size() + 2;
}

// The same bound for arc k alone.
std::size_t arc_node_count_bound(const SmootherSetup &s, std::size_t k) {
    const Arc &a = s.arcs[k];
    const double span_s = static_cast<double>(a.end_utime - a.start_utime) * 1e-6;
    return a.dgps_end - a.dgps_begin + static_cast<std::size_t>(span_s / kNodeInterval_s) + 3;
}

// Pass 1: the nodes with their transitions and observations.
struct NodeBuilder {
    static constexpr bool kNeedsSteps = true;
    const AdjustConfig &config;
    const std::vector<Arc> &arcs;
    std::vector<Node> nodes;
    ErrorMatrix Phi = ErrorMatrix::Identity();
    IntervalNoise Q;

    void start(const nav::NavState &) {}
    void sample(const nav::NavState &) {}
    void step(const Step &st) {
        // over the interval: Phi <- Phi_s Phi, Q <- Phi_s Q Phi_s^T + Q_s, by blocks
        // (transition_product's shape): the navigation states (the first 9) move with everything
        // before the DGPS errors, the biases walk and the scale factors stay (their rows are the
        // identity's, in Phi_s and so in Phi), the DGPS errors only decay (error_dynamics.hpp).
        // With Phi_s = [N B S; 0 I 0; 0 0 d I] (N 9 x 9, B 9 x 6 on the biases, S 9 x 6 on the
        // scale factors) Phi's navigation rows become N Phi_nav + [0 B S 0].
        constexpr int kNav = kSensorErrorStates, kBias = kDrivenStates - kNav;
        const Eigen::Matrix<double, kNav, kNav> N = st.Phi.topLeftCorner<kNav, kNav>();
        const Eigen::Matrix<double, kNav, kBias> B = st.Phi.block<kNav, kBias>(0, kNav);
        Eigen::Matrix<double, kNav, kDgpsErrorStates> nav;
        column_product(N, Phi.topLeftCorner<kNav, kDgpsErrorStates>(), nav);
        Phi.topLeftCorner<kNav, kDgpsErrorStates>() = nav + st.Phi.topLeftCorner<kNav, kDgpsErrorStates>();
        Phi.topLeftCorner<kNav, kNav>() -= N; // the sum above added N itself to the first block
        const double d = st.Phi(kDgpsErrorStates, kDgpsErrorStates);
        Phi.bottomRightCorner<3, 3>() *= d;
        // q <- A q A^T + q_s with A = [N B; 0 I] on the 15 driven states, q = [q11 q12; q21 q22]:
        // X = N q11 + B q21 and Y = N q12 + B q22 give A q A^T = [X N^T + Y B^T, Y; Y^T, q22]
        auto propagate = [&](DrivenMatrix &q, const DrivenMatrix &q_s) {
            Eigen::Matrix<double, kNav, kNav> X, X_b, top;
            Eigen::Matrix<double, kNav, kBias> Y, Y_b;
            column_product(N, q.topLeftCorner<kNav, kNav>(), X);
            column_product(B, q.bottomLeftCorner<kBias, kNav>(), X_b);
            X += X_b;
            column_product(N, q.topRightCorner<kNav, kBias>(), Y);
            column_product(B, q.bottomRightCorner<kBias, kBias>(), Y_b);
            Y += Y_b;
            column_product(X, N.transpose(), top);
            column_product(Y, B.transpose(), X_b);
            q.topLeftCorner<kNav, kNav>() = top + X_b;
            q.topRightCorner<kNav, kBias>() = Y;
            q.bottomLeftCorner<kBias, kNav>() = Y.transpose();
            q += q_s;
        };
        // the white noise of the increments reaches the navigation states alone (q12, q22 zero):
        // A q A^T = N q11 N^T
        for (const int g : {kVrw, kArw}) {
            DrivenMatrix &q = Q.imu[static_cast<std::size_t>(g)];
            Eigen::Matrix<double, kNav, kNav> X;
            column_product(N, q.topLeftCorner<kNav, kNav>(), X);
            column_product(X, N.transpose(), q.topLeftCorner<kNav, kNav>());
            q += st.Q.imu[static_cast<std::size_t>(g)];
        }
        for (const int g : {kAccelBiasWalk, kGyroBiasWalk}) {
            propagate(Q.imu[static_cast<std::size_t>(g)], st.Q.imu[static_cast<std::size_t>(g)]);
        }
        for (std::size_t g = 0; g < Q.dgps.size(); ++g) {
            Q.dgps[g] = d * d * Q.dgps[g] + st.Q.dgps[g];
        }
        if (st.Q.fixed.any() || Q.fixed.any()) { // bridged samples only: their noise is in the navigation states
            propagate(Q.fixed, st.Q.fixed);
        }
    }
    void node(const WalkNode &w) {
        Node &n = nodes.emplace_back();
        n.kind = w.kind;
        n.utime = w.utime;
        n.obs = w.obs;
        n.shift = w.shift.cwiseQuotient(state_units());
        if (w.kind == NodeKind::Step) {
            n.Phi = Phi;
            // symmetric to the last bit (the products of step() are so only to rounding), so that
            // the filter's covariances, which add it, are too
            for (std::size_t g = 0; g < Q.imu.size(); ++g) {
                n.Q.imu[g] = 0.5 * (Q.imu[g] + Q.imu[g].transpose());
            }
            n.Q.dgps = Q.dgps; // diagonal
            n.Q.fixed = 0.5 * (Q.fixed + Q.fixed.transpose());
        } else if (w.kind == NodeKind::Break) {
            // the vehicle moved unobserved: fresh navigation states, the biases walk on
            n.Phi.topLeftCorner<9, 9>().setZero();
            const ErrorVector p = prior_std(config).cwiseQuotient(state_units());
            n.Q.fixed.topLeftCorner<9, 9>() = p.head<9>().cwiseAbs2().asDiagonal();
            for (int g = kAccelBiasWalk; g <= kGyroBiasWalk; ++g) {
                const int r = g == kAccelBiasWalk ? 9 : 12;
                const double unit = state_units()[r];
                n.Q.imu[static_cast<std::size_t>(g)].block<3, 3>(r, r).diagonal().setConstant(w.gap_s / (unit * unit));
            }
            // and so do the DGPS errors: the Gauss-Markov process over the gap, exactly
            const double tau = config.dgps_correlation_time_s, decay = std::exp(-w.gap_s / tau);
            const double unit = state_units()[kDgpsErrorStates];
            const double per_density = 0.5 * tau * (1.0 - decay * decay) / (unit * unit);
            n.Phi.block<3, 3>(kDgpsErrorStates, kDgpsErrorStates).diagonal().setConstant(decay);
            n.Q.dgps[0].topLeftCorner<2, 2>().diagonal().setConstant(per_density);
            n.Q.dgps[1](2, 2) = per_density;
        }
        Phi.setIdentity();
        Q = IntervalNoise{};
    }
};

// Pass 1 about a nominal close to the one the nodes were built about (the chord step of the
// least-squares stage, adjustment.hpp, here for the smoother's relinearizations): the nodes'
// observations and shifts from the new nominal, their transitions and interval noise kept. The
// nodes fall where they did (DGPS epochs, arc ends, whole seconds: the data's times, not the
// nominal's), which node() checks.
struct NodeRefresher {
    static constexpr bool kNeedsSteps = false;
    std::vector<Node> &nodes;
    std::size_t next = 0; // the arc's next node

    void start(const nav::NavState &) {}
    void sample(const nav::NavState &) {}
    void step(const Step &) {}
    void node(const WalkNode &w) {
        if (next >= nodes.size() || nodes[next].utime != w.utime || nodes[next].kind != w.kind) {
            throw std::logic_error("NodeRefresher: the walk's nodes are not those it refreshes");
        }
        Node &n = nodes[next++];
        n.obs = w.obs;
        n.shift = w.shift.cwiseQuotient(state_units());
    }
};

// The trajectory epoch of nominal state x corrected by the smoothed navigation error z_nav
// (scaled, covariance P_nav; u the units of the navigation states).
TrajectoryEpoch corrected_epoch(const nav::NavState &x, const Vector9d &z_nav, const Matrix9d &P_nav, const Vector9d &u,
                                double scale) {
    const Vector9d dx = z_nav.cwiseProduct(u);
    const Matrix9d C = u.asDiagonal() * P_nav * u.asDiagonal() * scale;
    TrajectoryEpoch e;
    e.state = apply_state_correction(x, -dx);
    e.state.utime = x.utime;
    e.std_pos_ned_m = C.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    e.std_vel_ned_mps = C.diagonal().segment<3>(3).cwiseMax(0.0).cwiseSqrt();
    e.std_rpy_rad = euler_std(e.state.q_bn, C.block<3, 3>(6, 6));
    return e;
}

// Pass 2: between each two nodes, the steps smoothed once more (the same recursion over the
// steps, from the nodes' filtered and smoothed values) and every output sample corrected by
// the smoothed error interpolated linearly in time between the steps around it.
struct OutputWriter {
    static constexpr bool kNeedsSteps = true;
    OutputWriter(const std::vector<Node> &n, std::size_t first_node, const NoiseDensities &densities, int64_t interval,
                 double variance_scale)
        : nodes(n), q(densities), interval_us(interval), scale(variance_scale), next_node(first_node) {}

    const std::vector<Node> &nodes;
    const NoiseDensities &q;
    Vector9d u_nav = state_units().head<9>();
    int64_t interval_us = 0;
    double scale = 1.0;
    std::vector<TrajectoryEpoch> out;
    std::size_t next_node = 0;
    int64_t last_slot = -1;
    std::vector<nav::NavState> samples;
    std::vector<Step> steps;
    bool pending_start = false;
    nav::NavState start_state;

    bool wanted(int64_t utime) {
        const int64_t slot = interval_us > 0 ? utime / interval_us : utime;
        if (slot == last_slot) {
            return false;
        }
        last_slot = slot;
        return true;
    }
    void start(const nav::NavState &x) {
        if (wanted(x.utime)) {
            pending_start = true;
            start_state = x;
        }
    }
    void sample(const nav::NavState &x) {
        if (wanted(x.utime)) {
            samples.push_back(x);
        }
    }
    void step(const Step &st) { steps.push_back(st); }
    void node(const WalkNode &) {
        const Node &n = nodes[next_node];
        if (pending_start) {
            out.push_back(corrected_epoch(start_state, n.z_s.head<9>(), n.P_s.topLeftCorner<9, 9>(), u_nav, scale));
            pending_start = false;
        }
        if (next_node > 0 && !steps.empty()) {
            write_interval(nodes[next_node - 1], n);
        }
        samples.clear();
        steps.clear();
        ++next_node;
    }

    void write_interval(const Node &from, const Node &to) {
        const std::size_t m = steps.size();
        std::vector<ErrorVector> z(m + 1);
        std::vector<ErrorMatrix> P(m + 1);
        std::vector<int64_t> t(m + 1);
        z[0] = from.z_f;
        P[0] = from.P_f;
        t[0] = from.utime;
        for (std::size_t i = 0; i < m; ++i) {
            const Step &st = steps[i];
            z[i + 1] = transition_product(st.Phi, z[i]);
            P[i + 1] = propagated_covariance(st.Phi, P[i]);
            add_process_noise(P[i + 1], st.Q, q);
            t[i + 1] = st.end_utime;
        }
        // The steps smoothed by the backward recursions of the fast state smoother (Durbin &
        // Koopman 2012 eq. 4.44, 4.69; noise_estimation.cpp): r = P^-1 (z_s - z) and
        // N = P^-1 (P - P_s) P^-1 at the node's prediction (P[m], to.P_p but for the rounding),
        // carried back over the steps, which observe nothing, by r <- Phi^T r and
        // N <- Phi^T N Phi, give z_s = z + P r and P_s = P - P N P at each step: the RTS
        // recursion's values with one factorization per interval instead of one per step, and
        // only in the navigation states the output needs.
        std::vector<Vector9d> zs(m + 1);
        std::vector<Matrix9d> Ps(m + 1);
        zs[m] = to.z_s.head<9>();
        Ps[m] = to.P_s.topLeftCorner<9, 9>();
        const Eigen::LDLT<ErrorMatrix> ldlt(P[m]);
        ErrorVector r = ldlt.solve(to.z_s - z[m]);
        ErrorMatrix N = ldlt.solve(ldlt.solve(P[m] - to.P_s).transpose());
        for (std::size_t i = m; i-- > 0;) {
            r = transposed_transition_product(steps[i].Phi, r);
            N = back_propagated_information(steps[i].Phi, N);
            const Eigen::Matrix<double, 9, kErrorStates> P_nav = P[i].topRows<9>();
            zs[i] = z[i].head<9>() + P_nav * r;
            const Matrix9d C = P[i].topLeftCorner<9, 9>() - P_nav * N * P_nav.transpose();
            Ps[i] = 0.5 * (C + C.transpose());
        }
        std::size_t i = 0;
        for (const nav::NavState &x : samples) {
            while (i + 1 < m && t[i + 1] < x.utime) {
                ++i;
            }
            const double span = static_cast<double>(t[i + 1] - t[i]);
            const double w = span > 0.0 ? std::clamp(static_cast<double>(x.utime - t[i]) / span, 0.0, 1.0) : 1.0;
            out.push_back(
                corrected_epoch(x, (1.0 - w) * zs[i] + w * zs[i + 1], (1.0 - w) * Ps[i] + w * Ps[i + 1], u_nav, scale));
        }
    }
};

// Moves the nominal by the smoothed error at each arc's start (initial values) and over each
// arc (biases; the scale factors are one constant), as an iterated filter relinearizes (Gelb
// 1974 §6.1), by `step` times the correction (1: the Gauss-Newton step). Returns the largest
// correction of an initial value or sensor error in its smoothed std (of the whole correction).
double relinearize(const std::vector<Node> &nodes, const std::vector<std::size_t> &arc_start,
                   const UnknownLayout &layout, int sensor_errors, double step, Estimate &est) {
    const ErrorVector u = state_units();
    double largest = 0.0;
    auto ratio = [](const Node &n, int i) { return std::abs(n.z_s[i]) / std::sqrt(std::max(n.P_s(i, i), 1e-300)); };
    Eigen::Matrix<double, 6, 1> bias_sum = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t k = 0; k < arc_start.size(); ++k) {
        const Node &n0 = nodes[arc_start[k]];
        const ErrorVector dx = step * n0.z_s.cwiseProduct(u);
        est.arc_initial[k] = apply_state_correction(est.arc_initial[k], -dx.head<9>());
        for (int i = 0; i < 9; ++i) {
            largest = std::max(largest, ratio(n0, i));
        }
        const std::size_t end = k + 1 < arc_start.size() ? arc_start[k + 1] : nodes.size();
        Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero(), mean_std = mean;
        for (std::size_t j = arc_start[k]; j < end; ++j) {
            mean += nodes[j].z_s.segment<6>(9).cwiseProduct(u.segment<6>(9));
            mean_std += nodes[j].P_s.diagonal().segment<6>(9).cwiseSqrt().cwiseProduct(u.segment<6>(9));
        }
        mean /= static_cast<double>(end - arc_start[k]);
        mean_std /= static_cast<double>(end - arc_start[k]);
        if (sensor_errors >= 6) {
            largest = std::max(largest, mean.cwiseAbs().cwiseQuotient(mean_std.cwiseMax(1e-300)).maxCoeff());
        }
        if (layout.arc_biases) {
            est.arc_bias[k] -= step * mean;
        }
        bias_sum += mean * static_cast<double>(end - arc_start[k]);
    }
    const Node &first = nodes.front();
    if (!layout.arc_biases && sensor_errors >= 6) {
        const Eigen::Matrix<double, 6, 1> mean = bias_sum / static_cast<double>(nodes.size());
        est.errors.accel_bias_mps2 -= step * mean.head<3>();
        est.errors.gyro_bias_radps -= step * mean.tail<3>();
    }
    if (sensor_errors >= 12) {
        const ErrorVector dx = step * first.z_s.cwiseProduct(u);
        est.errors.accel_scale -= dx.segment<3>(15);
        est.errors.gyro_scale -= dx.segment<3>(18);
        for (int i = 15; i < kDgpsErrorStates; ++i) {
            largest = std::max(largest, ratio(first, i));
        }
    }
    return largest;
}

// The lever arm's correction b from the last run (LeverArmRegression in smoother_nodes.hpp),
// with the prior lever_arm_prior_m about the settings' lever arm l0: minimizing
// sum |nu - E b|^2_S^-1 + |l + b - l0|^2 / s^2 over the free components, N b_F = g_F with
// N = sum E^T S^-1 E + I / s^2 and g = sum E^T S^-1 nu - (l - l0) / s^2.
// Which components are free: all of them with estimate_lever_arm; otherwise a component stays
// at the settings' value until the data reject it, by data snooping on the components
// (Baarda 1968): the w-test of a bias in each held component given the free ones,
// w^2 = g_c^2 / N_c with the Schur complements N_c = N_jj - N_jF N_FF^-1 N_Fj and
// g_c = g_j - N_jF N_FF^-1 g_F, chi^2(1) when the component is right; the largest above the
// outlier_alpha quantile is freed, and the test repeated. A lever arm is measured to a
// centimetre or so and mistaken by a blunder in one axis (a sign, an axis read the other way),
// so the components the data barely see keep their measured values.
struct LeverArmStep {
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    Eigen::Vector3d std = Eigen::Vector3d::Zero(); // 0 for a held component
    double largest_ratio = 0.0;                    // max |b_i| / std_i over the free ones
};

LeverArmStep lever_arm_step(const LeverArmRegression &reg, const Eigen::Vector3d &l, const AdjustConfig &config,
                            std::array<bool, 3> &free) {
    const double w = 1.0 / (config.lever_arm_prior_m * config.lever_arm_prior_m);
    const Eigen::Matrix3d N = reg.information + w * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d g = reg.normal - w * (l - config.lever_arm_m);
    // the free components' N_FF^-1 (zero rows and columns elsewhere): N with the held rows and
    // columns replaced by those of the identity inverts to N_FF^-1 in the free block
    auto free_inverse = [&N](const std::array<bool, 3> &f) {
        auto held = [&f](int i) { return !f[static_cast<std::size_t>(i)]; };
        Eigen::Matrix3d N_f = N;
        for (int i = 0; i < 3; ++i) {
            if (held(i)) {
                N_f.row(i).setZero();
                N_f.col(i).setZero();
                N_f(i, i) = 1.0;
            }
        }
        Eigen::Matrix3d inv = N_f.ldlt().solve(Eigen::Matrix3d::Identity());
        for (int i = 0; i < 3; ++i) {
            if (held(i)) {
                inv.row(i).setZero();
                inv.col(i).setZero();
            }
        }
        return inv;
    };
    if (config.estimate_lever_arm) {
        free = {true, true, true};
    } else {
        const double crit = chi2_quantile(1.0 - config.outlier_alpha, 1.0);
        for (;;) {
            const Eigen::Matrix3d inv = free_inverse(free);
            int worst = -1;
            double worst_w2 = crit;
            for (int j = 0; j < 3; ++j) {
                if (free[static_cast<std::size_t>(j)]) {
                    continue;
                }
                const double N_c = N(j, j) - N.row(j).dot(inv * N.col(j));
                const double g_c = g[j] - N.row(j).dot(inv * g);
                const double w2 = N_c > 0.0 ? g_c * g_c / N_c : 0.0;
                if (w2 > worst_w2) {
                    worst = j;
                    worst_w2 = w2;
                }
            }
            if (worst < 0) {
                break;
            }
            free[static_cast<std::size_t>(worst)] = true;
        }
    }
    const Eigen::Matrix3d inv = free_inverse(free);
    LeverArmStep st;
    st.b = inv * g;
    st.std = inv.diagonal().cwiseMax(0.0).cwiseSqrt();
    for (int i = 0; i < 3; ++i) {
        if (st.std[i] > 0.0) {
            st.largest_ratio = std::max(st.largest_ratio, std::abs(st.b[i]) / st.std[i]);
        }
    }
    return st;
}

// The candidate starts of the first noise estimate (best_noise_start): the settings' model, then
// each grade's typical noise figures (apply_grade_noise_figures) with the settings' DGPS figures
// and factors, a grade the settings already are (to their rounding) left out; each with the
// grade it comes from (none: the settings).
struct NoiseStarts {
    std::vector<NoiseModel> models;
    std::vector<std::optional<ImuGrade>> grades;
};

NoiseStarts noise_starts(const AdjustConfig &config, const NoiseModel &settings_model) {
    NoiseStarts starts{{settings_model}, {std::nullopt}};
    for (ImuGrade g : {ImuGrade::Navigation, ImuGrade::Tactical, ImuGrade::Mems, ImuGrade::Consumer}) {
        AdjustConfig c = config;
        apply_grade_noise_figures(c, g);
        NoiseModel m = settings_model;
        m.q = noise_densities(c);
        const bool same = std::equal(m.q.begin(), m.q.end(), settings_model.q.begin(),
                                     [](double a, double b) { return std::abs(std::log(a / b)) < 1e-3; });
        if (!same) {
            starts.models.push_back(m);
            starts.grades.emplace_back(g);
        }
    }
    return starts;
}

} // namespace

SmootherResult smooth_trajectory(const SmootherSetup &setup) {
    const AdjustConfig &config = setup.config;
    if (setup.first_estimate_only &&
        (config.noise_model != NoiseModelMode::Estimate || setup.noise_start != nullptr || !setup.readjust_with)) {
        throw std::logic_error(
            "smooth_trajectory: first_estimate_only is a first noise estimate's test for readjust_with");
    }
    const ErrorVector u = state_units();
    const int sensor_errors = nav::imu_error_count(config.sensor_errors);
    NoiseModel settings_model;
    settings_model.q = noise_densities(config);
    NoiseModel model = setup.noise_start != nullptr ? setup.noise_start->model : settings_model;
    SmootherResult r;
    Estimate est = setup.estimate;
    std::vector<Node> nodes;
    std::vector<std::size_t> arc_start; // the node of each arc's start
    // of the last noise estimate, to start the next
    std::optional<NoiseCurvature> curvature;
    if (setup.noise_start != nullptr) {
        curvature = setup.noise_start->inverse_curvature;
    }
    double prev_correction = 1e300;
    ScaleGroupsHeld held{};
    bool scales_selected = false, model_changed_before = false;
    // how far the nominal moved since the nodes' transitions were computed (< 0: no nodes yet)
    double transitions_drift = -1.0;
    // the observations the outlier test rejected, kept over the runs (each builds its nodes
    // anew): DGPS fixes by index, zero-velocity updates by time
    std::vector<char> dgps_out(setup.input.dgps.size(), 0);
    std::vector<int64_t> zupt_out;
    // The lever arm: estimated when the settings say so (then also by the least-squares stage),
    // or tested against the data and moved once they reject the settings' value (check_lever_arm)
    const bool lever_free = config.estimate_lever_arm || config.check_lever_arm;
    bool noise_again = false;
    std::array<bool, 3> lever_axes{}; // the components estimated (lever_arm_step)
    int extra_noise_estimates = kExtraNoiseEstimates;
    LeverArmRegression lever;
    // the chi^2 quantiles of the outlier test and of the gross-error screen, by dimension
    auto critical_values = [](double alpha) {
        std::array<double, 7> crit{};
        for (std::size_t d = 1; d < crit.size(); ++d) {
            crit[d] = chi2_quantile(1.0 - alpha, static_cast<double>(d));
        }
        return crit;
    };
    const std::array<double, 7> crit_by_dim = critical_values(config.outlier_alpha);
    const std::array<double, 7> gross_by_dim = critical_values(kGrossErrorAlpha);
    for (int pass = 1;; ++pass) {
        const SmootherSetup current{
            setup.input,   setup.config, setup.arcs, setup.layout, est, setup.output_interval_us, setup.check_cancel,
            setup.threads, nullptr,      {}};
        // the navigation part of the shift at the join into arc k, which walk_arc leaves to the
        // merge (it needs the end of arc k - 1)
        auto set_join_shift = [&](Node &first, std::size_t k, const nav::NavState *prev_end) {
            if (prev_end != nullptr && !setup.arcs[k].after_break) {
                first.shift.head<9>() = join_shift(current, k, *prev_end);
            }
        };
        if (config.design_reuse_std > 0.0 && transitions_drift >= 0.0 && transitions_drift <= config.design_reuse_std) {
            // the nominal moved by less than design_reuse_std of its std since the nodes'
            // transitions were computed: within a few std the error model's transitions and
            // noise change by the attitude's and the specific force's error, parts per thousand
            // of their coupling terms at most, and only the observations are walked again
            walk_in_waves(
                current, setup.threads,
                [&](int k) {
                    return NodeRefresher{nodes, arc_start[static_cast<std::size_t>(k)]};
                },
                [&](int k, NodeRefresher &b, const nav::NavState *prev_end) {
                    const auto ku = static_cast<std::size_t>(k);
                    const std::size_t end = ku + 1 < arc_start.size() ? arc_start[ku + 1] : nodes.size();
                    if (b.next != end) {
                        throw std::logic_error("NodeRefresher: an arc's walk left some of its nodes");
                    }
                    set_join_shift(nodes[arc_start[ku]], ku, prev_end);
                });
        } else {
            nodes.clear(); // the last run's storage, its pages already mapped
            nodes.reserve(node_count_bound(setup));
            arc_start.clear();
            walk_in_waves(
                current, setup.threads,
                [&](int k) {
                    NodeBuilder b{config, setup.arcs, {}, ErrorMatrix::Identity(), IntervalNoise{}};
                    b.nodes.reserve(arc_node_count_bound(current, static_cast<std::size_t>(k)));
                    return b;
                },
                [&](int k, NodeBuilder &b, const nav::NavState *prev_end) {
                    const auto ku = static_cast<std::size_t>(k);
                    set_join_shift(b.nodes.front(), ku, prev_end);
                    arc_start.push_back(nodes.size());
                    std::move(b.nodes.begin(), b.nodes.end(), std::back_inserter(nodes));
                    b.nodes = {};
                });
            transitions_drift = 0.0;
        }

        for (Node &n : nodes) {
            for (Observation &o : n.obs) {
                o.rejected = o.zero_velocity ? std::find(zupt_out.begin(), zupt_out.end(), n.utime) != zupt_out.end()
                                             : dgps_out[o.dgps] != 0;
            }
        }
        // keeps the nodes' rejections for the runs that follow; returns how many DGPS fixes' changed
        auto record_exclusions = [&] {
            zupt_out.clear();
            std::size_t dgps_changed = 0;
            for (const Node &n : nodes) {
                for (const Observation &o : n.obs) {
                    if (o.zero_velocity) {
                        if (o.rejected) {
                            zupt_out.push_back(n.utime);
                        }
                    } else {
                        dgps_changed += (dgps_out[o.dgps] != 0) != o.rejected ? 1 : 0;
                        dgps_out[o.dgps] = o.rejected ? 1 : 0;
                    }
                }
            }
            return dgps_changed;
        };

        FilterSettings fs;
        // the sensor-error prior is about zero (the gyro biases: about what a rest shows): its
        // error is the nominal value less that
        Eigen::Matrix<double, 12, 1> centre = Eigen::Matrix<double, 12, 1>::Zero();
        centre.segment<3>(3) = setup.input.gyro_bias_prior_centre_radps;
        fs.prior_z.segment<12>(kSensorErrorStates) =
            (arc_sensor_errors(est, setup.layout, 0) - centre).cwiseQuotient(u.segment<12>(kSensorErrorStates));
        fs.dgps_tau_s = config.dgps_correlation_time_s;
        fs.prior_P = prior_std(config, held).cwiseQuotient(u).cwiseAbs2().asDiagonal();
        fs.q = model.q;
        fs.r = model.r;
        auto run = [&] {
            if (lever_free) {
                filter_nodes(nodes, fs, lever);
            } else {
                filter_nodes(nodes, fs);
            }
            smooth_nodes(nodes);
        };
        // Rounds of data snooping on the smoothed residuals (reject_outliers) at the critical
        // values crit() gives, each followed by a run without what it rejected; the changes.
        auto rejection_rounds = [&](const auto &crit) {
            int changes = 0;
            for (int round = 0; round < config.max_rejection_rounds; ++round) {
                const int n = reject_outliers(nodes, fs.r, crit(), kOutlierWindowUs);
                if (n == 0) {
                    break;
                }
                changes += n;
                run();
            }
            return changes;
        };
        if (pass == 1 && config.max_rejection_rounds > 0) {
            // Gross errors out before the noise model is fitted (a blunder of metres among
            // centimetre fixes would be taken for noise and hide itself): the smoothed residuals'
            // test at kGrossErrorAlpha over the scale the median test shows, since the noise
            // model before its estimate (the settings', or an earlier adjustment's estimate) may
            // be far too tight for the IMU. Whatever fits once the nominal is close comes back
            // (reject_outliers).
            run();
            rejection_rounds([&] {
                const double scale = robust_test_scale(nodes, fs.r);
                std::array<double, 7> gross = gross_by_dim;
                for (double &c : gross) {
                    c *= scale;
                }
                return gross;
            });
            record_exclusions();
        }
        if (config.noise_model == NoiseModelMode::Estimate &&
            (pass <= kNoiseEstimatePasses || (noise_again && extra_noise_estimates > 0))) {
            if (pass > kNoiseEstimatePasses) {
                --extra_noise_estimates;
            }
            noise_again = false;
            // The noise model is that of the IMU in motion, from the DGPS epochs: the zero-velocity
            // updates are pseudo-observations whose std is a setting, and at rest a MEMS IMU's
            // errors are not those of motion (vibration, dynamics), so a stationary model fitted to
            // both would be pulled to the rest level (on the real walk it took the horizontal DGPS
            // wander out of the model and rejected 14 fixes instead of 6).
            fs.use_zero_velocity = false;
            NoiseModel start = model;
            if (!curvature) {
                // the first estimate without an earlier one (setup.noise_start): from the
                // settings' values or, when the data fit one of them better, a grade's typical
                // figures (the settings are often a grade's preset or a data sheet's, decades from
                // the sensor's)
                const NoiseStarts starts = noise_starts(config, settings_model);
                const std::size_t chosen = best_noise_start(nodes, fs, starts.models, settings_model);
                start = starts.models[chosen];
                r.noise_start_grade = starts.grades[chosen];
                if (setup.first_estimate_only && !r.noise_start_grade) {
                    return r; // the settings' figures fit best
                }
            }
            const NoiseEstimate e =
                estimate_noise_model(nodes, fs, start, settings_model, curvature ? &*curvature : nullptr);
            curvature = e.full_inverse_curvature;
            fs.use_zero_velocity = true;
            model = e.model;
            // its std: noise_model_std, once the relinearizations stop
            r.noise_iterations += e.iterations;
            r.noise_converged = e.converged;
            r.noise_held = e.held;
            if (setup.readjust_with && setup.readjust_with(model, e.std)) {
                r.noise = model;
                r.noise_std = e.std;
                r.noise_end = NoiseStart{model, *curvature};
                r.superseded = true;
                return r;
            }
            if (setup.first_estimate_only) {
                return r; // the estimate is near enough the settings'
            }
        }
        fs.q = model.q;
        fs.r = model.r;
        run();
        r.relinearizations = pass;
        Estimate next = est;
        r.largest_correction = relinearize(nodes, arc_start, setup.layout, sensor_errors, 1.0, next);
        // The epochs are tested once the nominal is close (while it is more than its std away,
        // the residuals measure the linearization, not blunders).
        if (r.largest_correction < 1.0 && rejection_rounds([&] { return crit_by_dim; }) > 0) {
            // the noise model was fitted with these outliers in (they inflate the DGPS factors);
            // the few a right model rejects at outlier_alpha do not move it
            const std::size_t changed = record_exclusions();
            noise_again = noise_again || static_cast<double>(changed) >
                                             kNoiseRefitShare * static_cast<double>(setup.input.dgps.size());
            next = est;
            r.largest_correction = relinearize(nodes, arc_start, setup.layout, sensor_errors, 1.0, next);
        }
        if (!model_changed_before && r.largest_correction > kMinShrink * prev_correction &&
            r.largest_correction >= 1.0) {
            // the last full step did not bring the nominal closer and it is still more than its
            // std away (it overshot where the problem is far from linear, e.g. a heading the data
            // barely see): half a step (damped Gauss-Newton; Dennis & Schnabel 1983 §6.3). Near
            // the solution the problem is linear and full steps are right.
            next = est;
            relinearize(nodes, arc_start, setup.layout, sensor_errors, 0.5, next);
        }
        if (lever_free && r.largest_correction < 1.0) {
            // once the nominal is close, as the outlier test
            const LeverArmStep ls = lever_arm_step(lever, est.lever_arm_b, config, lever_axes);
            r.lever_arm_std = ls.std;
            if (lever_axes[0] || lever_axes[1] || lever_axes[2]) {
                // the observations as the corrected lever arm gives them, y - G b (linear in b),
                // smoothed again, so that the states the next run starts from go with it
                for (Node &n : nodes) {
                    for (Observation &o : n.obs) {
                        o.y.head(o.dim) -= o.G.topRows(o.dim) * ls.b;
                    }
                }
                run();
                next = est;
                next.lever_arm_b = est.lever_arm_b + ls.b;
                r.largest_correction =
                    std::max(relinearize(nodes, arc_start, setup.layout, sensor_errors, 1.0, next), ls.largest_ratio);
                r.lever_arm_std = lever_arm_step(lever, next.lever_arm_b, config, lever_axes).std;
                // the noise model was fitted to residuals the wrong lever arm shaped
                noise_again = noise_again || ls.largest_ratio > 1.0;
            }
        }
        bool model_changed = false;
        if (!scales_selected && r.largest_correction < 1.0 && sensor_errors >= 12) {
            scales_selected = true; // once the nominal is close, so that the estimates mean something
            model_changed = hold_insignificant_scales(nodes.front(), next, held);
        }
        if ((r.largest_correction < kRelinearizeBelow && !model_changed) || pass == kMaxRelinearizations) {
            if (config.noise_model == NoiseModelMode::Estimate) { // estimated in the first pass at least
                // the noise model's std from the curvature once, about the final nominal (not in
                // every estimate: each further pass estimates the model again), the nodes then
                // filtered and smoothed again as the last run left them
                fs.use_zero_velocity = false;
                r.noise_std = noise_model_std(nodes, fs, model, settings_model, r.noise_held);
                fs.use_zero_velocity = true;
                run();
            }
            break;
        }
        prev_correction = r.largest_correction;
        model_changed_before = model_changed; // a correction after a model change is no overshoot
        // the nominal's move in std (at most: a damped step moves it by half), summed since the
        // transitions were computed; a scale factor held at zero moves it by what it was
        transitions_drift = model_changed ? -1.0 : transitions_drift + r.largest_correction;
        est = std::move(next);
    }
    r.noise = model;
    if (curvature) {
        r.noise_end = NoiseStart{model, *curvature};
    }
    r.lever_arm_b = est.lever_arm_b;
    r.lever_arm_moved = lever_axes[0] || lever_axes[1] || lever_axes[2];
    if (sensor_errors >= 12) {
        // the nominal est is the last run's; its smoothed correction is below 0.1 std
        const ErrorVector err = nodes.front().z_s.cwiseProduct(u);
        const ErrorVector sd = nodes.front().P_s.diagonal().cwiseSqrt().cwiseProduct(u);
        for (std::size_t g = 0; g < held.size(); ++g) {
            const int i = 3 * static_cast<int>(g), state = kScaleGroupState[g];
            if (!held[g]) {
                r.scale_factors.segment<3>(i) = scale_group(est.errors, g) - err.segment<3>(state);
                r.scale_factor_std.segment<3>(i) = sd.segment<3>(state);
            }
        }
        r.scales_held = held;
    }
    const NoiseDensities q = model.q;
    r.rejected.assign(setup.input.dgps.size(), 0);
    Eigen::Vector3d sq = Eigen::Vector3d::Zero();
    int accepted = 0;
    for (const Node &n : nodes) {
        for (const Observation &o : n.obs) {
            if (o.zero_velocity) {
                ++r.zupt_used;
                r.zupt_rejected += o.rejected ? 1 : 0;
                continue; // not a DGPS epoch: neither a residual nor in sigma0
            }
            const int d = o.dim;
            const Eigen::MatrixXd H = o.H.topRows(d);
            const Eigen::VectorXd e = o.y.head(d) - H * n.z_s; // observed minus smoothed
            const Eigen::MatrixXd Q = residual_covariance(n, o, model.r);
            DgpsResidual res;
            res.utime = setup.input.dgps[o.dgps].utime;
            res.v_ned_m = -e.head<3>();
            for (int i = 0; i < 3; ++i) {
                res.w[i] = Q(i, i) > 0.0 ? -e[i] / std::sqrt(Q(i, i)) : 0.0;
            }
            res.test_statistic = outlier_statistic(n, o, model.r).value_or(0.0);
            res.rejected = o.rejected;
            r.rejected[o.dgps] = o.rejected ? 1 : 0;
            r.residuals.push_back(res);
            if (!o.rejected) {
                r.omega += o.T;
                r.observations += d;
                sq += e.head<3>().cwiseAbs2();
                ++accepted;
            }
        }
    }
    // The data fix the navigation states and the estimated sensor errors at the start (their
    // priors are wide), and the 9 navigation states after each break.
    int64_t breaks = 0;
    for (const Node &n : nodes) {
        breaks += n.kind == NodeKind::Break ? 1 : 0;
    }
    r.redundancy = r.observations - 9 - std::min(sensor_errors, 12) - 9 * breaks;
    r.residual_rms_ned_m = accepted > 0 ? Eigen::Vector3d((sq / accepted).cwiseSqrt()) : Eigen::Vector3d::Zero();
    if (r.redundancy > 0) {
        const double upper = chi2_quantile(1.0 - config.global_test_alpha / 2.0, static_cast<double>(r.redundancy));
        if (r.omega > upper) {
            r.variance_scale = r.omega / static_cast<double>(r.redundancy);
        }
    }

    r.smoothed.nodes = std::move(nodes);
    r.smoothed.arc_start = std::move(arc_start);
    r.smoothed.estimate = std::move(est);
    r.smoothed.q = q;
    r.smoothed.variance_scale = r.variance_scale;
    return r;
}

void write_smoothed_trajectory(const SmootherSetup &setup, const SmoothedNodes &smoothed, const TrajectorySink &sink) {
    const SmootherSetup final_setup{setup.input,
                                    setup.config,
                                    setup.arcs,
                                    setup.layout,
                                    smoothed.estimate,
                                    setup.output_interval_us,
                                    setup.check_cancel,
                                    setup.threads,
                                    nullptr,
                                    {}};
    // the per-arc writers each start with a fresh slot; an arc's first epoch in the slot of
    // the one before's last is dropped here, as one writer over all arcs would
    const int64_t interval = setup.output_interval_us;
    int64_t last_slot = -1;
    walk_in_waves(
        final_setup, setup.threads,
        [&](int k) {
            return OutputWriter(smoothed.nodes, smoothed.arc_start[static_cast<std::size_t>(k)], smoothed.q, interval,
                                smoothed.variance_scale);
        },
        [&](int, OutputWriter &w, const nav::NavState *) {
            for (const TrajectoryEpoch &e : w.out) {
                const int64_t slot = interval > 0 ? e.state.utime / interval : e.state.utime;
                if (slot != last_slot) {
                    sink(e);
                    last_slot = slot;
                }
            }
            w.out = {};
        });
}

} // namespace geotraj::adjust
