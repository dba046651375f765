// Poses read around an instant from a stored solution in a real SQLite file: the same as
// interpolating the whole trajectory, across a gap, at the ends, and without the epochs of
// another solution.
#include "client/trajectory/trajectory_reader.hpp"

#include "client/trajectory/trajectory_interpolation.hpp"
#include "service/nav/time.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace geotraj::client {
namespace {

constexpr int64_t kT0 = (2400 * nav::kSecondsPerWeek + 300'000) * nav::kMicrosPerSecond;

// 60 s at 200 Hz, a circle of 1 km radius at 70 m/s, with no epochs in [20 s, 23 s).
std::vector<storage::TrajectoryEpochRow> circle(double lat0_rad, double yaw_offset_rad) {
    std::vector<storage::TrajectoryEpochRow> epochs;
    const double w = 0.07; // rad/s
    for (int i = 0; i <= 12000; ++i) {
        const double t = i / 200.0;
        if (t >= 20.0 && t < 23.0) {
            continue;
        }
        storage::TrajectoryEpochRow e;
        e.utime = kT0 + nav::s_to_utime(t);
        const nav::Radii r = nav::radii(lat0_rad);
        e.lat_rad = lat0_rad + 1000.0 * std::sin(w * t) / (r.M_m + 1000.0);
        e.lon_rad = 0.15 + 1000.0 * (1.0 - std::cos(w * t)) / ((r.N_m + 1000.0) * std::cos(lat0_rad));
        e.h_m = 1000.0 + 0.5 * t;
        e.vel_ned_mps = {70.0 * std::cos(w * t), 70.0 * std::sin(w * t), -0.5};
        e.rpy_rad = {0.45, 0.01, std::remainder(w * t + yaw_offset_rad, 2.0 * M_PI)};
        e.std_pos_ned_m = {0.01 + t * 1e-4, 0.02, 0.03};
        epochs.push_back(e);
    }
    return epochs;
}

TEST(TrajectoryReader, ReadsAroundTheInstantLikeTheWholeTrajectory) {
    const test::TempDir dir;
    storage::Database db(dir.file("geotraj.sqlite"));
    const storage::MissionRow m = storage::MissionRepo(db).create("m", "S", kT0);
    storage::SolutionRepo repo(db);
    storage::SolutionRow summary;
    summary.mission_id = m.id;
    const std::vector<storage::TrajectoryEpochRow> a = circle(0.8, 0.0);
    std::vector<storage::TrajectoryEpochRow> b = circle(0.5, 1.0);
    for (storage::TrajectoryEpochRow &e : b) {
        e.utime -= 5 * nav::kMicrosPerSecond; // another solution overlapping in time
    }
    const int64_t id_b0 = repo.store(summary, b, {}, {});
    const int64_t id_a = repo.store(summary, a, {}, {});
    const int64_t id_b1 = repo.store(summary, b, {}, {});
    (void)id_b0;
    (void)id_b1;
    summary.id = id_a;

    TrajectoryReader traj(db, summary, "m");
    EXPECT_EQ(traj.first_utime(), a.front().utime);
    EXPECT_EQ(traj.last_utime(), a.back().utime);
    for (const double t_s : {0.0, 0.0025, 7.3331, 19.999, 20.0, 21.5, 22.999, 23.0, 41.0025, 59.9975, 60.0}) {
        const int64_t t = kT0 + nav::s_to_utime(t_s);
        const std::optional<InterpolatedPose> got = traj.pose_at(t);
        const std::optional<InterpolatedPose> want = interpolate(a, t);
        ASSERT_TRUE(got) << t_s;
        ASSERT_TRUE(want) << t_s;
        EXPECT_EQ(got->pos.lat_rad, want->pos.lat_rad) << t_s;
        EXPECT_EQ(got->pos.lon_rad, want->pos.lon_rad) << t_s;
        EXPECT_EQ(got->pos.h_m, want->pos.h_m) << t_s;
        EXPECT_EQ(got->rpy.yaw_rad, want->rpy.yaw_rad) << t_s;
        EXPECT_EQ(got->std_pos_ned_m.x(), want->std_pos_ned_m.x()) << t_s;
    }
    EXPECT_FALSE(traj.pose_at(a.front().utime - 1));
    EXPECT_FALSE(traj.pose_at(a.back().utime + 1));
    try {
        traj.pose_or_throw(a.back().utime + 500'000, "300060.5", true);
        FAIL() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_STREQ(e.what(), "time 300060.5 is outside the solution (300000.000 to 300060.000 of GPS week 2400)");
    }
}

TEST(TrajectoryReader, ASolutionWithoutEpochsSaysSo) {
    const test::TempDir dir;
    storage::Database db(dir.file("geotraj.sqlite"));
    const storage::MissionRow m = storage::MissionRepo(db).create("m", "S", kT0);
    storage::SolutionRow summary;
    summary.mission_id = m.id;
    summary.id = storage::SolutionRepo(db).store(summary, std::span<const storage::TrajectoryEpochRow>{}, {}, {});
    try {
        TrajectoryReader traj(db, summary, "m");
        FAIL() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()),
                  "solution " + std::to_string(summary.id) + " of mission 'm' has no trajectory");
    }
}

} // namespace
} // namespace geotraj::client
