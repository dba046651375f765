// The flight simulator: the reference trajectory is exact (its derivatives agree with
// numerical differentiation, the pattern has the planned geometry and duration), the IMU
// increments are the converged integrals of the truth with the error model applied as
// configured, the DGPS fixes have the configured noise, gaps, outliers and lever arm, and
// everything is reproducible from the seed.
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/lever_arm.hpp"
#include "service/nav/time.hpp"
#include "service/sim/dgps_simulator.hpp"
#include "service/sim/flight_path.hpp"
#include "service/sim/flight_plan.hpp"
#include "service/sim/imu_simulator.hpp"
#include "service/sim/quadrature.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace geotraj::nav;
using namespace geotraj::sim;
constexpr double kPi = std::numbers::pi;

// A plan with a static period, the acceleration run, and turns of both kinds of the given spacing.
FlightPlan full_plan(double spacing_m) {
    FlightPlan p;
    p.static_s = 30.0;
    p.line_spacing_m = spacing_m;
    p.lines = 3;
    return p;
}

// full_plan with a climb of 300 m on the first line and a descent of 200 m through the first turn.
FlightPlan climbing_plan() {
    FlightPlan p = full_plan(3000.0);
    p.height_changes = {{100.0, 60.0, 300.0}, {240.0, 60.0, -200.0}};
    return p;
}

// A plan at rest for its whole duration.
FlightPlan static_plan(double duration_s, double heading_rad) {
    FlightPlan p;
    p.static_s = duration_s + 100.0;
    p.duration_s = duration_s;
    p.heading0_rad = heading_rad;
    return p;
}

// Random instants inside the flight, at least `margin` from its ends.
std::vector<double> random_times(const ReferenceTrajectory &tr, int n, double margin) {
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> u(margin, tr.end_s() - margin);
    std::vector<double> t(n);
    for (double &x : t) {
        x = u(gen);
    }
    return t;
}

// Metres N, E, D from geodetic a to geodetic b (small differences; Groves eq. 2.119).
Eigen::Vector3d ned_diff_m(const Geodetic &a, const Geodetic &b) {
    const Radii r = radii(a.lat_rad);
    return {(b.lat_rad - a.lat_rad) * (r.M_m + a.h_m), (b.lon_rad - a.lon_rad) * (r.N_m + a.h_m) * std::cos(a.lat_rad),
            -(b.h_m - a.h_m)};
}

double sample_std(const std::vector<double> &v) {
    double mean = 0.0;
    for (double x : v) {
        mean += x;
    }
    mean /= static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) {
        ss += (x - mean) * (x - mean);
    }
    return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

bool same_bits(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }

bool same_samples(const std::vector<ImuSample> &a, const std::vector<ImuSample> &b) {
    if (a.size() != b.size()) {
        return false;
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a[k].utime != b[k].utime || !same_bits(a[k].dt_s, b[k].dt_s)) {
            return false;
        }
        for (int i = 0; i < 3; ++i) {
            if (!same_bits(a[k].dtheta_b[i], b[k].dtheta_b[i]) || !same_bits(a[k].dvel_b[i], b[k].dvel_b[i])) {
                return false;
            }
        }
    }
    return true;
}

// ---- quadrature ------------------------------------------------------------------------

TEST(Quadrature, GaussLegendreIsExactForDegree2nMinus1) {
    for (int n : {1, 2, 4, 8, 16}) {
        const GaussLegendre rule = gauss_legendre(n);
        double wsum = 0.0;
        for (double w : rule.weights) {
            wsum += w;
        }
        EXPECT_NEAR(wsum, 2.0, 1e-14) << n;
        // integral of x^(2n-2) + x^(2n-1) over [0, 1] = 1/(2n-1) + 1/(2n)
        const int d = 2 * n - 1;
        const double got = integrate(rule, 0.0, 1.0, [d](double x) { return std::pow(x, d - 1) + std::pow(x, d); });
        EXPECT_NEAR(got, 1.0 / d + 1.0 / (d + 1), 1e-15) << n;
    }
    EXPECT_THROW(gauss_legendre(0), std::invalid_argument);
}

// ---- the flight pattern ----------------------------------------------------------------

TEST(FlightPattern, DefaultsAndTurnModes) {
    const FlightPlan def;
    const double R_max = kStandardGravity * std::tan(def.max_bank_rad) / def.speed_mps;
    const double d_min = min_line_spacing_m(def);
    std::printf("defaults: V %.1f m/s, bank %.1f deg -> turn rate %.5f rad/s, radius %.1f m, minimum spacing %.3f m\n",
                def.speed_mps, def.max_bank_rad / kDegToRad, R_max, def.speed_mps / R_max, d_min);
    EXPECT_GT(d_min, 2.0 * def.speed_mps / R_max); // the ramps widen the turn
    EXPECT_LT(d_min, 2.0 * def.speed_mps / R_max + 20.0);

    for (double spacing : {d_min, 3000.0, 5000.0}) {
        FlightPlan p = def;
        p.line_spacing_m = spacing;
        const FlightPath path = build_flight_path(p);
        const double T_r = p.roll_ramp_s, V = p.speed_mps, R = path.turn_rate_radps;
        // One turn: ramp-in, arc, ramp-out turning pi in all (or two such pi/2 turns and the crossover).
        const double turn_s =
            path.crossover_m > 0.0 ? 2.0 * (0.5 * kPi / R + T_r) + path.crossover_m / V : kPi / R + T_r;
        const double expected = p.lines * p.line_length_m / V + (p.lines - 1) * turn_s;
        std::printf("spacing %8.3f m: %s, bank %.3f deg, crossover %.3f m, pattern %.3f s\n", spacing,
                    path.crossover_m > 0.0 ? "two 90 deg turns + crossover" : "180 deg turn",
                    std::atan(V * R / kStandardGravity) / kDegToRad, path.crossover_m, path.end_s);
        EXPECT_NEAR(path.end_s, expected, 1e-9);
        EXPECT_LE(R, R_max * (1.0 + 1e-15));
    }
    // 5000 m needs a crossover at full bank, 3000 m a shallower 180 deg turn.
    FlightPlan wide = def;
    wide.line_spacing_m = 5000.0;
    EXPECT_GT(build_flight_path(wide).crossover_m, 1000.0);
    EXPECT_EQ(build_flight_path(def).crossover_m, 0.0);
}

