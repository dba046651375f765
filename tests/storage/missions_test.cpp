// Missions: creation, look-up, listing with what they hold, state changes, restart.
#include "storage_test_util.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_writer.hpp"
#include "storage/solution_repo.hpp"

#include <gtest/gtest.h>

namespace geotraj::storage {
namespace {

using test::kT0;
using test::StorageTest;

class MissionsTest : public StorageTest {
protected:
    MissionsTest() {
        db_.set_clock([this] { return now_; });
    }
    int64_t now_ = 1'500'000'000'000'000;
    Database db_{db_path_};
    MissionRepo missions_{db_};
};

TEST_F(MissionsTest, RoundTrip) {
    const Settings settings = {{"lever_arm_m", "0.12,-0.40,-1.05"}, {"arc_length_s", "120"}};
    const MissionRow created = missions_.create("2026-12-14_D-GEOT_flight1", "D-GEOT", kT0, settings);
    EXPECT_GT(created.id, 0);
    EXPECT_EQ(created.state, MissionState::Recording);
    EXPECT_EQ(created.created_utime, now_);
    EXPECT_EQ(created.updated_utime, now_);
    EXPECT_FALSE(created.closed_utime.has_value());

    EXPECT_EQ(missions_.find(created.id), created);
    EXPECT_EQ(missions_.find_by_name("2026-12-14_D-GEOT_flight1"), created);
    EXPECT_EQ(missions_.get(created.id), created);
    EXPECT_EQ(missions_.settings(created.id), settings);
    EXPECT_FALSE(missions_.find_by_name("no such flight").has_value());
    EXPECT_FALSE(missions_.find(created.id + 1).has_value());

    missions_.set_setting(created.id, "arc_length_s", "60");
    EXPECT_EQ(missions_.settings(created.id).at("arc_length_s"), "60");

    now_ += 10;
    ASSERT_TRUE(missions_.close(created.id, kT0 + 3'600'000'000));
    const MissionRow closed = missions_.get(created.id);
    EXPECT_EQ(closed.state, MissionState::Closed);
    EXPECT_EQ(closed.closed_utime, kT0 + 3'600'000'000);
    EXPECT_EQ(closed.updated_utime, now_);
    EXPECT_EQ(closed.created_utime, created.created_utime);
    EXPECT_FALSE(missions_.close(created.id, kT0 + 3'700'000'000)) << "a second close changes nothing";
    EXPECT_EQ(missions_.get(created.id).closed_utime, kT0 + 3'600'000'000);

    for (MissionState s : {MissionState::Processing, MissionState::Processed, MissionState::Failed}) {
        missions_.set_state(created.id, s);
        EXPECT_EQ(missions_.get(created.id).state, s);
    }
}

TEST_F(MissionsTest, DuplicateNameFailsClearly) {
    missions_.create("flight1", "D-GEOT", kT0);
    missions_.close(missions_.find_by_name("flight1")->id, kT0 + 1);
    try {
        missions_.create("flight1", "D-OTHR", kT0 + 2);
        FAIL() << "a duplicate name was accepted";
    } catch (const Error &e) {
        EXPECT_EQ(std::string(e.what()), "mission 'flight1' already exists in " + db_path_.string());
    }
    EXPECT_EQ(missions_.list().size(), 1u);
}

TEST_F(MissionsTest, ASourceRecordsOneMissionAtATime) {
    missions_.create("flight1", "D-GEOT", kT0);
    try {
        missions_.create("flight2", "D-GEOT", kT0 + 1);
        FAIL() << "a second recording mission of one source was accepted";
    } catch (const Error &e) {
        EXPECT_NE(std::string(e.what()).find("source 'D-GEOT' is already recording mission 'flight1'"),
                  std::string::npos)
            << e.what();
    }
    missions_.create("other", "D-OTHR", kT0 + 2); // another platform is fine
    missions_.close(missions_.find_by_name("flight1")->id, kT0 + 3, MissionState::Aborted);
    EXPECT_EQ(missions_.find_by_name("flight1")->state, MissionState::Aborted);
    EXPECT_NO_THROW(missions_.create("flight2", "D-GEOT", kT0 + 4));
    EXPECT_EQ(missions_.recording_of("D-GEOT")->name, "flight2");
}

TEST_F(MissionsTest, RecordingMissionsAreFoundAfterARestart) {
    const auto a = missions_.create("a", "P1", kT0);
    missions_.create("b", "P2", kT0 + 1);
    const auto c = missions_.create("c", "P3", kT0 + 2);
    missions_.close(missions_.find_by_name("b")->id, kT0 + 5);

    Database reopened(db_path_);
    MissionRepo repo(reopened);
    const auto open = repo.recording();
    ASSERT_EQ(open.size(), 2u);
    EXPECT_EQ(open[0], a);
    EXPECT_EQ(open[1], c);
    EXPECT_EQ(repo.recording_of("P3"), c);
    EXPECT_FALSE(repo.recording_of("P2").has_value());
}

TEST_F(MissionsTest, ListShowsCountsTimesAndLatestSolutions) {
    const auto a = missions_.create("a", "P1", kT0);
    const auto b = missions_.create("b", "P2", kT0 + 1);
    const auto empty = missions_.create("empty", "P3", kT0 + 2);
    SampleWriter w(db_);
    for (int64_t i = 0; i < 1000; ++i) {
        w.add(test::imu_sample(a.id, i));
    }
    for (int64_t i = 0; i < 5; ++i) {
        w.add(test::dgps_fix(a.id, i));
    }
    for (int64_t i = 100; i < 150; ++i) {
        w.add(test::imu_sample(b.id, i));
    }
    w.flush();
    SolutionRepo solutions(db_);
    SolutionRow ok;
    ok.mission_id = a.id;
    const int64_t ok_id = solutions.store(ok, std::span<const TrajectoryEpochRow>{}, {}, {});
    SolutionRow failed;
    failed.mission_id = a.id;
    failed.status = SolutionStatus::Failed;
    const int64_t failed_id = solutions.store(failed, std::span<const TrajectoryEpochRow>{}, {}, {});

    const auto list = missions_.list();
    ASSERT_EQ(list.size(), 3u);
    EXPECT_EQ(list[0].mission, a);
    EXPECT_EQ(list[0].imu_count, 1000);
    EXPECT_EQ(list[0].dgps_count, 5);
    EXPECT_EQ(list[0].first_imu_utime, kT0);
    EXPECT_EQ(list[0].last_imu_utime, kT0 + 999 * test::kImuPeriodUs);
    EXPECT_EQ(list[0].first_dgps_utime, kT0);
    EXPECT_EQ(list[0].last_dgps_utime, kT0 + 4'000'000);
    EXPECT_EQ(list[0].first_sample_utime(), kT0);
    EXPECT_EQ(list[0].last_sample_utime(), kT0 + 4'995'000);
    EXPECT_EQ(list[0].latest_solution_id, failed_id);
    EXPECT_EQ(list[0].latest_ok_solution_id, ok_id);

    EXPECT_EQ(list[1].mission.id, b.id);
    EXPECT_EQ(list[1].imu_count, 50);
    EXPECT_EQ(list[1].dgps_count, 0);
    EXPECT_EQ(list[1].first_imu_utime, kT0 + 100 * test::kImuPeriodUs);
    EXPECT_FALSE(list[1].first_dgps_utime.has_value());
    EXPECT_FALSE(list[1].latest_solution_id.has_value());

    EXPECT_EQ(list[2].mission.id, empty.id);
    EXPECT_EQ(list[2].imu_count, 0);
    EXPECT_FALSE(list[2].first_sample_utime().has_value());
    EXPECT_FALSE(list[2].last_sample_utime().has_value());

    EXPECT_EQ(missions_.summary(b.id)->imu_count, 50);
    EXPECT_FALSE(missions_.summary(9999).has_value());
}

TEST_F(MissionsTest, LastActivityIsTheLatestOfOpenCloseAndSamples) {
    const auto m = missions_.create("a", "P1", kT0);
    EXPECT_EQ(missions_.last_activity_utime(m.id), kT0);
    SampleWriter w(db_);
    w.add(test::imu_sample(m.id, 10));
    w.add(test::dgps_fix(m.id, 3)); // kT0 + 3 s, later than the IMU sample
    w.flush();
    EXPECT_EQ(missions_.last_activity_utime(m.id), kT0 + 3'000'000);
    missions_.close(m.id, kT0 + 10'000'000);
    EXPECT_EQ(missions_.last_activity_utime(m.id), kT0 + 10'000'000);
    EXPECT_FALSE(missions_.last_activity_utime(m.id + 1).has_value());
}

TEST_F(MissionsTest, ChangingAMissingMissionFails) {
    EXPECT_THROW(missions_.set_state(42, MissionState::Closed), Error);
    EXPECT_THROW(missions_.close(42, kT0), Error);
    EXPECT_THROW(missions_.get(42), Error);
    EXPECT_THROW(missions_.create("", "P1", kT0), Error) << "an empty name is refused by the schema";
}

} // namespace
} // namespace geotraj::storage
