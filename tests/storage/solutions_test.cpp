// Solutions: stored whole or not at all, read back by parts and time ranges.
#include "storage_test_util.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <span>

namespace geotraj::storage {
namespace {

using test::kImuPeriodUs;
using test::kT0;
using test::raw_int;
using test::StorageTest;

TrajectoryEpochRow epoch(int64_t i) {
    const double x = static_cast<double>(i);
    return TrajectoryEpochRow{
        kT0 + i * kImuPeriodUs, 0.8377580409572781 + 1e-9 * x, 0.174532925199433 + 2e-9 * x,
        1500.0 + 1e-3 * x,      {60.0, 0.5 + 1e-4 * x, -0.1},  {0.01, -0.02, 1.5707963 + 1e-6 * x},
        {0.02, 0.021, 0.05},    {0.003, 0.003, 0.004},         {1e-4, 1.1e-4, 5e-4}};
}

class SolutionsTest : public StorageTest {
protected:
    SolutionsTest() {
        db_.set_clock([this] { return now_; });
        mission_ = MissionRepo(db_).create("flight1", "D-GEOT", kT0).id;
        job_ = JobQueue(db_).enqueue(mission_).id;
    }

    SolutionRow summary() const {
        SolutionRow s;
        s.mission_id = mission_;
        s.job_id = job_;
        s.status = SolutionStatus::Ok;
        s.message = "bridged 12 missing IMU samples in 3 gaps (first at 151631.2 s)";
        s.imu_samples = 720'000;
        s.imu_missing = 12;
        s.dgps_epochs = 3600;
        s.dgps_rejected = 4;
        s.iterations = 5;
        s.converged = true;
        s.sigma0 = 1.0432;
        s.global_test_passed = true;
        s.residual_rms_ned_m = {0.011, 0.012, 0.031};
        s.lever_arm_m = {0.12, -0.40, -1.05};
        s.processing_time_s = 42.5;
        s.input = SolutionInputRow{3, 1, 2.5, 2.62, -41.5, true, 3400, 180, 12, 4, 7, 2};
        return s;
    }

    std::vector<DgpsResidualRow> residuals(int n) const {
        std::vector<DgpsResidualRow> out;
        for (int64_t i = 0; i < n; ++i) {
            const double x = static_cast<double>(i);
            out.push_back({kT0 + i * 1'000'000, {0.01 * x, -0.002, 0.03}, {0.5, -1.2, 3.9 + x}, i % 7 == 3});
        }
        return out;
    }

    int64_t now_ = 1'500'000'000'000'000;
    Database db_{db_path_};
    SolutionRepo solutions_{db_};
    int64_t mission_ = 0;
    int64_t job_ = 0;
};

TEST_F(SolutionsTest, RoundTripOfEveryPart) {
    std::vector<TrajectoryEpochRow> epochs;
    for (int64_t i = 0; i < 2000; ++i) {
        epochs.push_back(epoch(i));
    }
    const auto res = residuals(10);
    // Not alphabetical: the order stored is the order read.
    const std::vector<SensorErrorRow> errors = {{"accel_bias_x", 1.2e-3, 4e-5, "m/s^2"},
                                                {"accel_bias_y", -3e-4, 4e-5, "m/s^2"},
                                                {"gyro_bias_z", 2.4e-6, 1e-7, "rad/s"},
                                                {"accel_scale_x", 1.5e-4, 2e-5, "1"}};
    SolutionRow in = summary();
    in.trajectory_epochs = 99; // set by store() to what was stored
    const int64_t id = solutions_.store(in, epochs, res, errors);

    SolutionRow expected = summary();
    expected.id = id;
    expected.created_utime = now_;
    expected.trajectory_epochs = 2000;
    EXPECT_EQ(solutions_.find(id), expected);
    EXPECT_EQ(solutions_.epochs(id), epochs);
    EXPECT_EQ(solutions_.residuals(id), res);
    EXPECT_EQ(solutions_.sensor_errors(id), errors);
    ASSERT_EQ(solutions_.list(mission_).size(), 1u);
    EXPECT_EQ(solutions_.list(mission_)[0], expected);
    EXPECT_FALSE(solutions_.find(id + 1).has_value());
}

TEST_F(SolutionsTest, UnknownValuesRoundTripAsNaNAndNullopt) {
    SolutionRow s;
    s.mission_id = mission_;
    s.status = SolutionStatus::Failed;
    s.message = "no DGPS fixes in the mission";
    s.sigma0 = NAN;
    s.residual_rms_ned_m = {NAN, NAN, NAN};
    s.lever_arm_m = {NAN, 0.0, NAN};
    s.processing_time_s = 0.25;
    TrajectoryEpochRow e = epoch(0);
    e.std_rpy_rad = {NAN, NAN, NAN}; // covariances not computed
    const std::vector<SensorErrorRow> errors = {{"gyro_scale_x", 1e-5, NAN, "1"}};
    const int64_t id = solutions_.store(s, std::vector{e}, {}, errors);
    const SolutionRow back = *solutions_.find(id);
    EXPECT_EQ(back.status, SolutionStatus::Failed);
    EXPECT_EQ(back.message, s.message);
    EXPECT_FALSE(back.job_id.has_value());
    EXPECT_FALSE(back.global_test_passed.has_value());
    EXPECT_TRUE(std::isnan(back.sigma0));
    EXPECT_TRUE(std::isnan(back.residual_rms_ned_m[1]));
    EXPECT_TRUE(std::isnan(back.lever_arm_m[2]));
    EXPECT_EQ(back.lever_arm_m[1], 0.0);
    EXPECT_EQ(back.processing_time_s, 0.25);
    EXPECT_FALSE(back.input.has_value());
    EXPECT_TRUE(std::isnan(solutions_.epochs(id).at(0).std_rpy_rad[0]));
    EXPECT_EQ(solutions_.epochs(id).at(0).h_m, e.h_m);
    EXPECT_TRUE(std::isnan(solutions_.sensor_errors(id).at(0).std));
}

TEST_F(SolutionsTest, AnExceptionHalfwayLeavesNoPartialSolution) {
    const std::vector<SensorErrorRow> errors = {{"accel_bias_x", 1e-3, 1e-4, "m/s^2"}};
    solutions_.store(summary(), std::vector{epoch(0), epoch(1)}, residuals(2), errors);
    const int64_t epochs_before = raw_int(db_path_, "SELECT count(*) FROM trajectory_epochs");
    int64_t produced = 0;
    const EpochSource dies_halfway = [&](TrajectoryEpochRow &e) {
        if (produced == 50'000) {
            throw std::runtime_error("worker killed while storing");
        }
        e = epoch(produced++);
        return true;
    };
    try {
        solutions_.store(summary(), dies_halfway, residuals(100), errors);
        FAIL() << "store() swallowed the exception";
    } catch (const std::runtime_error &e) {
        EXPECT_STREQ(e.what(), "worker killed while storing") << "the source's exception comes out unchanged";
    }
    EXPECT_EQ(produced, 50'000);
    EXPECT_EQ(solutions_.list(mission_).size(), 1u);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM solutions"), 1);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM trajectory_epochs"), epochs_before);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM dgps_residuals"), 2);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM sensor_errors"), 1);
    EXPECT_TRUE(db_.quick_check().ok);
    // The connection is usable afterwards.
    const int64_t id = solutions_.store(summary(), std::vector{epoch(5)}, {}, {});
    EXPECT_EQ(solutions_.find(id)->trajectory_epochs, 1);
}