TEST(FlightPattern, TooNarrowSpacingThrowsWithTheMinimum) {
    FlightPlan p;
    p.line_spacing_m = 2000.0;
    try {
        build_flight_path(p);
        FAIL() << "no exception";
    } catch (const std::invalid_argument &e) {
        const std::string msg = e.what();
        std::printf("message: %s\n", msg.c_str());
        EXPECT_NE(msg.find("minimum 2749.8 m"), std::string::npos) << msg;
        EXPECT_NE(msg.find("70.0 m/s"), std::string::npos) << msg;
        EXPECT_NE(msg.find("20.0 deg"), std::string::npos) << msg;
    }
    FlightPlan bad;
    bad.lines = 0;
    EXPECT_THROW(ReferenceTrajectory{bad}, std::invalid_argument);
    bad = FlightPlan{};
    bad.speed_mps = -1.0;
    EXPECT_THROW(ReferenceTrajectory{bad}, std::invalid_argument);
}

// Each turn changes the heading by exactly 180 deg, alternating right/left; the lines are
// parallel, spaced as requested and cover the same along-track interval; the bank limit holds.
TEST(FlightPattern, LinesAreParallelSpacedAndTurnsAre180Deg) {
    for (double spacing : {3000.0, 5000.0}) {
        for (bool right : {true, false}) {
            FlightPlan p = full_plan(spacing);
            p.heading0_rad = 0.6;
            p.lines = 4;
            p.first_turn_right = right;
            const ReferenceTrajectory tr(p);
            const Eigen::Vector2d along(std::cos(p.heading0_rad), std::sin(p.heading0_rad));
            const Eigen::Vector2d cross(-along.y(), along.x()); // to the right of the first line
            double max_spacing_err = 0.0, max_along_err = 0.0, max_heading_err = 0.0;
            double line0_begin = 0.0, line0_end = 0.0;
            for (const FlightSegment &s : tr.path().segments) {
                if (s.kind != SegmentKind::Line) {
                    continue;
                }
                const TrueState a = tr.at(s.t0_s), b = tr.at(s.t1_s);
                const double side = right ? 1.0 : -1.0;
                // parallel: the heading is the first line's, or opposite
                max_heading_err = std::max(
                    max_heading_err, std::abs(wrap_pi(a.heading_rad - p.heading0_rad - side * kPi * (s.index % 2))));
                EXPECT_NEAR(b.heading_rad, a.heading_rad, 1e-15);
                for (const TrueState *x : {&a, &b}) {
                    max_spacing_err =
                        std::max(max_spacing_err, std::abs(x->ne_m.dot(cross) - side * spacing * s.index));
                }
                const double a_along = a.ne_m.dot(along), b_along = b.ne_m.dot(along);
                if (s.index == 0) {
                    line0_begin = a_along;
                    line0_end = b_along;
                } else if (s.index + 1 < p.lines) {
                    max_along_err = std::max(max_along_err, std::abs(std::min(a_along, b_along) - line0_begin));
                    max_along_err = std::max(max_along_err, std::abs(std::max(a_along, b_along) - line0_end));
                }
            }
            // heading change over each turn: the closed-form heading at the end of the turn's
            // last segment minus the line's heading
            const auto &segs = tr.path().segments;
            int turn = 0;
            for (auto it = segs.begin(); it != segs.end(); ++it) {
                const auto next = std::find_if(it + 1, segs.end(),
                                               [](const FlightSegment &x) { return x.kind == SegmentKind::Line; });
                if (it->kind != SegmentKind::Line || next == segs.end()) {
                    continue;
                }
                const double dpsi = planar_state(*(next - 1), next->t0_s).psi_rad - it->psi0_rad;
                const double expect = ((turn % 2 == 0) == right ? 1.0 : -1.0) * kPi;
                EXPECT_NEAR(dpsi, expect, 1e-13) << "turn " << turn;
                ++turn;
            }
            EXPECT_EQ(turn, p.lines - 1);
            double max_roll = 0.0;
            const auto n_steps = static_cast<int>(tr.end_s() / 0.05);
            for (int i = 0; i <= n_steps; ++i) {
                max_roll = std::max(max_roll, std::abs(tr.at(0.05 * i).euler.roll_rad));
            }
            std::printf("spacing %.0f m, first turn %s: spacing error %.2e m, along-track error %.2e m, heading %.1e "
                        "rad, max |roll| %.4f deg, %.1f s\n",
                        spacing, right ? "right" : "left", max_spacing_err, max_along_err, max_heading_err,
                        max_roll / kDegToRad, tr.end_s());
            EXPECT_LT(max_spacing_err, 1e-6);
            EXPECT_LT(max_along_err, 1e-6);
            EXPECT_LT(max_heading_err, 1e-14);
            EXPECT_LE(max_roll, p.max_bank_rad + 1e-15);
        }
    }
}

// The path is continuous with a continuous turn rate: each segment ends where, at the heading,
// speed and turn rate at which, the next one starts.
TEST(FlightPattern, SegmentsJoinSmoothly) {
    for (double spacing : {3000.0, 5000.0}) {
        const ReferenceTrajectory tr(full_plan(spacing));
        const auto &segs = tr.path().segments;
        double e_pos = 0.0, e_psi = 0.0, e_rate = 0.0, e_speed = 0.0, e_acc = 0.0;
        for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
            const PlanarState a = planar_state(segs[i], segs[i + 1].t0_s),
                              b = planar_state(segs[i + 1], segs[i + 1].t0_s);
            e_pos = std::max(e_pos, (a.ne_m - b.ne_m).norm());
            e_psi = std::max(e_psi, std::abs(a.psi_rad - b.psi_rad));
            e_rate = std::max(e_rate, std::abs(a.psi_rate_radps - b.psi_rate_radps));
            e_acc = std::max(e_acc, std::abs(a.psi_acc_radps2 - b.psi_acc_radps2));
            e_speed = std::max(
                {e_speed, std::abs(a.speed_mps - b.speed_mps), std::abs(a.speed_rate_mps2 - b.speed_rate_mps2)});
        }
        std::printf("spacing %.0f m, %zu segments: jumps at the joins: position %.1e m, heading %.1e rad, turn rate "
                    "%.1e rad/s, turn acceleration %.1e rad/s^2, speed %.1e\n",
                    spacing, segs.size(), e_pos, e_psi, e_rate, e_acc, e_speed);
        EXPECT_LT(e_pos, 1e-9);
        EXPECT_LT(e_psi, 1e-14);
        EXPECT_LT(e_rate, 1e-16);
        EXPECT_LT(e_acc, 1e-16);
        EXPECT_LT(e_speed, 1e-13);
    }
}

