// Accuracy of the least-squares integration on the project's simulator (the engine issue's
// S1-S7); every test prints its figures.
#include "service/adjust/adjustment.hpp"
#include "service/adjust/unknowns.hpp"
#include "service/nav/attitude.hpp"
#include "tests/adjust/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace geotraj;
using test::Flight;
constexpr double kDeg = M_PI / 180.0;

void print_parameters(const adjust::AdjustResult &r, const nav::ImuErrors *truth) {
    for (std::size_t m = 0; m < r.parameters.size(); ++m) {
        const auto &p = r.parameters[m];
        const double t = truth != nullptr && m < 12 ? nav::imu_error_param(*truth, static_cast<int>(m)) : NAN;
        std::printf("  %-14s %+.6e +- %.2e %-6s (true %+.6e, %+.1f std)\n", p.name.c_str(), p.value, p.std,
                    p.unit.c_str(), t, (p.value - t) / p.std);
    }
}

// S1, the paper's formulation: one arc over a 10-minute flight with two turns, bias-only IMU,
// 1 Hz DGPS, initial values off by 2 m, 0.5 m/s, 1 deg roll/pitch, 5 deg heading.
TEST(AdjustAccuracy, S1PaperFormulationOneArc) {
    sim::ImuSimConfig imu = sim::imu_preset("bias-only");
    imu.seed = 11;
    sim::DgpsSimConfig dgps;
    dgps.seed = 12;
    const Flight f = test::simulate_flight(test::survey_plan(600.0, 3), imu, dgps);

    adjust::AdjustInput in = f.input();
    nav::NavState x0 = sim::truth_state(f.traj, 0.0, imu.t0_utime);
    adjust::Vector9d off;
    off << 2.0, -2.0, 2.0, 0.5, -0.5, 0.5, 1.0 * kDeg, -1.0 * kDeg, 5.0 * kDeg;
    in.initial_state = adjust::apply_state_correction(x0, off);

    adjust::AdjustConfig cfg;
    cfg.arc_length_s = 0.0;
    cfg.sensor_errors = nav::ImuErrorSet::BiasScale;
    const adjust::AdjustResult r =
        adjust::run_adjustment(in, cfg, [](const std::string &s) { std::printf("  %s\n", s.c_str()); });
    const test::Accuracy a = test::accuracy(r, f, 10);
    std::printf("S1: %d iterations, converged %d, sigma0 %.3f, %s\n", r.summary.iterations, r.summary.converged,
                r.summary.sigma0, test::describe(a).c_str());
    print_parameters(r, &f.imu.report.errors);

    EXPECT_TRUE(r.summary.converged);
    EXPECT_LE(r.summary.iterations, 10);
    EXPECT_LE(a.pos_rms_m, 0.03);
    EXPECT_LE(a.rpy_rms_deg.x(), 0.002);
    EXPECT_LE(a.rpy_rms_deg.y(), 0.002);
    EXPECT_LE(a.rpy_rms_deg.z(), 0.01);
    for (int m = 0; m < 12; ++m) {
        const double truth = nav::imu_error_param(f.imu.report.errors, m);
        const auto &p = r.parameters[static_cast<std::size_t>(m)];
        const double err = std::abs(p.value - truth);
        EXPECT_LE(err, 3.0 * p.std) << p.name << " " << p.value << " vs " << truth;
    }
}

} // namespace