TEST_F(SolutionsTest, AnSqliteErrorHalfwayLeavesNoPartialSolution) {
    std::vector<TrajectoryEpochRow> epochs = {epoch(0), epoch(1), epoch(2), epoch(2)};
    try {
        solutions_.store(summary(), epochs, {}, {});
        FAIL() << "two epochs at one time were accepted";
    } catch (const Error &e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("store trajectory epoch at utime " + std::to_string(epoch(2).utime)), std::string::npos)
            << msg;
        EXPECT_NE(msg.find("UNIQUE constraint failed"), std::string::npos) << msg;
    }
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM solutions"), 0);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM trajectory_epochs"), 0);

    SolutionRow orphan = summary();
    orphan.mission_id = mission_ + 50;
    EXPECT_THROW(solutions_.store(orphan, std::vector{epoch(0)}, {}, {}), Error);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM trajectory_epochs"), 0);
}

// A solution stored in batches (the worker's long trajectories): invisible until finished,
// then the same as one stored whole; a draft that is discarded, or left by a crash and
// discarded at the next start, leaves no row behind.
TEST_F(SolutionsTest, ADraftIsNoSolutionUntilFinishedAndLeavesNothingWhenDiscarded) {
    const int64_t earlier = solutions_.store(summary(), std::vector{epoch(0)}, {}, {});
    const int64_t draft = solutions_.begin_draft(mission_, job_);
    std::vector<TrajectoryEpochRow> epochs;
    for (int64_t i = 0; i < 2500; ++i) {
        epochs.push_back(epoch(i));
    }
    const std::span<const TrajectoryEpochRow> all(epochs);
    solutions_.append_epochs(draft, all.first(1000));
    solutions_.append_epochs(draft, all.subspan(1000, 1000));
    // Between two batches another connection sees the earlier solution only.
    {
        Database reader(db_path_, OpenMode::ReadOnly);
        EXPECT_FALSE(SolutionRepo(reader).find(draft));
        ASSERT_EQ(SolutionRepo(reader).list(mission_).size(), 1u);
        const auto m = MissionRepo(reader).summary(mission_);
        EXPECT_EQ(m->latest_solution_id, earlier);
        EXPECT_EQ(m->latest_ok_solution_id, earlier);
    }
    solutions_.append_epochs(draft, all.subspan(2000));
    // Two epochs at one time are refused like in store(), and the batch leaves nothing.
    EXPECT_THROW(solutions_.append_epochs(draft, std::vector{epoch(3000), epoch(3000)}), Error);
    const auto res = residuals(10);
    const std::vector<SensorErrorRow> errors = {{"gyro_bias_z", 2.4e-6, 1e-7, "rad/s"}};
    EXPECT_EQ(solutions_.finish_draft(draft, summary(), res, errors), 2500);

    SolutionRow expected = summary();
    expected.id = draft;
    expected.created_utime = now_;
    expected.trajectory_epochs = 2500;
    EXPECT_EQ(solutions_.find(draft), expected);
    EXPECT_EQ(solutions_.epochs(draft), epochs);
    EXPECT_EQ(solutions_.residuals(draft), res);
    EXPECT_EQ(solutions_.sensor_errors(draft), errors);
    EXPECT_EQ(MissionRepo(db_).summary(mission_)->latest_solution_id, draft);
    EXPECT_FALSE(solutions_.discard_draft(draft)) << "a finished solution is no draft";
    EXPECT_THROW(solutions_.append_epochs(draft, std::vector{epoch(4000)}), Error);
    EXPECT_EQ(solutions_.find(draft)->trajectory_epochs, 2500);

    // Discarded, one at a time or all that a crash left.
    const int64_t dropped = solutions_.begin_draft(mission_, job_);
    solutions_.append_epochs(dropped, all.first(700));
    SolutionRow elsewhere = summary();
    elsewhere.mission_id = MissionRepo(db_).create("flight2", "D-GEOU", kT0).id;
    EXPECT_THROW(solutions_.finish_draft(dropped, elsewhere, {}, {}), Error) << "a summary of another mission";
    EXPECT_TRUE(solutions_.discard_draft(dropped, 64)); // 11 batches and the row
    for (int k = 0; k < 2; ++k) {
        solutions_.append_epochs(solutions_.begin_draft(mission_, std::nullopt), all.first(300));
    }
    EXPECT_EQ(solutions_.discard_drafts(), 2);
    EXPECT_EQ(solutions_.discard_drafts(), 0);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM solutions"), 2);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM solution_drafts"), 0);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM trajectory_epochs"), 2501);
    EXPECT_TRUE(db_.quick_check().ok);
}