TEST(FlightPattern, DurationExtendsOrShortensTheFlight) {
    FlightPlan p = full_plan(3000.0);
    const double pattern_s = ReferenceTrajectory(p).end_s();
    const double V = p.speed_mps;
    EXPECT_NEAR(pattern_s, p.static_s + p.accel_s + ReferenceTrajectory(FlightPlan{}).end_s(), 1e-9);

    p.duration_s = pattern_s + 100.0;
    const ReferenceTrajectory longer(p);
    EXPECT_EQ(longer.end_s(), p.duration_s);
    const TrueState a = longer.at(pattern_s), b = longer.at(longer.end_s());
    EXPECT_NEAR((b.ne_m - a.ne_m).norm(), 100.0 * V, 1e-6); // the last line, 100 s longer
    EXPECT_EQ(longer.path().segments.back().kind, SegmentKind::Line);

    p.duration_s = 200.0; // ends inside the first turn
    const ReferenceTrajectory shorter(p);
    EXPECT_EQ(shorter.end_s(), 200.0);
    EXPECT_NO_THROW(shorter.at(200.0));
    EXPECT_THROW(shorter.at(200.1), std::out_of_range);
    EXPECT_THROW(shorter.at(-0.1), std::out_of_range);
    // the part flown is the same as in the full pattern
    const TrueState x = shorter.at(190.0), y = ReferenceTrajectory(full_plan(3000.0)).at(190.0);
    EXPECT_EQ(x.ne_m, y.ne_m);
}

// ---- the reference trajectory is exact -------------------------------------------------

TEST(ReferenceTrajectory, DerivativesMatchNumericalDifferentiation) {
    for (const FlightPlan &plan : {full_plan(3000.0), full_plan(5000.0), climbing_plan()}) {
        const double spacing = plan.line_spacing_m;
        const ReferenceTrajectory tr(plan);
        const double h = 1e-3;
        double e_vel = 0.0, e_acc = 0.0, e_euler = 0.0, e_wnb = 0.0, e_rates = 0.0, e_force = 0.0;
        for (double t : random_times(tr, 3000, 2 * h)) {
            const TrueState s = tr.at(t), m = tr.at(t - h), p = tr.at(t + h);
            // velocity from position (central difference, position as metres at t)
            const Eigen::Vector3d v_num = (ned_diff_m(s.pos, p.pos) - ned_diff_m(s.pos, m.pos)) / (2 * h);
            e_vel = std::max(e_vel, (v_num - s.vel_n).cwiseAbs().maxCoeff());
            e_acc = std::max(e_acc, ((p.vel_n - m.vel_n) / (2 * h) - s.accel_n).cwiseAbs().maxCoeff());
            const Eigen::Vector3d euler_num(p.euler.roll_rad - m.euler.roll_rad, p.euler.pitch_rad - m.euler.pitch_rad,
                                            wrap_pi(p.euler.yaw_rad - m.euler.yaw_rad));
            e_euler = std::max(e_euler, (euler_num / (2 * h) - s.euler_rate_radps).cwiseAbs().maxCoeff());
            // w_nb^b from the attitude: C_bn(t-h)^T C_bn(t+h) = exp([w_nb^b x] 2h) + O(h^3)
            const Eigen::Vector3d rot = quat_to_rotvec(m.q_bn.conjugate() * p.q_bn);
            e_wnb = std::max(e_wnb, (rot / (2 * h) - s.w_nb_b).cwiseAbs().maxCoeff());
            // w_ib^b - w_nb^b = C_nb (w_ie^n + w_en^n) with earth.hpp's earth and transport rates
            const Eigen::Matrix3d C_nb = s.C_bn.transpose();
            const Eigen::Vector3d w_in_n =
                earth_rate_n(s.pos.lat_rad) + transport_rate_n(s.pos.lat_rad, s.pos.h_m, s.vel_n);
            e_rates = std::max(e_rates, (s.w_ib_b - s.w_nb_b - C_nb * w_in_n).cwiseAbs().maxCoeff());
            // the velocity equation: C_bn f^b = vdot + (2 w_ie + w_en) x v - g  (Groves eq. 5.54)
            const Eigen::Vector3d w_ie = earth_rate_n(s.pos.lat_rad);
            const Eigen::Vector3d w_en = transport_rate_n(s.pos.lat_rad, s.pos.h_m, s.vel_n);
            const Eigen::Vector3d g(0.0, 0.0, normal_gravity(s.pos.lat_rad, s.pos.h_m));
            e_force = std::max(e_force, (s.C_bn * s.f_b - (s.accel_n + (2.0 * w_ie + w_en).cross(s.vel_n) - g)).norm());
            // the quaternion is the DCM
            EXPECT_LT((s.q_bn.toRotationMatrix() - s.C_bn).cwiseAbs().maxCoeff(), 2e-15);
        }
        std::printf("spacing %.0f m, %zu height changes, 3000 instants, h = %g s: |v - dpos/dt| %.2e m/s, |a - dv/dt| "
                    "%.2e m/s^2, |euler rate - d/dt| %.2e rad/s, |w_nb - dq/dt| %.2e rad/s, w_in %.1e, f %.1e\n",
                    spacing, plan.height_changes.size(), h, e_vel, e_acc, e_euler, e_wnb, e_rates, e_force);
        EXPECT_LT(e_vel, 1e-6);
        EXPECT_LT(e_acc, 1e-6);
        EXPECT_LT(e_euler, 1e-8);
        EXPECT_LT(e_wnb, 1e-8);
        EXPECT_LT(e_rates, 1e-16);
        EXPECT_LT(e_force, 1e-13);
    }
}

