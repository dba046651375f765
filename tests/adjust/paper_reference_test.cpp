// One arc over the whole mission is the paper's formulation (Seifert & Kleusberg §3, eq.
// 8-14): here an independent, deliberately plain implementation of it — unknowns exactly as
// in the paper's eq. (8) (lat, lon, h, vn, ve, vd, yaw, pitch, roll of the initial state, plus
// the accelerometer biases and gyro drifts of eq. 17-18), a dense design matrix from
// central differences of separate mechanization runs, dense normal equations (eq. 12) —
// must reach the same solution as the engine's arc code path with one arc.
#include "service/adjust/adjustment.hpp"
#include "service/adjust/unknowns.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/mechanization.hpp"
#include "tests/adjust/scenario.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace geotraj;

constexpr int kU = 15; // 9 initial values + 3 accelerometer biases + 3 gyro drifts

nav::NavState state_from(const Eigen::Matrix<double, kU, 1> &y, int64_t utime) {
    nav::NavState x;
    x.utime = utime;
    x.pos = {y[0], y[1], y[2]};
    x.vel_n = y.segment<3>(3);
    x.q_bn = nav::euler_to_quat({y[8], y[7], y[6]}); // eq. (3): yaw, pitch, roll
    return x;
}

// The predicted positions (lat, lon, h) at every DGPS epoch for unknowns y.
Eigen::VectorXd predict(const Eigen::Matrix<double, kU, 1> &y, const adjust::AdjustInput &in) {
    nav::ImuErrors e;
    e.accel_bias_mps2 = y.segment<3>(9);
    e.gyro_bias_radps = y.segment<3>(12);
    const int64_t t0 = in.imu.front().utime - nav::s_to_utime(in.imu.front().dt_s);
    nav::InsState s = nav::ins_start(state_from(y, t0));
    Eigen::VectorXd out(3 * static_cast<Eigen::Index>(in.dgps.size()));
    std::size_t j = 0;
    auto record = [&](const nav::NavState &x) {
        while (j < in.dgps.size() && in.dgps[j].utime == x.utime) {
            out.segment<3>(3 * static_cast<Eigen::Index>(j)) << x.pos.lat_rad, x.pos.lon_rad, x.pos.h_m;
            ++j;
        }
    };
    record(s.nav);
    for (const auto &sample : in.imu) {
        nav::mechanize(s, sample, e);
        record(s.nav);
    }
    EXPECT_EQ(j, in.dgps.size()) << "DGPS epochs must lie on the IMU grid";
    return out;
}