namespace {

// S2's flight: navigation-grade IMU, one hour, six lines, 1 Hz DGPS 5/8 cm.
sim::ImuSimConfig navigation_imu() {
    sim::ImuSimConfig imu = sim::imu_preset("navigation");
    imu.seed = 21;
    return imu;
}

sim::DgpsSimConfig dgps_1hz(uint64_t seed) {
    sim::DgpsSimConfig d;
    d.seed = seed;
    return d;
}

adjust::AdjustConfig navigation_config() {
    adjust::AdjustConfig cfg; // the defaults are the navigation preset's noise
    cfg.sensor_errors = nav::ImuErrorSet::BiasScale;
    return cfg;
}

struct Solved {
    adjust::AdjustResult result;
    test::Accuracy acc;
};

Solved run(const Flight &f, const adjust::AdjustConfig &cfg, const char *label, adjust::AdjustInput in = {}) {
    if (in.imu.empty()) {
        in = f.input();
    }
    Solved r{adjust::run_adjustment(in, cfg), {}};
    r.acc = test::accuracy(r.result, f, 5);
    std::printf("%s: %.1f s (passes %.1f s, solve %.2f s), %d iterations, converged %d, sigma0 %.3f, %d/%d DGPS "
                "rejected\n  %s\n",
                label, r.result.summary.processing_time_s, r.result.summary.mechanization_time_s,
                r.result.summary.solve_time_s, r.result.summary.iterations, r.result.summary.converged,
                r.result.summary.sigma0, r.result.summary.dgps_rejected, r.result.summary.dgps_epochs,
                test::describe(r.acc).c_str());
    for (const auto &p : r.result.summary.noise) {
        std::printf("  noise %s %.5g +- %.3g %s\n", p.name.c_str(), p.value, p.std, p.unit.c_str());
    }
    const adjust::ContinuitySummary &c = r.result.summary.continuity;
    std::printf("  continuity: largest unexplained position step %.4f mm, position std step %.4f mm\n",
                c.max_position_step_m * 1e3, c.max_position_std_step_m * 1e3);
    std::fflush(stdout);
    if (cfg.smoother) {
        // no seam a point cloud would show: the smoother's trajectory is continuous at arc joins
        EXPECT_LE(c.max_position_step_m, 1e-3) << label;
    }
    return r;
}

// Honest std (the band): RMS(error/std) over all epochs and components in [0.7, 1.4].
void expect_honest(const test::Accuracy &a) {
    EXPECT_GE(a.normalized_rms, 0.7);
    EXPECT_LE(a.normalized_rms, 1.4);
}

void expect_s2_accuracy(const test::Accuracy &a) {
    EXPECT_LE(a.pos_rms_m, 0.03);
    EXPECT_LE(a.vel_rms_mps, 0.005);
    EXPECT_LE(a.rpy_rms_deg.x(), 0.002);
    EXPECT_LE(a.rpy_rms_deg.y(), 0.002);
    EXPECT_LE(a.rpy_rms_deg.z(), 0.005);
    expect_honest(a); // the noise model (estimated) is the simulator's
}

class NavigationFlight : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        flight_ = new Flight(test::simulate_flight(test::survey_plan(3600.0, 6), navigation_imu(), dgps_1hz(22)));
    }
    static void TearDownTestSuite() { delete flight_; }
    static Flight *flight_;
};
Flight *NavigationFlight::flight_ = nullptr;

// S2: arcs, navigation grade, initial values computed by geotraj.
TEST_F(NavigationFlight, S2ArcsNavigationGrade) {
    const Solved r = run(*flight_, navigation_config(), "S2");
    EXPECT_TRUE(r.result.summary.converged);
    expect_s2_accuracy(r.acc);
}

// The seams: the arcs' own mechanizations laid end to end step at every join by the tie
// residual; the smoother's trajectory does not.
TEST_F(NavigationFlight, SmootherRemovesTheSeamsAtArcJoins) {
    adjust::AdjustConfig cfg = navigation_config();
    cfg.smoother = false;
    const adjust::AdjustResult arcs = adjust::run_adjustment(flight_->input(), cfg);
    cfg.smoother = true;
    const adjust::AdjustResult smoothed = adjust::run_adjustment(flight_->input(), cfg);
    const adjust::ContinuitySummary &a = arcs.summary.continuity, &s = smoothed.summary.continuity;
    std::printf("largest unexplained position step: arcs end to end %.3f mm (at %.2f s), smoothed %.4f mm; position "
                "std step %.3f mm vs %.4f mm\n",
                a.max_position_step_m * 1e3,
                static_cast<double>(a.max_position_step_utime - flight_->imu_config.t0_utime) * 1e-6,
                s.max_position_step_m * 1e3, a.max_position_std_step_m * 1e3, s.max_position_std_step_m * 1e3);
    EXPECT_GT(a.max_position_step_m, 2e-3); // the test sees a seam where there is one
    EXPECT_LE(s.max_position_step_m, 1e-3);
    EXPECT_LE(s.max_position_std_step_m, 1e-3);
}