// The height changes: the heights between and after them, the climb rate's peak (15/8 dh / T
// at mid-change) and the pitch of the flight-path angle there.
TEST(ReferenceTrajectory, ClimbsAndDescentsFollowTheSmoothstep) {
    const FlightPlan p = climbing_plan();
    const ReferenceTrajectory tr(p);
    EXPECT_EQ(tr.at(99.0).pos.h_m, p.h0_m);
    EXPECT_NEAR(tr.at(200.0).pos.h_m, p.h0_m + 300.0, 1e-9);
    EXPECT_NEAR(tr.at(400.0).pos.h_m, p.h0_m + 100.0, 1e-9);
    const TrueState mid = tr.at(130.0);
    EXPECT_NEAR(mid.pos.h_m, p.h0_m + 150.0, 1e-9);
    EXPECT_NEAR(-mid.vel_n.z(), 1.875 * 300.0 / 60.0, 1e-9);
    EXPECT_NEAR(mid.euler.pitch_rad, std::atan2(-mid.vel_n.z(), p.speed_mps), 1e-12);
    EXPECT_NEAR(tr.at(270.0).vel_n.z(), 1.875 * 200.0 / 60.0, 1e-9);
    FlightPlan steep = p;
    steep.height_changes = {{100.0, 10.0, 300.0}};
    EXPECT_THROW(validate_flight_plan(steep), std::invalid_argument);
    FlightPlan early = p;
    early.height_changes = {{50.0, 60.0, 100.0}}; // during the acceleration run
    EXPECT_THROW(validate_flight_plan(early), std::invalid_argument);
}

TEST(ReferenceTrajectory, PlanarMappingAndTruthState) {
    const FlightPlan p = full_plan(3000.0);
    const ReferenceTrajectory tr(p);
    const TrueState s0 = tr.at(0.0);
    EXPECT_EQ(s0.pos.lat_rad, p.lat0_rad);
    EXPECT_EQ(s0.pos.lon_rad, p.lon0_rad);
    EXPECT_EQ(s0.pos.h_m, p.h0_m);
    EXPECT_EQ(s0.vel_n.norm(), 0.0);
    // On the first line the true velocity differs from the planar speed only by the change
    // of the meridian radius with latitude.
    const double t_line_end = p.static_s + p.accel_s + p.line_length_m / p.speed_mps;
    const TrueState e = tr.at(t_line_end - 1.0);
    const double M0 = radii(p.lat0_rad).M_m, M = radii(e.pos.lat_rad).M_m;
    EXPECT_NEAR(e.vel_n.x(), p.speed_mps * (M + p.h0_m) / (M0 + p.h0_m), 1e-12);
    std::printf("true north speed at the end of line 0: %.6f m/s (planar %.1f)\n", e.vel_n.x(), p.speed_mps);
    const NavState n = truth_state(tr, 123.456789, kDefaultSimT0Utime);
    const TrueState s = tr.at(123.456789);
    EXPECT_EQ(n.utime, kDefaultSimT0Utime + 123'456'789);
    EXPECT_EQ(n.pos.lat_rad, s.pos.lat_rad);
    EXPECT_EQ(n.vel_n, s.vel_n);
    EXPECT_EQ(n.q_bn.coeffs(), s.q_bn.coeffs());
    EXPECT_EQ(kDefaultSimT0Utime, gps_to_utime(2400, 300000.0));
}

// ---- IMU -------------------------------------------------------------------------------

TEST(ImuSimulator, StationaryIncrementsAreGravityAndEarthRate) {
    const ReferenceTrajectory tr(static_plan(100.0, 0.7));
    ImuSimConfig c = imu_preset("perfect");
    const ImuSimResult r = simulate_imu(tr, c);
    ASSERT_EQ(r.samples.size(), 20'000u);
    const TrueState s = tr.at(0.0);
    const Eigen::Matrix3d C_nb = s.C_bn.transpose();
    const double dt = 0.005;
    const Eigen::Vector3d dv = -C_nb * Eigen::Vector3d(0.0, 0.0, normal_gravity(s.pos.lat_rad, s.pos.h_m)) * dt;
    const Eigen::Vector3d dth = C_nb * earth_rate_n(s.pos.lat_rad) * dt;
    double e_v = 0.0, e_th = 0.0;
    for (const ImuSample &x : r.samples) {
        e_v = std::max(e_v, (x.dvel_b - dv).cwiseAbs().maxCoeff());
        e_th = std::max(e_th, (x.dtheta_b - dth).cwiseAbs().maxCoeff());
        EXPECT_EQ(x.dt_s, dt);
    }
    std::printf("stationary: max |dvel - (-C_nb g dt)| %.2e m/s, max |dtheta - C_nb w_ie dt| %.2e rad\n", e_v, e_th);
    EXPECT_LT(e_v, 1e-15);
    EXPECT_LT(e_th, 1e-15);
    EXPECT_EQ(r.samples.front().utime, c.t0_utime + 5000);
    EXPECT_EQ(r.samples.back().utime, c.t0_utime + 100'000'000);
}

TEST(ImuSimulator, QuadratureIsConvergedToRounding) {
    // The whole default pattern with the acceleration run: lines, ramps, arcs, crossovers.
    const ReferenceTrajectory tr(full_plan(5000.0));
    ImuSimConfig c4 = imu_preset("perfect");
    ImuSimConfig c8 = c4;
    c8.quadrature_points = 8;
    const auto a = simulate_imu(tr, c4).samples, b = simulate_imu(tr, c8).samples;
    ASSERT_EQ(a.size(), b.size());
    double e_th = 0.0, e_v = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        e_th = std::max(e_th, (a[k].dtheta_b - b[k].dtheta_b).norm() / b[k].dtheta_b.norm());
        e_v = std::max(e_v, (a[k].dvel_b - b[k].dvel_b).norm() / b[k].dvel_b.norm());
    }
    // a 2-point rule is far from converged in the ramps: the test can see a difference
    ImuSimConfig c1 = c4;
    c1.quadrature_points = 1;
    const auto m = simulate_imu(tr, c1).samples;
    double e_th1 = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        e_th1 = std::max(e_th1, (m[k].dtheta_b - b[k].dtheta_b).norm() / b[k].dtheta_b.norm());
    }
    std::printf("%zu samples: 4 vs 8 Gauss points, max relative change dtheta %.2e, dvel %.2e (1 point: %.2e)\n",
                a.size(), e_th, e_v, e_th1);
    EXPECT_LT(e_th, 1e-15);
    EXPECT_LT(e_v, 1e-15);
    EXPECT_GT(e_th1, 1e-12);
}