TEST(PaperFormulation, DenseReferenceAgreesWithOneArc) {
    sim::ImuSimConfig imu = sim::imu_preset("bias-only");
    imu.rate_hz = 100.0;
    imu.seed = 41;
    sim::FlightPlan plan = test::survey_plan(200.0, 2);
    plan.line_length_m = 3500.0;
    const test::Flight f = test::simulate_flight(plan, imu, sim::DgpsSimConfig{});
    adjust::AdjustInput in = f.input();

    // common start, off the truth
    nav::NavState x0 = sim::truth_state(f.traj, 0.0, imu.t0_utime);
    adjust::Vector9d off;
    off << 1.0, -1.5, 0.8, 0.2, -0.1, 0.1, 0.2 * M_PI / 180, -0.3 * M_PI / 180, 2.0 * M_PI / 180;
    in.initial_state = adjust::apply_state_correction(x0, off);

    // the engine, one arc
    adjust::AdjustConfig cfg;
    cfg.arc_length_s = 0.0;
    cfg.sensor_errors = nav::ImuErrorSet::Bias;
    cfg.max_rejection_rounds = 0;
    cfg.convergence_tolerance = 1e-4;
    cfg.smoother = false; // the least-squares solution itself: its first epoch is the arc's initial state
    const adjust::AdjustResult r =
        adjust::run_adjustment(in, cfg, [](const std::string &s) { std::printf("  engine: %s\n", s.c_str()); });
    ASSERT_TRUE(r.summary.converged) << r.summary.message;

    // the paper, densely
    Eigen::Matrix<double, kU, 1> y = Eigen::Matrix<double, kU, 1>::Zero();
    const nav::Euler e0 = nav::quat_to_euler(in.initial_state->q_bn);
    y << in.initial_state->pos.lat_rad, in.initial_state->pos.lon_rad, in.initial_state->pos.h_m,
        in.initial_state->vel_n, e0.yaw_rad, e0.pitch_rad, e0.roll_rad, Eigen::Matrix<double, 6, 1>::Zero();
    const auto n = static_cast<Eigen::Index>(3 * in.dgps.size());
    Eigen::VectorXd L(n), p(n); // observations and weights, in (rad, rad, m)
    for (std::size_t j = 0; j < in.dgps.size(); ++j) {
        const auto &fix = in.dgps[j];
        const nav::Radii rr = nav::radii(fix.pos.lat_rad);
        L.segment<3>(3 * static_cast<Eigen::Index>(j)) << fix.pos.lat_rad, fix.pos.lon_rad, fix.pos.h_m;
        const double sn = fix.std_ned_m.x() / (rr.M_m + fix.pos.h_m);
        const double se = fix.std_ned_m.y() / ((rr.N_m + fix.pos.h_m) * std::cos(fix.pos.lat_rad));
        p.segment<3>(3 * static_cast<Eigen::Index>(j)) << 1.0 / (sn * sn), 1.0 / (se * se),
            1.0 / (fix.std_ned_m.z() * fix.std_ned_m.z());
    }
    // central-difference steps: 1e-7 rad ~ 0.6 m, 0.6 m, 0.05 m/s, 1e-5 rad, 1e-5 m/s^2, 1e-8 rad/s
    Eigen::Matrix<double, kU, 1> step;
    step << 1e-7, 1e-7, 0.6, 0.05, 0.05, 0.05, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-8, 1e-8, 1e-8;
    // the engine's weak a-priori constraints of the biases belong to the model
    Eigen::Matrix<double, kU, 1> prior_w = Eigen::Matrix<double, kU, 1>::Zero();
    prior_w.segment<3>(9).setConstant(1.0 / (cfg.accel_bias_prior_mps2 * cfg.accel_bias_prior_mps2));
    prior_w.segment<3>(12).setConstant(1.0 / (cfg.gyro_bias_prior_radps * cfg.gyro_bias_prior_radps));
    for (int it = 0; it < 8; ++it) {
        const Eigen::VectorXd f0 = predict(y, in);
        Eigen::MatrixXd A(n, kU);
        for (int u = 0; u < kU; ++u) {
            Eigen::Matrix<double, kU, 1> yp = y, ym = y;
            yp[u] += step[u];
            ym[u] -= step[u];
            A.col(u) = (predict(yp, in) - predict(ym, in)) / (2.0 * step[u]); // eq. (13)-(14)
        }
        const Eigen::VectorXd l = L - f0; // eq. (10b)
        Eigen::MatrixXd N = A.transpose() * p.asDiagonal() * A;
        Eigen::VectorXd rhs = A.transpose() * p.cwiseProduct(l);
        N.diagonal() += prior_w;
        rhs -= prior_w.cwiseProduct(y);
        y += N.ldlt().solve(rhs); // eq. (12)
    }

    // compare: sensor errors, and the trajectory at the DGPS epochs
    for (int m = 0; m < 6; ++m) {
        const double ref = y[9 + m];
        const auto &par = r.parameters[static_cast<std::size_t>(m)];
        std::printf("  %-13s engine %+.6e  dense reference %+.6e  difference %.2e std\n", par.name.c_str(), par.value,
                    ref, std::abs(par.value - ref) / par.std);
        EXPECT_LE(std::abs(par.value - ref), 0.01 * par.std) << par.name;
    }
    const nav::NavState ref0 = state_from(y, 0);
    const Eigen::Vector3d dp0 = adjust::position_difference_ned(r.trajectory.front().state.pos, ref0.pos);
    const double da0 = r.trajectory.front().state.q_bn.angularDistance(ref0.q_bn);
    std::printf("initial state: engine minus dense reference %.2e m, %.2e rad; engine %d iterations\n", dp0.norm(), da0,
                r.summary.iterations);
    EXPECT_LE(dp0.norm(), 1e-3);
    EXPECT_LE(da0, 1e-6);
}

} // namespace