// The arc-length table on S2's data (the least-squares stage alone): arcs of up to a minute
// follow the IMU noise (S2's figures), longer ones cannot (the default arc of 60 s is the
// longest that does).
TEST_F(NavigationFlight, ArcLengthTable) {
    std::printf("arc length | pos RMS m | vel RMS m/s | roll/pitch/yaw RMS deg | RMS(err/std) | time s\n");
    double pos_rms_60 = 0.0;
    for (double arc : {60.0, 30.0, 10.0, 300.0, 0.0}) {
        adjust::AdjustConfig cfg = navigation_config();
        cfg.arc_length_s = arc;
        cfg.max_rejection_rounds = 0;
        // one arc cannot follow the IMU noise over an hour: its poor fit is the point, not a
        // wrong heading to search for
        cfg.heading_search = false;
        cfg.max_iterations = 8;
        cfg.smoother = false; // the table is the least-squares stage's: the arcs' own mechanizations
        const adjust::AdjustResult r = adjust::run_adjustment(flight_->input(), cfg);
        const test::Accuracy a = test::accuracy(r, *flight_, 5);
        std::printf("%10s | %9.4f | %11.5f | %.5f %.5f %.5f | %12.2f | %6.1f\n",
                    arc == 0.0 ? "mission" : std::to_string(static_cast<int>(arc)).c_str(), a.pos_rms_m, a.vel_rms_mps,
                    a.rpy_rms_deg.x(), a.rpy_rms_deg.y(), a.rpy_rms_deg.z(), a.normalized_rms,
                    r.summary.processing_time_s);
        std::fflush(stdout);
        if (arc == 60.0) {
            pos_rms_60 = a.pos_rms_m;
        }
        if (arc > 0.0 && arc <= 60.0) {
            expect_s2_accuracy(a);
        } else {
            EXPECT_GT(a.pos_rms_m, 2.0 * pos_rms_60) << "arc " << arc;
        }
    }
}

// S4: 1 % of the DGPS epochs off by 1-5 m.
TEST_F(NavigationFlight, S4Outliers) {
    sim::DgpsSimConfig d = dgps_1hz(22);
    d.outlier_fraction = 0.01;
    const Flight f{flight_->traj, flight_->imu_config, flight_->imu, {}};
    Flight g = f;
    sim::DgpsSimConfig dd = d;
    dd.imu_rate_hz = flight_->imu_config.rate_hz;
    dd.t0_utime = flight_->imu_config.t0_utime;
    g.dgps = sim::simulate_dgps(g.traj, dd);
    ASSERT_GT(g.dgps.outliers.size(), 20u);
    const Solved r = run(g, navigation_config(), "S4");
    std::vector<char> is_outlier(g.dgps.fixes.size(), 0);
    for (const auto &o : g.dgps.outliers) {
        is_outlier[o.fix_index] = 1;
    }
    int caught = 0, false_alarms = 0;
    for (std::size_t j = 0; j < r.result.residuals.size(); ++j) {
        ASSERT_EQ(r.result.residuals[j].utime, g.dgps.fixes[j].utime);
        if (r.result.residuals[j].rejected) {
            (is_outlier[j] ? caught : false_alarms)++;
        }
    }
    const double good = static_cast<double>(g.dgps.fixes.size() - g.dgps.outliers.size());
    std::printf("S4: %d of %zu outliers rejected, %d of %.0f good epochs rejected (%.2f %%)\n", caught,
                g.dgps.outliers.size(), false_alarms, good, 100.0 * false_alarms / good);
    EXPECT_GE(caught, static_cast<int>(std::ceil(0.95 * static_cast<double>(g.dgps.outliers.size()))));
    EXPECT_LE(false_alarms, 0.005 * good);
    expect_s2_accuracy(r.acc);
}

