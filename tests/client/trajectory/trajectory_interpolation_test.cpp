// Interpolation of a stored trajectory against the simulator's exact truth at instants
// between the 200 Hz epochs, including a turn whose heading crosses +-180 deg.
#include "client/trajectory/trajectory_interpolation.hpp"

#include "service/nav/attitude.hpp"
#include "service/sim/flight_plan.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace geotraj::client {
namespace {

constexpr int64_t kT0 = 1'420'000'000'000'000; // a GPS utime, 2025
constexpr double kRate = 200.0;
constexpr double kRadToDeg = 180.0 / M_PI;

// Two lines joined by a right turn from heading 90 deg through 180 deg to 270 (= -90) deg.
sim::FlightPlan wrap_plan() {
    sim::FlightPlan plan;
    plan.heading0_rad = 90.0 * sim::kDegToRad;
    plan.lines = 2;
    plan.line_length_m = 2500.0;
    plan.first_turn_right = true;
    return plan;
}

storage::TrajectoryEpochRow epoch_of(const nav::NavState &s, double std_scale) {
    const nav::Euler e = nav::quat_to_euler(s.q_bn);
    storage::TrajectoryEpochRow r;
    r.utime = s.utime;
    r.lat_rad = s.pos.lat_rad;
    r.lon_rad = s.pos.lon_rad;
    r.h_m = s.pos.h_m;
    r.vel_ned_mps = {s.vel_n.x(), s.vel_n.y(), s.vel_n.z()};
    r.rpy_rad = {e.roll_rad, e.pitch_rad, e.yaw_rad};
    // Std that change along the flight, to check their linear interpolation.
    r.std_pos_ned_m = {0.01 * std_scale, 0.02 * std_scale, 0.03 * std_scale};
    r.std_vel_ned_mps = {0.001 * std_scale, 0.002 * std_scale, 0.003 * std_scale};
    r.std_rpy_rad = {1e-5 * std_scale, 2e-5 * std_scale, 3e-5 * std_scale};
    return r;
}

struct Errors {
    double pos_m = 0.0;
    double att_deg = 0.0; // rotation angle between interpolated and true attitude
    double yaw_deg = 0.0; // wrapped yaw difference
};

Errors errors_against_truth(const InterpolatedPose &p, const nav::NavState &truth) {
    const nav::Radii r = nav::radii(truth.pos.lat_rad);
    const double dn = (p.pos.lat_rad - truth.pos.lat_rad) * (r.M_m + truth.pos.h_m);
    const double de =
        nav::wrap_pi(p.pos.lon_rad - truth.pos.lon_rad) * (r.N_m + truth.pos.h_m) * std::cos(truth.pos.lat_rad);
    const double dd = truth.pos.h_m - p.pos.h_m;
    Errors e;
    e.pos_m = std::sqrt(dn * dn + de * de + dd * dd);
    e.att_deg = p.q_bn.angularDistance(truth.q_bn) * kRadToDeg;
    e.yaw_deg = std::abs(nav::wrap_pi(p.rpy.yaw_rad - nav::quat_to_euler(truth.q_bn).yaw_rad)) * kRadToDeg;
    return e;
}

class TrajectoryInterpolation : public ::testing::Test {
protected:
    void SetUp() override {
        const int n = static_cast<int>(traj_.end_s() * kRate);
        epochs_.reserve(static_cast<size_t>(n) + 1);
        for (int i = 0; i <= n; ++i) {
            epochs_.push_back(epoch_of(sim::truth_state(traj_, i / kRate, kT0), 1.0 + i / 1000.0));
        }
    }
    sim::ReferenceTrajectory traj_{wrap_plan()};
    std::vector<storage::TrajectoryEpochRow> epochs_;
};

TEST_F(TrajectoryInterpolation, MatchesTruthBetweenTheEpochs) {
    double max_pos = 0.0, max_att = 0.0;
    int checked = 0;
    for (size_t i = 0; i + 1 < epochs_.size(); i += 37) {
        for (const double frac : {0.5, 0.13, 0.87}) {
            const double t_s = (static_cast<double>(i) + frac) / kRate;
            const nav::NavState truth = sim::truth_state(traj_, t_s, kT0);
            const std::optional<InterpolatedPose> p = interpolate(epochs_, truth.utime);
            ASSERT_TRUE(p) << "t = " << t_s;
            EXPECT_EQ(p->utime, truth.utime);
            const Errors e = errors_against_truth(*p, truth);
            max_pos = std::max(max_pos, e.pos_m);
            max_att = std::max(max_att, e.att_deg);
            EXPECT_LT((p->vel_ned_mps - truth.vel_n).norm(), 1e-3) << "t = " << t_s;
            ++checked;
        }
    }
    EXPECT_GT(checked, 2000);
    EXPECT_LT(max_pos, 0.01) << "max position error " << max_pos << " m";
    EXPECT_LT(max_att, 0.001) << "max attitude error " << max_att << " deg";
    std::printf("interpolation at 200 Hz over %d instants: max position error %.3g m, attitude %.3g deg\n", checked,
                max_pos, max_att);
}

TEST_F(TrajectoryInterpolation, HeadingAcrossPlusMinus180) {
    // The interval where the stored yaw jumps from near +180 to near -180 deg.
    size_t k = 0;
    for (size_t i = 0; i + 1 < epochs_.size(); ++i) {
        if (epochs_[i].rpy_rad[2] > 3.0 && epochs_[i + 1].rpy_rad[2] < -3.0) {
            k = i;
            break;
        }
    }
    ASSERT_GT(k, 0U) << "the flight's heading does not cross 180 deg";
    for (const double frac : {0.25, 0.5, 0.75}) {
        const double t_s = (static_cast<double>(k) + frac) / kRate;
        const nav::NavState truth = sim::truth_state(traj_, t_s, kT0);
        const std::optional<InterpolatedPose> p = interpolate(epochs_, truth.utime);
        ASSERT_TRUE(p);
        const Errors e = errors_against_truth(*p, truth);
        EXPECT_LT(e.att_deg, 0.001);
        EXPECT_LT(e.yaw_deg, 0.001);
        EXPECT_GT(std::abs(p->rpy.yaw_rad) * kRadToDeg, 179.0); // near +-180, not near 0
        EXPECT_LT(e.pos_m, 0.01);
    }
}

TEST_F(TrajectoryInterpolation, StoredEpochsAreReturnedExactlyAndStdIsLinear) {
    const storage::TrajectoryEpochRow &a = epochs_[1000];
    const storage::TrajectoryEpochRow &b = epochs_[1001];
    const std::optional<InterpolatedPose> at = interpolate(epochs_, a.utime);
    ASSERT_TRUE(at);
    EXPECT_EQ(at->pos.lat_rad, a.lat_rad);
    EXPECT_EQ(at->pos.lon_rad, a.lon_rad);
    EXPECT_EQ(at->pos.h_m, a.h_m);
    EXPECT_EQ(at->std_pos_ned_m.x(), a.std_pos_ned_m[0]);
    const int64_t quarter = a.utime + (b.utime - a.utime) / 4;
    const std::optional<InterpolatedPose> q = interpolate(epochs_, quarter);
    ASSERT_TRUE(q);
    for (int k = 0; k < 3; ++k) {
        const auto i = static_cast<size_t>(k);
        EXPECT_NEAR(q->std_pos_ned_m[k], 0.75 * a.std_pos_ned_m[i] + 0.25 * b.std_pos_ned_m[i], 1e-15);
        EXPECT_NEAR(q->std_vel_ned_mps[k], 0.75 * a.std_vel_ned_mps[i] + 0.25 * b.std_vel_ned_mps[i], 1e-15);
        EXPECT_NEAR(q->std_rpy_rad[k], 0.75 * a.std_rpy_rad[i] + 0.25 * b.std_rpy_rad[i], 1e-18);
    }
    // The ends are inside; one microsecond beyond them is not.
    EXPECT_TRUE(interpolate(epochs_, epochs_.front().utime));
    EXPECT_TRUE(interpolate(epochs_, epochs_.back().utime));
    EXPECT_FALSE(interpolate(epochs_, epochs_.front().utime - 1));
    EXPECT_FALSE(interpolate(epochs_, epochs_.back().utime + 1));
    EXPECT_FALSE(interpolate(std::span<const storage::TrajectoryEpochRow>{}, a.utime));
}

TEST_F(TrajectoryInterpolation, AcrossAGapOfMissingEpochs) {
    // Two seconds of epochs missing in the turn: still within 1 cm with the Hermite position.
    std::vector<storage::TrajectoryEpochRow> gappy;
    const size_t from = 18000, to = 18400;
    for (size_t i = 0; i < epochs_.size(); ++i) {
        if (i <= from || i >= to) {
            gappy.push_back(epochs_[i]);
        }
    }
    const double t_s = (static_cast<double>(from + to) / 2.0) / kRate;
    const nav::NavState truth = sim::truth_state(traj_, t_s, kT0);
    const std::optional<InterpolatedPose> p = interpolate(gappy, truth.utime);
    ASSERT_TRUE(p);
    const Errors e = errors_against_truth(*p, truth);
    std::printf("across a 2 s gap: position error %.3g m, attitude %.3g deg\n", e.pos_m, e.att_deg);
    EXPECT_LT(e.pos_m, 0.01);
}

} // namespace
} // namespace geotraj::client