TEST(ImuSimulator, PresetsAndErrorsAreAsConfigured) {
    EXPECT_THROW(imu_preset("consumer"), std::invalid_argument);
    try {
        imu_preset("nav");
    } catch (const std::invalid_argument &e) {
        EXPECT_NE(std::string(e.what()).find("tactical-mems"), std::string::npos) << e.what();
    }
    EXPECT_EQ(imu_preset_names().size(), 4u);
    const ImuSimConfig nav = imu_preset("navigation");
    EXPECT_NEAR(nav.gyro_arw_rad_per_sqrts, 0.003 * kPi / 180.0 / 60.0, 1e-20);
    EXPECT_NEAR(nav.accel_vrw_mps_per_sqrts, 0.0005, 1e-18);
    EXPECT_NEAR(nav.gyro_bias_std_radps, 0.027 * kPi / 180.0 / 3600.0, 1e-22);
    EXPECT_NEAR(nav.accel_bias_std_mps2, 1.5e-4, 1e-19);
    EXPECT_EQ(nav.gyro_bias_gm_tau_s, 4.0 * 3600.0);
    const ImuSimConfig bias = imu_preset("bias-only");
    EXPECT_EQ(bias.gyro_arw_rad_per_sqrts, 0.0);
    EXPECT_EQ(bias.gyro_bias_gm_sigma_radps, 0.0);
    EXPECT_EQ(bias.gyro_scale_std, 300e-6);
    const ImuSimConfig mems = imu_preset("tactical-mems");
    EXPECT_NEAR(mems.gyro_bias_gm_sigma_radps, 25.0 * kPi / 180.0 / 3600.0, 1e-18);
    EXPECT_EQ(mems.accel_bias_gm_tau_s, 3600.0);

    // bias-only on a flight: raw - perfect is exactly the constant bias and scale factor
    const ReferenceTrajectory tr(full_plan(3000.0));
    ImuSimConfig cp = imu_preset("perfect");
    const auto perfect = simulate_imu(tr, cp).samples;
    const auto b = simulate_imu(tr, bias);
    const ImuErrors &e = b.report.errors;
    std::printf("bias-only, seed 1: accel bias (%.1f %.1f %.1f) mGal, gyro bias (%.4f %.4f %.4f) deg/h, accel scale "
                "(%.0f %.0f %.0f) ppm\n",
                e.accel_bias_mps2.x() / 1e-5, e.accel_bias_mps2.y() / 1e-5, e.accel_bias_mps2.z() / 1e-5,
                e.gyro_bias_radps.x() / kRadpsPerDegph, e.gyro_bias_radps.y() / kRadpsPerDegph,
                e.gyro_bias_radps.z() / kRadpsPerDegph, e.accel_scale.x() * 1e6, e.accel_scale.y() * 1e6,
                e.accel_scale.z() * 1e6);
    double e_max = 0.0;
    for (std::size_t k = 0; k < perfect.size(); ++k) {
        const ImuSample &t = perfect[k], &r = b.samples[k];
        e_max =
            std::max(e_max, (r.dvel_b - t.dvel_b - e.accel_scale.cwiseProduct(t.dvel_b) - e.accel_bias_mps2 * t.dt_s)
                                .cwiseAbs()
                                .maxCoeff());
        e_max = std::max(e_max,
                         (r.dtheta_b - t.dtheta_b - e.gyro_scale.cwiseProduct(t.dtheta_b) - e.gyro_bias_radps * t.dt_s)
                             .cwiseAbs()
                             .maxCoeff());
    }
    EXPECT_LT(e_max, 1e-17);
    EXPECT_GT(e.accel_bias_mps2.norm(), 0.0);
    EXPECT_GT(e.gyro_scale.norm(), 0.0);

    // explicit errors are used as given
    ImuSimConfig given = cp;
    ImuErrors g;
    g.gyro_bias_radps = {1e-5, -2e-5, 3e-5};
    g.accel_scale = {1e-3, 0.0, 0.0};
    given.errors = g;
    const auto r = simulate_imu(tr, given);
    EXPECT_EQ(r.report.errors.gyro_bias_radps, g.gyro_bias_radps);
    EXPECT_NEAR((r.samples[500].dtheta_b - perfect[500].dtheta_b).z(), 3e-5 * 0.005, 1e-17);
}

