// The comparison against truth: interpolation between solution epochs, known offsets, the
// yaw wrap at +-180 deg, and the solution's time span.
#include "client/trajectory/truth_comparison.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;

// A straight flight north-east at 50 m/s, yaw turning at 1 deg/s through +-180.
nav::NavState truth_at(double t_s) {
    nav::NavState x;
    x.utime = static_cast<int64_t>(std::llround(t_s * 1e6));
    const double lat0 = 40.0 * kDeg;
    const nav::Radii r = nav::radii(lat0);
    x.vel_n = {30.0, 40.0, -1.0};
    x.pos = {lat0 + 30.0 * t_s / r.M_m, 10.0 * kDeg + 40.0 * t_s / (r.N_m * std::cos(lat0)), 500.0 + t_s};
    x.q_bn = nav::euler_to_quat({2.0 * kDeg, -1.0 * kDeg, nav::wrap_pi((175.0 + t_s) * kDeg)});
    return x;
}

adjust::TrajectoryEpoch epoch_of(const nav::NavState &x) {
    adjust::TrajectoryEpoch e;
    e.state = x;
    return e;
}

TEST(TruthComparison, KnownOffsetsBetweenSolutionEpochs) {
    // the solution at 10 Hz over 0..10 s, offset by 0.3 m north, -0.4 m east, 0.2 m down,
    // 0.01 m/s, and 0.02 deg of yaw; the truth at 100 Hz over -1..11 s
    const Eigen::Vector3d dpos_ned(0.3, -0.4, 0.2);
    std::vector<adjust::TrajectoryEpoch> solution;
    for (int k = 0; k <= 100; ++k) {
        nav::NavState x = truth_at(0.1 * k);
        const nav::Radii r = nav::radii(x.pos.lat_rad);
        x.pos.lat_rad += dpos_ned.x() / (r.M_m + x.pos.h_m);
        x.pos.lon_rad += dpos_ned.y() / ((r.N_m + x.pos.h_m) * std::cos(x.pos.lat_rad));
        x.pos.h_m -= dpos_ned.z();
        x.vel_n += Eigen::Vector3d(0.01, 0.01, 0.01);
        nav::Euler e = nav::quat_to_euler(x.q_bn);
        e.yaw_rad += 0.02 * kDeg;
        x.q_bn = nav::euler_to_quat(e);
        solution.push_back(epoch_of(x));
    }
    std::vector<nav::NavState> truth;
    for (int k = -100; k <= 1100; ++k) {
        truth.push_back(truth_at(0.01 * k));
    }
    const client::TruthComparison c = client::compare_to_truth(truth, solution);
    EXPECT_EQ(c.epochs, 1001);
    EXPECT_EQ(c.first_utime, 0);
    EXPECT_EQ(c.last_utime, 10'000'000);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(c.pos_rms_ned_m[i], std::abs(dpos_ned[i]), 1e-4) << i;
        EXPECT_NEAR(c.pos_max_ned_m[i], std::abs(dpos_ned[i]), 1e-4) << i;
        EXPECT_NEAR(c.vel_rms_ned_mps[i], 0.01, 1e-9) << i;
    }
    EXPECT_NEAR(c.pos_rms_3d_m, dpos_ned.norm(), 1e-4);
    EXPECT_NEAR(c.rpy_rms_deg.x(), 0.0, 1e-6);
    EXPECT_NEAR(c.rpy_rms_deg.y(), 0.0, 1e-6);
    EXPECT_NEAR(c.rpy_rms_deg.z(), 0.02, 1e-6); // also across the wrap at 180 deg (t = 5 s)
    EXPECT_NEAR(c.rpy_max_deg.z(), 0.02, 1e-6);
    EXPECT_NE(client::format_truth_table(c).find("position rms m"), std::string::npos);
}

TEST(TruthComparison, NoTruthWithinTheSolution) {
    const std::vector<adjust::TrajectoryEpoch> solution = {epoch_of(truth_at(0.0)), epoch_of(truth_at(1.0))};
    EXPECT_THROW(client::compare_to_truth({truth_at(2.0), truth_at(3.0)}, solution), std::runtime_error);
    EXPECT_THROW(client::compare_to_truth({truth_at(0.0)}, {}), std::runtime_error);
}

} // namespace