// S5: a 60 s DGPS outage on a straight line.
TEST_F(NavigationFlight, S5Outage) {
    const auto &segs = flight_->traj.path().segments;
    double t_out = 0.0;
    for (const auto &s : segs) {
        if (s.kind == sim::SegmentKind::Line && s.index == 2) {
            t_out = 0.5 * (s.t0_s + s.t1_s) - 30.0;
        }
    }
    ASSERT_GT(t_out, 0.0);
    Flight g = *flight_;
    sim::DgpsSimConfig d = dgps_1hz(22);
    d.outages.push_back({t_out, t_out + 60.0});
    d.imu_rate_hz = flight_->imu_config.rate_hz;
    d.t0_utime = flight_->imu_config.t0_utime;
    g.dgps = sim::simulate_dgps(g.traj, d);
    const Solved r = run(g, navigation_config(), "S5");
    double worst = 0.0, worst_ratio = 0.0, worst_t = 0.0, sum_ratio2 = 0.0;
    int worst_k = 0, n_ratio = 0;
    Eigen::Vector3d worst_std = Eigen::Vector3d::Zero();
    for (const auto &e : r.result.trajectory) {
        const double t = static_cast<double>(e.state.utime - g.imu_config.t0_utime) * 1e-6;
        if (t < t_out || t > t_out + 60.0) {
            continue;
        }
        const nav::NavState truth = sim::truth_state(g.traj, t, g.imu_config.t0_utime);
        const Eigen::Vector3d dp = adjust::position_difference_ned(e.state.pos, truth.pos);
        worst = std::max(worst, dp.norm());
        for (int k = 0; k < 3; ++k) {
            sum_ratio2 += std::pow(dp[k] / e.std_pos_ned_m[k], 2);
            ++n_ratio;
            if (std::abs(dp[k]) / e.std_pos_ned_m[k] > worst_ratio) {
                worst_ratio = std::abs(dp[k]) / e.std_pos_ned_m[k];
                worst_t = t;
                worst_k = k;
                worst_std = e.std_pos_ned_m;
            }
        }
    }
    const double rms_ratio = std::sqrt(sum_ratio2 / std::max(n_ratio, 1));
    std::printf("S5: outage %.0f-%.0f s: max position error %.3f m, RMS(error/std) %.2f, max |error|/std %.2f (t = "
                "%.2f s, axis %d, std N/E/D %.3f %.3f %.3f m)\n",
                t_out, t_out + 60.0, worst, rms_ratio, worst_ratio, worst_t, worst_k, worst_std.x(), worst_std.y(),
                worst_std.z());
    for (const auto &res : r.result.residuals) {
        if (res.rejected) {
            std::printf("S5: rejected DGPS epoch at %.1f s, T = %.1f\n",
                        static_cast<double>(res.utime - g.imu_config.t0_utime) * 1e-6, res.test_statistic);
        }
    }
    EXPECT_LE(worst, 0.5);
    // one realization of an error correlated over the whole outage: its RMS, and the largest
    // excursion of the 6000 epochs
    EXPECT_LE(rms_ratio, 2.0);
    EXPECT_LE(worst_ratio, 4.0);
}

// S6: initial heading off by 10, 30, 90 and 180 deg converges to the same solution.
TEST_F(NavigationFlight, S6ConvergenceBasin) {
    adjust::AdjustConfig base = navigation_config();
    base.max_rejection_rounds = 0;
    const adjust::AdjustResult ref = adjust::run_adjustment(flight_->input(), base);
    for (double off : {10.0, 30.0, 90.0, 180.0}) {
        adjust::AdjustConfig cfg = base;
        cfg.initial_heading_offset_rad = off * kDeg;
        const adjust::AdjustResult r = adjust::run_adjustment(flight_->input(), cfg);
        ASSERT_EQ(r.trajectory.size(), ref.trajectory.size());
        double dp = 0.0, da = 0.0;
        for (std::size_t i = 0; i < r.trajectory.size(); i += 50) {
            dp = std::max(
                dp, adjust::position_difference_ned(r.trajectory[i].state.pos, ref.trajectory[i].state.pos).norm());
            da = std::max(da, r.trajectory[i].state.q_bn.angularDistance(ref.trajectory[i].state.q_bn) / kDeg);
        }
        std::printf("S6: heading off by %5.1f deg: %d iterations, converged %d; max difference to the reference "
                    "solution %.2e m, %.2e deg\n",
                    off, r.summary.iterations, r.summary.converged, dp, da);
        EXPECT_TRUE(r.summary.converged);
        EXPECT_LE(dp, 1e-3);
        EXPECT_LE(da, 1e-4);
    }
}

// S7: the lever arm estimated after a flight with turns. Its vertical component shows only
// in the turns (bank moves the antenna sideways by l_z sin(roll)), so its std falls with
// the number of turns: 4 cm after 3 turns, 2 cm after 11; this flight has 11 (1 h, 12 lines).
TEST(AdjustAccuracy, S7LeverArm) {
    const Eigen::Vector3d lever(0.45, -0.30, -1.25);
    sim::DgpsSimConfig d = dgps_1hz(72);
    d.lever_arm_b_m = lever;
    const Flight f = test::simulate_flight(test::survey_plan(3600.0, 12), navigation_imu(), d);
    adjust::AdjustConfig cfg = navigation_config();
    cfg.estimate_lever_arm = true;
    cfg.arc_length_s = 30.0;
    const Solved r = run(f, cfg, "S7");
    const Eigen::Vector3d est = r.result.lever_arm_m;
    const auto &p = r.result.parameters;
    std::printf("S7: lever arm %.4f %.4f %.4f m +- %.4f %.4f %.4f (true %.4f %.4f %.4f), error %.4f m\n", est.x(),
                est.y(), est.z(), p[p.size() - 3].std, p[p.size() - 2].std, p[p.size() - 1].std, lever.x(), lever.y(),
                lever.z(), (est - lever).norm());
    for (int i = 0; i < 3; ++i) {
        EXPECT_LE(std::abs(est[i] - lever[i]), 0.02) << "axis " << i;
    }
}

