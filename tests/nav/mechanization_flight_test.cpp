// The mechanization on the project's own noise-free simulated survey flight: 10 minutes,
// two 180-deg turns, 200 Hz, started from the true state. Both schemes are measured and held
// to three times what they reach (the default at the level of rounding, the paper's eq. 5-6
// at its few centimetres): a lost correction term of either shows at once.
#include "service/nav/mechanization.hpp"
#include "service/sim/imu_simulator.hpp"
#include "service/sim/reference_trajectory.hpp"
#include "tests/nav/nav_error.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace {

using namespace geotraj::nav;
using namespace geotraj::sim;

struct MaxError {
    double pos_m = 0.0, vel_mps = 0.0, att_rad = 0.0;
};

MaxError fly(const ReferenceTrajectory &traj, const ImuSimConfig &cfg, const std::vector<ImuSample> &imu,
             Scheme scheme) {
    InsState ins = ins_start(truth_state(traj, 0.0, cfg.t0_utime));
    MaxError m;
    for (const ImuSample &s : imu) {
        mechanize(ins, s, scheme);
        const double t = static_cast<double>(s.utime - cfg.t0_utime) * 1e-6;
        const auto e = geotraj::test::nav_error(ins.nav, truth_state(traj, t, cfg.t0_utime));
        m.pos_m = std::max(m.pos_m, e.pos_ned_m.norm());
        m.vel_mps = std::max(m.vel_mps, e.vel_ned_mps.norm());
        m.att_rad = std::max(m.att_rad, e.att_rad);
    }
    return m;
}

TEST(MechanizationFlight, TenMinuteSurveyFlightPerfectImu) {
    FlightPlan plan;
    plan.lines = 3;
    plan.line_length_m = 10'900.0;
    plan.duration_s = 600.0;
    const ReferenceTrajectory traj(plan);
    const ImuSimConfig cfg = imu_preset("perfect");
    const ImuSimResult imu = simulate_imu(traj, cfg);
    ASSERT_EQ(imu.samples.size(), 120'000u);
    int turns = 0;
    for (const auto &seg : traj.path().segments) {
        turns += seg.kind == SegmentKind::RampIn ? 1 : 0;
    }
    EXPECT_EQ(turns, 2);
    for (Scheme scheme : {Scheme::TwoSample, Scheme::PaperSimpson}) {
        const MaxError m = fly(traj, cfg, imu.samples, scheme);
        std::printf("10-min flight, 200 Hz, %-14s: max pos %.3g m, vel %.3g m/s, att %.3g rad\n",
                    scheme == Scheme::TwoSample ? "two-sample" : "paper eq. 5-6", m.pos_m, m.vel_mps, m.att_rad);
        if (scheme == Scheme::TwoSample) {
            EXPECT_LT(m.pos_m, 3e-5);
            EXPECT_LT(m.vel_mps, 4e-8);
            EXPECT_LT(m.att_rad, 6e-11);
        } else {
            EXPECT_LT(m.pos_m, 0.12);
            EXPECT_LT(m.vel_mps, 4e-4);
            EXPECT_LT(m.att_rad, 1.7e-7);
        }
    }
}

} // namespace