// raw - perfect over dt is the bias (constant + Gauss-Markov, as reported) to within the noise.
TEST(ImuSimulator, BiasesAreRecoveredToThreeSigmaOfTheNoise) {
    const double T = 600.0;
    const ReferenceTrajectory tr(static_plan(T, 0.3));
    const auto perfect = simulate_imu(tr, imu_preset("perfect")).samples;
    for (const char *name : {"navigation", "tactical-mems"}) {
        ImuSimConfig c = imu_preset(name);
        c.seed = 11;
        c.record_gm_history = true;
        const ImuSimResult r = simulate_imu(tr, c);
        const ImuSimReport &rep = r.report;
        ASSERT_EQ(rep.gyro_gm_radps.size(), r.samples.size());
        EXPECT_EQ(rep.gyro_gm_radps.front(), rep.gyro_gm_first_radps);
        EXPECT_EQ(rep.accel_gm_mps2.back(), rep.accel_gm_last_mps2);
        Eigen::Vector3d mean_g = Eigen::Vector3d::Zero(), mean_a = Eigen::Vector3d::Zero();
        Eigen::Vector3d gm_g = Eigen::Vector3d::Zero(), gm_a = Eigen::Vector3d::Zero();
        const auto n = static_cast<double>(r.samples.size());
        for (std::size_t k = 0; k < r.samples.size(); ++k) {
            const ImuSample &t = perfect[k], &x = r.samples[k];
            // (raw - (1 + scale) truth) / dt = bias + noise / dt
            mean_g += (x.dtheta_b - t.dtheta_b - rep.errors.gyro_scale.cwiseProduct(t.dtheta_b)) / x.dt_s / n;
            mean_a += (x.dvel_b - t.dvel_b - rep.errors.accel_scale.cwiseProduct(t.dvel_b)) / x.dt_s / n;
            gm_g += rep.gyro_gm_radps[k] / n;
            gm_a += rep.accel_gm_mps2[k] / n;
        }
        const double dt = rep.dt_s;
        const double sig_g = c.gyro_arw_rad_per_sqrts / std::sqrt(dt) / std::sqrt(n); // std of the mean rate noise
        const double sig_a = c.accel_vrw_mps_per_sqrts / std::sqrt(dt) / std::sqrt(n);
        const Eigen::Vector3d zg = (mean_g - rep.errors.gyro_bias_radps - gm_g) / sig_g;
        const Eigen::Vector3d za = (mean_a - rep.errors.accel_bias_mps2 - gm_a) / sig_a;
        std::printf("%-13s: gyro bias %+.4f %+.4f %+.4f deg/h (+GM %+.4f %+.4f %+.4f), recovered in sigma: %+.2f %+.2f "
                    "%+.2f; accel bias %+.1f %+.1f %+.1f mGal, in sigma: %+.2f %+.2f %+.2f\n",
                    name, rep.errors.gyro_bias_radps.x() / kRadpsPerDegph,
                    rep.errors.gyro_bias_radps.y() / kRadpsPerDegph, rep.errors.gyro_bias_radps.z() / kRadpsPerDegph,
                    gm_g.x() / kRadpsPerDegph, gm_g.y() / kRadpsPerDegph, gm_g.z() / kRadpsPerDegph, zg.x(), zg.y(),
                    zg.z(), rep.errors.accel_bias_mps2.x() / 1e-5, rep.errors.accel_bias_mps2.y() / 1e-5,
                    rep.errors.accel_bias_mps2.z() / 1e-5, za.x(), za.y(), za.z());
        EXPECT_LT(zg.cwiseAbs().maxCoeff(), 3.0);
        EXPECT_LT(za.cwiseAbs().maxCoeff(), 3.0);
        // the Gauss-Markov part is of the configured size and moves slowly
        EXPECT_LT(rep.gyro_gm_first_radps.cwiseAbs().maxCoeff(), 5.0 * c.gyro_bias_gm_sigma_radps);
        EXPECT_GT((rep.gyro_gm_last_radps - rep.gyro_gm_first_radps).norm(), 0.0);
    }
}

// The white noise has std ARW sqrt(dt) and VRW sqrt(dt): the same seed without white noise
// gives the same constant and Gauss-Markov errors (separate streams), so the difference is the noise.
TEST(ImuSimulator, WhiteNoiseHasTheConfiguredStd) {
    const ReferenceTrajectory tr(static_plan(600.0, 0.0));
    for (const char *name : {"navigation", "tactical-mems"}) {
        const ImuSimConfig c = imu_preset(name);
        ImuSimConfig quiet = c;
        quiet.gyro_arw_rad_per_sqrts = 0.0;
        quiet.accel_vrw_mps_per_sqrts = 0.0;
        const auto noisy = simulate_imu(tr, c), clean = simulate_imu(tr, quiet);
        EXPECT_EQ(noisy.report.errors.accel_bias_mps2, clean.report.errors.accel_bias_mps2);
        std::vector<double> g, a;
        for (std::size_t k = 0; k < noisy.samples.size(); ++k) {
            for (int i = 0; i < 3; ++i) {
                g.push_back(noisy.samples[k].dtheta_b[i] - clean.samples[k].dtheta_b[i]);
                a.push_back(noisy.samples[k].dvel_b[i] - clean.samples[k].dvel_b[i]);
            }
        }
        const double dt = noisy.report.dt_s;
        const double rg = sample_std(g) / (c.gyro_arw_rad_per_sqrts * std::sqrt(dt));
        const double ra = sample_std(a) / (c.accel_vrw_mps_per_sqrts * std::sqrt(dt));
        std::printf(
            "%-13s: dtheta noise std / (ARW sqrt dt) = %.4f, dvel noise std / (VRW sqrt dt) = %.4f (%zu values)\n",
            name, rg, ra, g.size());
        EXPECT_NEAR(rg, 1.0, 0.02);
        EXPECT_NEAR(ra, 1.0, 0.02);
    }
}

TEST(ImuSimulator, RatesAndConfigErrors) {
    const ReferenceTrajectory tr(static_plan(10.0, 0.0));
    ImuSimConfig c;
    for (double rate : {100.0, 125.0, 400.0, 1000.0}) {
        c.rate_hz = rate;
        const auto r = simulate_imu(tr, c);
        EXPECT_EQ(r.samples.size(), static_cast<std::size_t>(10.0 * rate));
        EXPECT_EQ(r.samples.back().utime - r.samples.front().utime, s_to_utime(10.0 - 1.0 / rate));
    }
    c.rate_hz = 300.0;
    EXPECT_THROW(simulate_imu(tr, c), std::invalid_argument);
    c = ImuSimConfig{};
    c.quadrature_points = 0;
    EXPECT_THROW(simulate_imu(tr, c), std::invalid_argument);
    c = ImuSimConfig{};
    c.gyro_arw_rad_per_sqrts = -1.0;
    EXPECT_THROW(simulate_imu(tr, c), std::invalid_argument);
}