// S3: tactical MEMS IMU, 30 minutes, six lines. Its heading is observed only in the turns;
// on a straight line the z-gyro bias wanders (25 deg/h over a 1 h correlation time) unseen,
// so the heading error grows with the line length: 0.19-0.20 deg RMS with four 7-minute
// lines (at the target, and as the reported std say), 0.08 deg with six 4-minute lines.
TEST(AdjustAccuracy, S3TacticalMems) {
    sim::ImuSimConfig imu = sim::imu_preset("tactical-mems");
    imu.seed = 31;
    const Flight f = test::simulate_flight(test::survey_plan(1800.0, 6), imu, dgps_1hz(32));
    adjust::AdjustConfig cfg;
    cfg.sensor_errors = nav::ImuErrorSet::BiasScale;
    adjust::apply_setting(cfg, "arw_deg_per_sqrt_h", "0.1");
    adjust::apply_setting(cfg, "vrw_mps_per_sqrt_h", "0.1");
    adjust::apply_setting(cfg, "gyro_bias_instability_deg_per_h", "25");
    adjust::apply_setting(cfg, "accel_bias_instability_mgal", "200");
    adjust::apply_setting(cfg, "bias_correlation_time_s", "3600");
    const Solved r = run(f, cfg, "S3");
    EXPECT_TRUE(r.result.summary.converged);
    EXPECT_LE(r.acc.pos_rms_m, 0.10);
    EXPECT_LE(r.acc.rpy_rms_deg.x(), 0.03);
    EXPECT_LE(r.acc.rpy_rms_deg.y(), 0.03);
    EXPECT_LE(r.acc.rpy_rms_deg.z(), 0.2);
    expect_honest(r.acc);
    // From a start 180 deg off the same: its first solution's poor fit is the heading's, which a
    // noise model with the IMU's noise looser than it is would also explain (the noise model is
    // tested after the heading search).
    cfg.initial_heading_offset_rad = M_PI;
    const Solved turned = run(f, cfg, "S3, the start 180 deg off");
    EXPECT_TRUE(turned.result.summary.converged);
    EXPECT_LE(turned.acc.rpy_rms_deg.z(), 0.2);
    EXPECT_LE(turned.acc.rpy_rms_deg.x(), 0.03);
    EXPECT_NEAR(turned.acc.rpy_rms_deg.z(), r.acc.rpy_rms_deg.z(), 0.01);
    expect_honest(turned.acc);
}

} // namespace

