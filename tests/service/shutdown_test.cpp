// geotrajd and a job in progress: SIGTERM cancels the job (nothing of it stored, the job
// queued again) and geotrajd exits 0; the restart runs the job and stores its solution once.
// A real storage error after the claim (another connection holding the write lock longer
// than the busy timeout) ends the job failed with the reason instead of leaving it running.
//
// The mission is stored into the file before geotrajd starts (the recording path has its
// own tests): a navigation-grade flight at 200 Hz, closed, with a queued job.
#include "daemon_process.hpp"
#include "geotrajd_fixture.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "storage/transaction.hpp"
#include "tests/support/processed_mission.hpp"

#include <geotraj/solution_t.hpp>

#include <gtest/gtest.h>

#include <cstdio>

namespace geotraj::service_test {
namespace {

using namespace std::chrono_literals;

// Stores the flight as a closed mission with a queued job; returns the mission id.
int64_t store_closed_mission(const std::filesystem::path &db_path, const std::string &name,
                             const test::Flight &flight) {
    storage::Database db(db_path);
    return test::store_flight(db, name, "SHUT", flight);
}

// A navigation-grade flight at 200 Hz of the given length.
test::Flight navigation_flight(double duration_s) {
    sim::ImuSimConfig imu = sim::imu_preset("navigation");
    imu.rate_hz = 200.0;
    return test::simulate_flight(test::survey_plan(duration_s, 3), imu, sim::DgpsSimConfig{});
}

class Shutdown : public GeotrajdFixture {
protected:
    bool job_running(std::chrono::milliseconds timeout) {
        return status_becomes([&](const geotraj::status_t &s) { return s.jobs_running == 1; }, timeout);
    }
};

TEST_F(Shutdown, SigtermDuringAJobStoresNothingAndTheRestartRunsTheJobOnce) {
    // half an hour, so that a second into the job is well inside the adjustment
    const int64_t mission_id = store_closed_mission(db_path_, "long-job", navigation_flight(1800.0));
    auto daemon = start();
    ASSERT_TRUE(job_running(10s)) << "the worker did not take the job";
    std::this_thread::sleep_for(1s); // well inside the adjustment (the job takes several seconds)
    ASSERT_EQ(status_.latest()->jobs_running, 1) << "the job ended within a second: too short for this test";
    const auto t_term = std::chrono::steady_clock::now();
    EXPECT_EQ(daemon->stop(SIGTERM), 0);
    const double exit_s = seconds_since(t_term);
    {
        storage::Database db(db_path_, storage::OpenMode::ReadOnly);
        EXPECT_TRUE(storage::SolutionRepo(db).list(mission_id).empty()) << "a solution of the cancelled job";
        const auto jobs = storage::JobQueue(db).jobs_of(mission_id);
        ASSERT_EQ(jobs.size(), 1u);
        EXPECT_EQ(jobs[0].state, storage::JobState::Queued);
        EXPECT_EQ(jobs[0].attempts, 1);
        EXPECT_FALSE(jobs[0].started_utime.has_value());
        EXPECT_FALSE(jobs[0].solution_id.has_value());
        EXPECT_EQ(storage::MissionRepo(db).get(mission_id).state, storage::MissionState::Closed);
    }
    EXPECT_NE(read_text(log_path_).find("cancelled"), std::string::npos);

    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    const auto t_restart = std::chrono::steady_clock::now();
    daemon = start();
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 1; }, 100s)) << "no solution after the restart";
    const double job_s = seconds_since(t_restart);
    ASSERT_TRUE(status_becomes(
        [&](const geotraj::status_t &s) { return s.jobs_done == 1 && s.jobs_running == 0 && s.jobs_queued == 0; }, 5s));
    EXPECT_EQ(daemon->stop(SIGTERM), 0);
    std::printf("SIGTERM during the job: geotrajd exited 0 after %.2f s with the job queued again; the restart "
                "solved it in %.1f s (start to solution_t)\n",
                exit_s, job_s);

    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    const auto stored = storage::SolutionRepo(db).list(mission_id);
    ASSERT_EQ(stored.size(), 1u) << "the solution must be stored exactly once";
    EXPECT_EQ(stored[0].status, storage::SolutionStatus::Ok);
    EXPECT_EQ(stored[0].id, solutions.messages()[0].solution_id);
    EXPECT_EQ(solutions.messages()[0].status, geotraj::solution_t::STATUS_OK);
    const auto jobs = storage::JobQueue(db).jobs_of(mission_id);
    ASSERT_EQ(jobs.size(), 1u);
    EXPECT_EQ(jobs[0].state, storage::JobState::Done);
    EXPECT_EQ(jobs[0].attempts, 2);
    EXPECT_EQ(jobs[0].solution_id, stored[0].id);
    EXPECT_EQ(storage::MissionRepo(db).get(mission_id).state, storage::MissionState::Processed);
}

TEST_F(Shutdown, AStorageErrorAfterTheClaimEndsTheJobFailedWithItsReason) {
    const int64_t mission_id = store_closed_mission(db_path_, "locked-out", navigation_flight(600.0));
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    auto daemon = start();
    ASSERT_TRUE(job_running(10s)) << "the worker did not take the job";
    // Another connection takes the write lock and keeps it past geotrajd's busy timeout
    // (10 s): the worker cannot store the job's result and gets SQLITE_BUSY.
    const auto t_lock = std::chrono::steady_clock::now();
    {
        storage::Database other(db_path_);
        storage::Transaction hold(other);
        ASSERT_TRUE(wait_until([&] { return read_text(log_path_).find("internal error") != std::string::npos; }, 60s))
            << "the worker did not run into the lock";
    } // released (rolled back): marking the job failed can go through now
    const double held_s = seconds_since(t_lock);
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 1; }, 20s)) << "no failed solution_t";
    ASSERT_TRUE(
        status_becomes([&](const geotraj::status_t &s) { return s.jobs_failed == 1 && s.jobs_running == 0; }, 5s));
    EXPECT_TRUE(daemon->running()) << "geotrajd must keep running";
    EXPECT_EQ(daemon->stop(SIGTERM), 0);

    const geotraj::solution_t published = solutions.messages()[0];
    EXPECT_EQ(published.status, geotraj::solution_t::STATUS_FAILED);
    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    const auto jobs = storage::JobQueue(db).jobs_of(mission_id);
    ASSERT_EQ(jobs.size(), 1u);
    EXPECT_EQ(jobs[0].state, storage::JobState::Failed);
    EXPECT_EQ(jobs[0].error_message.rfind("internal error: ", 0), 0u) << jobs[0].error_message;
    EXPECT_NE(jobs[0].error_message.find("database is locked"), std::string::npos) << jobs[0].error_message;
    EXPECT_EQ(published.message, jobs[0].error_message);
    const auto stored = storage::SolutionRepo(db).list(mission_id);
    ASSERT_EQ(stored.size(), 1u);
    EXPECT_EQ(stored[0].status, storage::SolutionStatus::Failed);
    EXPECT_EQ(stored[0].message, jobs[0].error_message);
    EXPECT_EQ(storage::SolutionRepo(db).epochs(stored[0].id).size(), 0u) << "no half-written trajectory";
    EXPECT_EQ(storage::MissionRepo(db).get(mission_id).state, storage::MissionState::Failed);
    std::printf("write lock held for %.1f s by another connection: the job ended failed: %s\n", held_s,
                jobs[0].error_message.c_str());
}

} // namespace
} // namespace geotraj::service_test