TEST(ImuSimulator, OneHourAt200HzIsFast) {
    FlightPlan p;
    p.static_s = 120.0;
    p.lines = 13;
    p.duration_s = 3600.0;
    const ReferenceTrajectory tr(p);
    ImuSimConfig c = imu_preset("navigation");
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const ImuSimReport rep = simulate_imu(tr, c, [&](const ImuSample &s) {
        ++n;
        sum += s.dvel_b;
    });
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("1 h at 200 Hz, navigation preset, %zu samples (pattern %.0f s): %.2f s\n", n, tr.path().pattern_end_s,
                secs);
    EXPECT_EQ(n, 720'000u);
    EXPECT_EQ(rep.samples, 720'000);
    EXPECT_LT(secs, 30.0); // loose: also holds in a Debug build; Release is ~1 s
}

// ---- DGPS ------------------------------------------------------------------------------

// A time offset puts every fix between two IMU samples, the position still the truth's at the
// fix's own time; an offset outside [0, the fix interval) is refused.
TEST(DgpsSimulator, OffsetPutsTheFixesBetweenImuSamples) {
    FlightPlan p;
    p.duration_s = 120.0;
    const ReferenceTrajectory tr(p);
    DgpsSimConfig c;
    c.rate_hz = 2.0;
    c.offset_us = 2500;
    c.noise_std_ned_m.setZero();
    const DgpsSimResult r = simulate_dgps(tr, c);
    ASSERT_EQ(r.fixes.size(), 240u); // 0.0025 s to 119.5025 s
    for (std::size_t j = 0; j < r.fixes.size(); ++j) {
        EXPECT_EQ(r.fixes[j].utime - c.t0_utime, static_cast<int64_t>(j) * 500'000 + 2500);
        const TrueState s = tr.at(utime_to_s(r.fixes[j].utime - c.t0_utime));
        EXPECT_LT(ned_diff_m(s.pos, r.fixes[j].pos).norm(), 1e-6);
    }
    c.offset_us = 500'000;
    EXPECT_THROW(simulate_dgps(tr, c), std::invalid_argument);
}

TEST(DgpsSimulator, NoiseOutagesAndEpochs) {
    FlightPlan p;
    p.duration_s = 3600.0;
    p.lines = 13;
    const ReferenceTrajectory tr(p);
    DgpsSimConfig c;
    c.outages = {{100.0, 160.0}, {1000.5, 1001.5}};
    c.with_velocity = true;
    const DgpsSimResult r = simulate_dgps(tr, c);
    EXPECT_EQ(r.fixes.size(), 3601u - 60u - 1u);
    EXPECT_EQ(r.fixes.front().utime, c.t0_utime);
    std::vector<double> en[3], ev[3];
    for (const DgpsFix &f : r.fixes) {
        const double t = utime_to_s(f.utime - c.t0_utime);
        EXPECT_EQ((f.utime - c.t0_utime) % 5000, 0); // on the 200 Hz IMU grid
        EXPECT_FALSE(t >= 100.0 && t < 160.0) << t;
        EXPECT_NE(t, 1001.0);
        const TrueState s = tr.at(t);
        const Eigen::Vector3d d = ned_diff_m(s.pos, f.pos);
        const Eigen::Vector3d dv = f.vel_n - s.vel_n;
        for (int i = 0; i < 3; ++i) {
            en[i].push_back(d[i]);
            ev[i].push_back(dv[i]);
        }
        EXPECT_EQ(f.std_ned_m, c.noise_std_ned_m);
        EXPECT_TRUE(f.has_velocity);
        EXPECT_EQ(f.fix_type, 4);
    }
    const Eigen::Vector3d s_pos(sample_std(en[0]), sample_std(en[1]), sample_std(en[2]));
    const Eigen::Vector3d s_vel(sample_std(ev[0]), sample_std(ev[1]), sample_std(ev[2]));
    std::printf("DGPS 1 h, 1 Hz, %zu fixes: position noise std N %.4f E %.4f D %.4f m (configured 0.05 0.05 0.08), "
                "velocity %.4f %.4f %.4f m/s\n",
                r.fixes.size(), s_pos.x(), s_pos.y(), s_pos.z(), s_vel.x(), s_vel.y(), s_vel.z());
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(s_pos[i] / c.noise_std_ned_m[i], 1.0, 0.10);
        EXPECT_NEAR(s_vel[i] / c.vel_noise_std_ned_mps[i], 1.0, 0.10);
    }
    // 10 Hz lies on the 200 Hz grid; 3 Hz has no whole-microsecond interval; 250 Hz (4000 us)
    // is no multiple of the 400 Hz IMU interval (2500 us)
    c.rate_hz = 10.0;
    EXPECT_EQ(simulate_dgps(tr, c).fixes.size(), 36001u - 600u - 10u);
    c.rate_hz = 3.0;
    EXPECT_THROW(simulate_dgps(tr, c), std::invalid_argument);
    c.rate_hz = 1.0;
    c.imu_rate_hz = 400.0;
    EXPECT_NO_THROW(simulate_dgps(tr, c));
    c.rate_hz = 250.0;
    EXPECT_THROW(simulate_dgps(tr, c), std::invalid_argument);
}

TEST(DgpsSimulator, GaussMarkovErrorIsCorrelated) {
    FlightPlan p;
    p.duration_s = 3600.0;
    p.lines = 13;
    const ReferenceTrajectory tr(p);
    DgpsSimConfig c;
    c.noise_std_ned_m = Eigen::Vector3d::Zero();
    c.gm_sigma_ned_m = {0.1, 0.1, 0.2};
    c.gm_tau_s = {60.0, 60.0, 60.0};
    const DgpsSimResult r = simulate_dgps(tr, c);
    std::vector<double> d;
    double lag1 = 0.0, var = 0.0;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < r.fixes.size(); ++k) {
        const Eigen::Vector3d e = ned_diff_m(tr.at(utime_to_s(r.fixes[k].utime - c.t0_utime)).pos, r.fixes[k].pos);
        d.push_back(e.z());
        if (k > 0) {
            lag1 += e.z() * prev.z();
        }
        var += e.z() * e.z();
        prev = e;
    }
    const double rho = lag1 / var;
    std::printf("DGPS GM error: down std %.3f m (sigma 0.2), lag-1 s correlation %.3f (exp(-1/60) = %.3f)\n",
                sample_std(d), rho, std::exp(-1.0 / 60.0));
    EXPECT_NEAR(rho, std::exp(-1.0 / 60.0), 0.02);
    EXPECT_NEAR(sample_std(d), 0.2, 0.08); // 60 independent correlation times: ~10 % std
    EXPECT_NEAR(r.fixes[0].std_ned_m.z(), 0.2, 1e-15);
}

TEST(DgpsSimulator, OutliersAreReported) {
    FlightPlan p;
    p.duration_s = 3600.0;
    p.lines = 13;
    const ReferenceTrajectory tr(p);
    DgpsSimConfig c;
    c.outlier_fraction = 0.02;
    const DgpsSimResult r = simulate_dgps(tr, c);
    std::vector<bool> flagged(r.fixes.size(), false);
    for (const DgpsOutlier &o : r.outliers) {
        ASSERT_LT(o.fix_index, r.fixes.size());
        EXPECT_EQ(r.fixes[o.fix_index].utime, o.utime);
        EXPECT_GE(o.offset_ned_m.norm(), 1.0);
        EXPECT_LE(o.offset_ned_m.norm(), 5.0);
        flagged[o.fix_index] = true;
    }
    double max_clean = 0.0, min_outlier = 1e9;
    for (std::size_t k = 0; k < r.fixes.size(); ++k) {
        const Eigen::Vector3d e = ned_diff_m(tr.at(utime_to_s(r.fixes[k].utime - c.t0_utime)).pos, r.fixes[k].pos);
        const Eigen::Vector3d z = e.cwiseQuotient(c.noise_std_ned_m);
        if (flagged[k]) {
            min_outlier = std::min(min_outlier, e.norm());
        } else {
            max_clean = std::max(max_clean, z.cwiseAbs().maxCoeff());
        }
    }
    std::printf("outliers: %zu of %zu fixes (fraction 0.02); smallest outlier error %.2f m; largest clean error %.2f "
                "sigma\n",
                r.outliers.size(), r.fixes.size(), min_outlier, max_clean);
    EXPECT_GT(r.outliers.size(), 40u);
    EXPECT_LT(r.outliers.size(), 110u);
    EXPECT_GT(min_outlier, 0.7);
    EXPECT_LT(max_clean, 5.5);
}

// The antenna is at x_imu^e + C_n^e C_bn l_b exactly, and its velocity is the derivative of that.
TEST(DgpsSimulator, LeverArmIsExactInEcef) {
    const ReferenceTrajectory tr(full_plan(5000.0));
    DgpsSimConfig c;
    c.noise_std_ned_m = Eigen::Vector3d::Zero();
    c.vel_noise_std_ned_mps = Eigen::Vector3d::Zero();
    c.with_velocity = true;
    c.lever_arm_b_m = {1.2, -0.4, -2.1};
    const DgpsSimResult r = simulate_dgps(tr, c);
    double e_pos = 0.0, e_vel = 0.0, e_lin = 0.0;
    for (const DgpsFix &f : r.fixes) {
        const double t = utime_to_s(f.utime - c.t0_utime);
        const TrueState s = tr.at(t);
        const Eigen::Vector3d d_e = geodetic_to_ecef(f.pos) - geodetic_to_ecef(s.pos);
        e_pos = std::max(e_pos, (d_e - C_ne(s.pos.lat_rad, s.pos.lon_rad) * s.C_bn * c.lever_arm_b_m).norm());
        // the small-offset conversion with M and N agrees to second order in |l|/R
        e_lin = std::max(e_lin, (ned_diff_m(s.pos, f.pos) - s.C_bn * c.lever_arm_b_m).norm());
        if (t > 0.01 && t < tr.end_s() - 0.01) {
            const double h = 1e-3;
            const Eigen::Vector3d xp =
                geodetic_to_ecef(lever_arm_position(tr.at(t + h).pos, tr.at(t + h).C_bn, c.lever_arm_b_m));
            const Eigen::Vector3d xm =
                geodetic_to_ecef(lever_arm_position(tr.at(t - h).pos, tr.at(t - h).C_bn, c.lever_arm_b_m));
            const Eigen::Vector3d v_e = (xp - xm) / (2 * h);
            e_vel = std::max(e_vel, (C_ne(f.pos.lat_rad, f.pos.lon_rad).transpose() * v_e - f.vel_n).norm());
        }
    }
    std::printf("lever arm (1.2, -0.4, -2.1) m: ECEF offset error %.2e m, NED-linearized %.2e m, antenna velocity vs "
                "d/dt %.2e m/s\n",
                e_pos, e_lin, e_vel);
    EXPECT_LT(e_pos, 1e-6);
    EXPECT_LT(e_lin, 1e-5);
    EXPECT_LT(e_vel, 1e-5);
}

// ---- reproducibility -------------------------------------------------------------------

TEST(Simulator, SameSeedSameBitsOtherSeedDifferent) {
    const ReferenceTrajectory tr(full_plan(3000.0));
    ImuSimConfig c = imu_preset("tactical-mems");
    c.seed = 42;
    const auto a = simulate_imu(tr, c), b = simulate_imu(tr, c);
    EXPECT_TRUE(same_samples(a.samples, b.samples));
    EXPECT_EQ(a.report.errors.gyro_bias_radps, b.report.errors.gyro_bias_radps);
    c.seed = 43;
    const auto d = simulate_imu(tr, c);
    EXPECT_FALSE(same_samples(a.samples, d.samples));
    EXPECT_NE(a.report.errors.gyro_bias_radps, d.report.errors.gyro_bias_radps);

    DgpsSimConfig g;
    g.outlier_fraction = 0.05;
    g.gm_sigma_ned_m = {0.02, 0.02, 0.03};
    g.with_velocity = true;
    const auto x = simulate_dgps(tr, g), y = simulate_dgps(tr, g);
    ASSERT_EQ(x.fixes.size(), y.fixes.size());
    bool same = x.outliers.size() == y.outliers.size();
    for (std::size_t k = 0; k < x.fixes.size(); ++k) {
        same = same && same_bits(x.fixes[k].pos.lat_rad, y.fixes[k].pos.lat_rad) &&
               same_bits(x.fixes[k].pos.lon_rad, y.fixes[k].pos.lon_rad) &&
               same_bits(x.fixes[k].pos.h_m, y.fixes[k].pos.h_m) && x.fixes[k].vel_n == y.fixes[k].vel_n;
    }
    EXPECT_TRUE(same);
    g.seed = 3;
    const auto z = simulate_dgps(tr, g);
    EXPECT_NE(z.fixes[5].pos.lat_rad, x.fixes[5].pos.lat_rad);
}

} // namespace