namespace {

// S8: DGPS errors correlated in time (a Gauss-Markov wander of 3/3/5 cm over 120 s on top of
// 1/1/2 cm white noise, at 2 Hz), as carrier-phase positions are. Taken as white, the fixes
// seem independent and the trajectory's std shrink with their number far below the wander;
// with the correlated part in the noise model (estimated, the default) the std are honest.
TEST(AdjustAccuracy, S8TimeCorrelatedDgpsErrors) {
    sim::DgpsSimConfig d = dgps_1hz(82);
    d.rate_hz = 2.0;
    d.noise_std_ned_m = {0.01, 0.01, 0.02};
    d.gm_sigma_ned_m = {0.03, 0.03, 0.05};
    d.gm_tau_s = {120.0, 120.0, 120.0};
    sim::ImuSimConfig imu = navigation_imu();
    imu.seed = 81;
    const Flight f = test::simulate_flight(test::survey_plan(1200.0, 3), imu, d);

    adjust::AdjustConfig white = navigation_config();
    white.noise_model = adjust::NoiseModelMode::Fixed;
    white.dgps_correlated_std_m.setZero();
    const Solved w = run(f, white, "S8 as white");
    const Solved r = run(f, navigation_config(), "S8");
    std::printf("S8: RMS(error/std) %.2f with the DGPS errors taken as white, %.2f with the correlated part "
                "estimated\n",
                w.acc.normalized_rms, r.acc.normalized_rms);
    EXPECT_GT(w.acc.normalized_rms, 1.4); // the test sees the dishonest std where they are
    EXPECT_TRUE(r.result.summary.converged);
    expect_honest(r.acc);
    EXPECT_GE(r.result.summary.sigma0, 0.9);
    EXPECT_LE(r.result.summary.sigma0, 1.1);
    EXPECT_LE(r.result.summary.dgps_rejected, 0.005 * r.result.summary.dgps_epochs);
    // The noise model found: the walk 2 sigma^2 / tau of the simulated wander, shown as the std
    // at the engine's correlation time, 0.03 sqrt(60 / 120) m horizontally; the fixes' std
    // (white and correlated parts combined, sqrt(0.01^2 + 0.03^2)) scaled to their white part.
    double correlated_h = 0.0, white_h = 0.0;
    for (const auto &p : r.result.summary.noise) {
        correlated_h = p.name == "dgps_correlated_std_horizontal" ? p.value : correlated_h;
        white_h = p.name == "dgps_std_factor_horizontal" ? p.value : white_h;
    }
    EXPECT_NEAR(correlated_h, 0.03 * std::sqrt(60.0 / 120.0), 0.2 * 0.0212);
    EXPECT_NEAR(white_h, 0.01 / std::hypot(0.01, 0.03), 0.05 * 0.316);
    // the wander itself cannot be told from the trajectory: the error is that of the fixes'
    // correlated part, sqrt(2 * 0.03^2 + 0.05^2) = 0.066 m in 3D, and not more
    EXPECT_LE(r.acc.pos_rms_m, 0.066 * 1.3);
}

// S9: a short flight (10 min, the demo's) with white DGPS errors. Its few correlation times let
// a free DGPS error walk fit the noise (a 3.7 cm vertical walk was found, and the height came out
// 1.6 times worse than with the true model): the walks must be held at their settings unless
// the likelihood shows them (Akaike's rule), and the trajectory be as good as with the true
// noise model given.
TEST(AdjustAccuracy, S9ShortFlightWhiteDgps) {
    sim::ImuSimConfig imu = navigation_imu();
    imu.seed = 7;
    const Flight f = test::simulate_flight(test::survey_plan(600.0, 3), imu, dgps_1hz(8));
    adjust::AdjustConfig truth = navigation_config(); // the simulator's noise, white DGPS errors
    truth.noise_model = adjust::NoiseModelMode::Fixed;
    truth.dgps_correlated_std_m.setZero();
    const Solved t = run(f, truth, "S9 with the true noise model");
    const Solved r = run(f, navigation_config(), "S9");
    std::printf("S9: estimated/true noise model: down %.2f, 3D %.2f\n",
                r.acc.pos_rms_ned_m.z() / t.acc.pos_rms_ned_m.z(), r.acc.pos_rms_m / t.acc.pos_rms_m);
    EXPECT_LE(r.acc.pos_rms_ned_m.z(), 1.15 * t.acc.pos_rms_ned_m.z());
    EXPECT_LE(r.acc.pos_rms_m, 1.1 * t.acc.pos_rms_m);
    expect_honest(r.acc);
    EXPECT_NE(r.result.summary.message.find("vertical time-correlated DGPS error is held at its setting"),
              std::string::npos)
        << r.result.summary.message;
}

} // namespace