TEST_F(SolutionsTest, TimeRangeQueriesReturnExactlyTheEpochsInRange) {
    std::vector<TrajectoryEpochRow> epochs;
    for (int64_t i = 0; i < 10'000; ++i) {
        epochs.push_back(epoch(i));
    }
    const int64_t id = solutions_.store(summary(), epochs, residuals(50), {});
    const int64_t other = solutions_.store(summary(), epochs, residuals(50), {});

    const auto part = solutions_.epochs(id, TimeRange::between(epoch(2500).utime, epoch(7500).utime));
    ASSERT_EQ(part.size(), 5000u);
    EXPECT_EQ(part.front(), epoch(2500));
    EXPECT_EQ(part.back(), epoch(7499));
    EXPECT_EQ(solutions_.epochs(id, TimeRange{epoch(9999).utime}).size(), 1u);
    EXPECT_EQ(solutions_.epochs(id, TimeRange::between(epoch(3).utime + 1, epoch(4).utime)).size(), 0u);

    // the span of a range, without reading the epochs
    EXPECT_EQ(solutions_.epoch_span(id), (EpochSpan{epoch(0).utime, epoch(9999).utime, 10'000}));
    EXPECT_EQ(solutions_.epoch_span(id, TimeRange::between(epoch(2500).utime, epoch(7500).utime)),
              (EpochSpan{epoch(2500).utime, epoch(7499).utime, 5000}));
    EXPECT_EQ(solutions_.epoch_span(id, TimeRange::between(epoch(3).utime + 1, epoch(4).utime)), std::nullopt);
    EXPECT_EQ(solutions_.epoch_span(id + other), std::nullopt);

    int64_t n = 0;
    int64_t last = 0;
    solutions_.for_each_epoch(other, TimeRange::all(), [&](const TrajectoryEpochRow &e) {
        EXPECT_GT(e.utime, last);
        last = e.utime;
        ++n;
    });
    EXPECT_EQ(n, 10'000);

    const auto res = solutions_.residuals(id, TimeRange::between(kT0 + 10'000'000, kT0 + 20'000'000));
    ASSERT_EQ(res.size(), 10u);
    EXPECT_EQ(res.front().utime, kT0 + 10'000'000);
    EXPECT_EQ(res.back().utime, kT0 + 19'000'000);
}

TEST_F(SolutionsTest, EpochsCanBeStreamedFromAReadOnlyClient) {
    std::vector<TrajectoryEpochRow> epochs;
    for (int64_t i = 0; i < 100; ++i) {
        epochs.push_back(epoch(i));
    }
    const int64_t id = solutions_.store(summary(), epochs, {}, {});
    auto client = Database::open_readonly(db_path_);
    SolutionRepo repo(client);
    EpochCursor cursor = repo.epochs_cursor(id, TimeRange{epoch(90).utime});
    TrajectoryEpochRow e;
    int n = 0;
    while (cursor.next(e)) {
        EXPECT_EQ(e, epoch(90 + n));
        ++n;
    }
    EXPECT_EQ(n, 10);
}

} // namespace
} // namespace geotraj::storage