namespace {

// S10: a ground start with gyros that cannot gyrocompass. A tactical MEMS IMU (25 deg/h of
// gyro bias, more than the earth rate's horizontal 9.9 deg/h at this latitude) stands still
// for two minutes, then accelerates onto the lines. The alignment must see that the rate at
// rest is not the earth rate and take the heading of the first motion (DGPS track); the
// settings are the defaults, the grade told (imu_grade), so the noise is the estimate's.
TEST(AdjustAccuracy, S10GroundStartHeadingFromTheFirstMotion) {
    sim::ImuSimConfig imu = sim::imu_preset("tactical-mems");
    imu.seed = 101;
    imu.record_gm_history = true;
    sim::FlightPlan plan = test::survey_plan(900.0, 3);
    plan.static_s = 120.0;
    const Flight f = test::simulate_flight(plan, imu, dgps_1hz(102));
    adjust::AdjustConfig cfg;
    adjust::apply_setting(cfg, "imu_grade", "tactical");
    const Solved r = run(f, cfg, "S10");
    const adjust::AdjustSummary &s = r.result.summary;
    std::printf("S10: alignment '%s', %zu static period(s), heading rms %.4f deg\n", s.alignment_method.c_str(),
                s.static_periods.size(), r.acc.rpy_rms_deg.z());
    EXPECT_NE(s.alignment_method.find("first motion"), std::string::npos) << s.alignment_method;
    ASSERT_EQ(s.static_periods.size(), 1U);
    // The gyro biases start from what the rest shows: the true mean bias over the static period,
    // but for the horizontal earth rate (at most w_ie cos lat) and the mean's noise (0.6 deg/h).
    ASSERT_TRUE(s.gyro_bias_at_rest_radps.has_value());
    Eigen::Vector3d truth = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t k = 0; k < f.imu.samples.size() && f.imu.samples[k].utime <= s.static_periods[0].end_utime; ++k) {
        truth += f.imu.report.errors.gyro_bias_radps + f.imu.report.gyro_gm_radps[k];
        ++n;
    }
    truth /= n;
    const Eigen::Vector3d diff_degph = (*s.gyro_bias_at_rest_radps - truth) / kDeg * 3600.0;
    const double earth_h_degph = 15.041 * std::cos(plan.lat0_rad);
    std::printf("S10: gyro bias at rest minus the true mean bias %.2f %.2f %.2f deg/h (horizontal earth rate %.1f)\n",
                diff_degph.x(), diff_degph.y(), diff_degph.z(), earth_h_degph);
    EXPECT_LE(diff_degph.head<2>().norm(), earth_h_degph + 2.0);
    EXPECT_LE(std::abs(diff_degph.z()), 2.0);
    // At rest the heading shows in no observation but the zero angular-rate updates, which fix
    // the z-gyro bias (without them: 0.09 deg RMS over the static period)
    double sum_sq = 0.0;
    int epochs = 0;
    for (const adjust::TrajectoryEpoch &e : r.result.trajectory) {
        const double t = static_cast<double>(e.state.utime - f.imu_config.t0_utime) * 1e-6;
        if (t > plan.static_s) {
            break;
        }
        const nav::NavState x = sim::truth_state(f.traj, t, f.imu_config.t0_utime);
        const double d = nav::wrap_pi(nav::quat_to_euler(e.state.q_bn).yaw_rad - nav::quat_to_euler(x.q_bn).yaw_rad);
        sum_sq += d * d;
        ++epochs;
    }
    const double static_yaw_rms_deg = std::sqrt(sum_sq / epochs) / kDeg;
    std::printf("S10: heading RMS over the static period %.4f deg\n", static_yaw_rms_deg);
    EXPECT_LE(static_yaw_rms_deg, 0.03);
    EXPECT_TRUE(s.converged);
    EXPECT_LE(s.dgps_rejected, 0.005 * s.dgps_epochs);
    EXPECT_LE(r.acc.pos_rms_m, 0.035);
    EXPECT_LE(r.acc.rpy_rms_deg.z(), 0.1);
    expect_honest(r.acc);
}

// A noiseless IMU at rest: the rates have no scatter at all (as quantized rates can), and the
// zero angular-rate updates take the variance of white rate noise at the settings' ARW instead
// of none (a zero variance would make the innovation covariance singular).
TEST(AdjustAccuracy, NoiselessRestGivesUsableZeroRateUpdates) {
    sim::ImuSimConfig imu = sim::imu_preset("perfect");
    imu.seed = 3;
    sim::FlightPlan plan = test::survey_plan(600.0, 3);
    plan.static_s = 60.0;
    const Flight f = test::simulate_flight(plan, imu, dgps_1hz(4));
    const Solved r = run(f, navigation_config(), "noiseless rest");
    EXPECT_TRUE(r.result.summary.converged);
    EXPECT_GT(r.result.summary.zupt_used, 50);
    EXPECT_EQ(r.result.summary.zupt_rejected, 0);
    EXPECT_LE(r.acc.pos_rms_m, 0.012);
}

// S11: DGPS fixes between IMU samples, with velocities. A receiver's clock is not the IMU's:
// here every fix lies half an IMU interval (2.5 ms at 200 Hz) after a sample, at 2 Hz with
// NED velocities. Taken at the nearest sample, a fix at 70 m/s would be 17.5 cm off along
// track; the engine interpolates the mechanization to the fix's time (arc_pass.cpp,
// smoother.cpp), so the solution must be as good as S2's and its std honest.
TEST(AdjustAccuracy, S11DgpsBetweenImuSamplesWithVelocities) {
    sim::DgpsSimConfig d = dgps_1hz(112);
    d.rate_hz = 2.0;
    d.offset_us = 2500;
    d.with_velocity = true;
    sim::ImuSimConfig imu = navigation_imu();
    imu.seed = 111;
    const Flight f = test::simulate_flight(test::survey_plan(1200.0, 4), imu, d);
    for (const nav::DgpsFix &fix : f.dgps.fixes) {
        ASSERT_NE((fix.utime - imu.t0_utime) % 5000, 0) << "a fix on the IMU grid";
    }
    const Solved r = run(f, navigation_config(), "S11");
    EXPECT_TRUE(r.result.summary.converged);
    EXPECT_LE(r.result.summary.dgps_rejected, 0.005 * r.result.summary.dgps_epochs);
    expect_s2_accuracy(r.acc);
    EXPECT_LE(r.acc.pos_rms_m, 0.016); // it reaches 0.014 m
}

// S12: a climb and a descent of 500 m (7.8 m/s at their steepest, the pitch following the
// flight-path angle): the height channel, gravity's change with height and the transport rate
// with a vertical velocity are exercised, which constant-height flights leave untouched.
TEST(AdjustAccuracy, S12ClimbAndDescent) {
    sim::FlightPlan plan = test::survey_plan(1200.0, 4);
    plan.height_changes = {{60.0, 120.0, 500.0}, {680.0, 120.0, -500.0}};
    sim::ImuSimConfig imu = navigation_imu();
    imu.seed = 131;
    const Flight f = test::simulate_flight(plan, imu, dgps_1hz(132));
    const Solved r = run(f, navigation_config(), "S12");
    EXPECT_TRUE(r.result.summary.converged);
    EXPECT_LE(r.result.summary.dgps_rejected, 0.005 * r.result.summary.dgps_epochs);
    expect_s2_accuracy(r.acc);
}

// S13: the g-sensitive gyro drift (paper eq. 17) in the data, 20 deg/h/g on the linear terms, with
// the full error set estimated. A survey flight's specific force is nearly constant (g on the
// z axis, 10 % more in the turns), so most terms stay at their prior: the test is that the
// engine, given terms it can barely see, stays converged, accurate and honest, and that the
// estimates agree with the truth as their std say (RMS of the normalized errors).
TEST(AdjustAccuracy, S13GSensitiveGyroDrift) {
    sim::ImuSimConfig imu = sim::imu_preset("tactical-mems");
    imu.seed = 121;
    const double g_sens = 20.0 * kDeg / 3600.0 / sim::kStandardGravity; // 20 deg/h/g in rad/s per m/s^2
    nav::ImuErrors e;
    e.accel_bias_mps2 = {1.2e-3, -0.8e-3, 1.5e-3};
    e.gyro_bias_radps = Eigen::Vector3d(20.0, -15.0, 10.0) * kDeg / 3600.0;
    e.accel_scale = {500e-6, -300e-6, 700e-6};
    e.gyro_scale = {-400e-6, 600e-6, 300e-6};
    e.gyro_g_sens.leftCols<3>() << 1.0, -1.0, 0.5, 0.7, 1.0, -1.0, -0.5, 0.8, 1.0;
    e.gyro_g_sens.leftCols<3>() *= g_sens;
    imu.errors = e;
    const Flight f = test::simulate_flight(test::survey_plan(900.0, 4), imu, dgps_1hz(122));
    adjust::AdjustConfig cfg;
    adjust::apply_setting(cfg, "imu_grade", "tactical");
    cfg.sensor_errors = nav::ImuErrorSet::Full;
    const Solved r = run(f, cfg, "S13");
    double sum_sq = 0.0;
    for (int m = 12; m < 30; ++m) {
        const auto &p = r.result.parameters[static_cast<std::size_t>(m)];
        sum_sq += std::pow((p.value - nav::imu_error_param(e, m)) / p.std, 2);
    }
    const double normalized = std::sqrt(sum_sq / 18.0);
    std::printf("S13: g-sensitive terms, RMS of (estimate - truth) / std %.2f\n", normalized);
    EXPECT_TRUE(r.result.summary.converged);
    EXPECT_LE(normalized, 1.5);
    EXPECT_LE(r.acc.pos_rms_m, 0.03);
    EXPECT_LE(r.acc.rpy_rms_deg.z(), 0.07);
    expect_honest(r.acc);
}

} // namespace
