// The worker's job runner on a real SQLite file: a simulated flight processed through the
// same engine call as `geotraj adjust` (stored trajectory equal to a direct run), trajectory
// chunks that each fit one datagram and reassemble to the whole trajectory, and failed jobs
// stored and published with their reason.
#include "../adjust/scenario.hpp"
#include "service/worker/job_runner.hpp"
#include "service/worker/trajectory_chunks.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "storage/statement.hpp"
#include "tests/support/processed_mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

namespace geotraj::worker {
namespace {

using service_test::TempDir;

int64_t rows_in(storage::Database &db, const std::string &table) {
    storage::Statement st = db.prepare("SELECT count(*) FROM " + table, "count the rows of " + table);
    st.step();
    return st.int64(0);
}

class WorkerJobs : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        sim::ImuSimConfig imu = sim::imu_preset("bias-only");
        imu.rate_hz = 100.0;
        sim::FlightPlan plan = test::survey_plan(240.0, 2);
        plan.line_length_m = 3000.0;
        flight_ = new test::Flight(test::simulate_flight(plan, imu, sim::DgpsSimConfig{}));
    }
    static void TearDownTestSuite() { delete flight_; }

    // A closed mission holding the flight (optionally without its DGPS) and a queued job.
    int64_t store_mission(const std::string &name, bool with_dgps, const storage::Settings &settings = {}) {
        return test::store_flight(db_, name, "SIM-" + name, *flight_, with_dgps, settings);
    }

    JobRunner runner() {
        WorkerConfig config;
        config.engine = {{"arc_length_s", "60"}, {"sensor_errors", "bias"}};
        return JobRunner(db_, config,
                         Publisher{[this](const geotraj::trajectory_t &t) { chunks_.push_back(t); },
                                   [this](const geotraj::solution_t &s) { solutions_.push_back(s); }});
    }

    static test::Flight *flight_;
    TempDir dir_;
    storage::Database db_{dir_.path() / "geotraj.sqlite"};
    std::vector<geotraj::trajectory_t> chunks_;
    std::vector<geotraj::solution_t> solutions_;
};
test::Flight *WorkerJobs::flight_ = nullptr;

TEST_F(WorkerJobs, SolvesAClosedMissionStoresItAndPublishesChunksThenTheSolution) {
    const int64_t mission_id = store_mission("ok", true);
    JobRunner r = runner();
    const auto outcome = r.run_next();
    ASSERT_TRUE(outcome);
    EXPECT_TRUE(outcome->ok);
    EXPECT_FALSE(r.run_next()); // nothing else queued

    storage::SolutionRepo solutions(db_);
    const auto row = solutions.find(outcome->solution_id);
    ASSERT_TRUE(row);
    EXPECT_EQ(row->status, storage::SolutionStatus::Ok);
    EXPECT_EQ(row->imu_samples, static_cast<int64_t>(flight_->imu.samples.size()));
    const auto epochs = solutions.epochs(outcome->solution_id);
    EXPECT_EQ(static_cast<int64_t>(epochs.size()), row->trajectory_epochs);
    EXPECT_FALSE(solutions.residuals(outcome->solution_id).empty());
    EXPECT_FALSE(solutions.sensor_errors(outcome->solution_id).empty());
    EXPECT_EQ(storage::MissionRepo(db_).get(mission_id).state, storage::MissionState::Processed);
    EXPECT_EQ(storage::JobQueue(db_).find(outcome->job_id)->state, storage::JobState::Done);

    // The same engine call on the same data, directly.
    adjust::AdjustConfig cfg;
    cfg.arc_length_s = 60.0;
    cfg.sensor_errors = nav::ImuErrorSet::Bias;
    const adjust::AdjustResult direct = adjust::run_adjustment(flight_->input(), cfg);
    ASSERT_EQ(direct.trajectory.size(), epochs.size());
    double max_diff = 0.0;
    for (size_t i = 0; i < epochs.size(); ++i) {
        EXPECT_EQ(epochs[i].utime, direct.trajectory[i].state.utime);
        max_diff = std::max(max_diff, std::abs(epochs[i].h_m - direct.trajectory[i].state.pos.h_m));
    }
    EXPECT_LT(max_diff, 1e-9);

    ASSERT_EQ(solutions_.size(), 1u);
    const geotraj::solution_t &s = solutions_[0];
    EXPECT_EQ(s.status, geotraj::solution_t::STATUS_OK);
    EXPECT_EQ(s.solution_id, outcome->solution_id);
    EXPECT_EQ(s.trajectory_epochs, static_cast<int64_t>(epochs.size()));
    EXPECT_EQ(s.chunk_count, static_cast<int32_t>(chunks_.size()));
    int64_t total = 0;
    int max_bytes = 0;
    for (size_t i = 0; i < chunks_.size(); ++i) {
        EXPECT_EQ(chunks_[i].chunk_index, static_cast<int32_t>(i));
        EXPECT_EQ(chunks_[i].chunk_count, static_cast<int32_t>(chunks_.size()));
        const int bytes = datagram_bytes("GEOTRAJ_TRAJECTORY", chunks_[i].getEncodedSize());
        EXPECT_LT(bytes, 65'000);
        max_bytes = std::max(max_bytes, bytes);
        for (int k = 0; k < chunks_[i].n; ++k) {
            EXPECT_EQ(chunks_[i].utime[static_cast<size_t>(k)], epochs[static_cast<size_t>(total + k)].utime);
        }
        total += chunks_[i].n;
    }
    EXPECT_EQ(total, static_cast<int64_t>(epochs.size()));
    std::printf("solved %lld IMU samples, %d DGPS epochs: %lld trajectory epochs, sigma0 %.3f, %d iterations, "
                "%.2f s; published in %zu chunks (largest datagram %d bytes)\n",
                static_cast<long long>(s.imu_samples), s.dgps_epochs, static_cast<long long>(s.trajectory_epochs),
                s.sigma0, s.iterations, s.processing_time_s, chunks_.size(), max_bytes);
}

// The trajectory goes to the file batch by batch while the engine writes it: when the file
// refuses a batch part-way (here a trigger standing in for a full disk, after several
// batches were committed), the job fails with SQLite's reason and nothing of the trajectory
// stays behind, neither rows nor a solution.
TEST_F(WorkerJobs, AFileThatFailsPartWayThroughTheTrajectoryLeavesNoRowOfIt) {
    const int64_t mission_id = store_mission("full", true);
    const auto &imu = flight_->imu.samples;
    const int64_t refuse_from = imu[imu.size() * 3 / 4].utime;
    db_.exec("CREATE TEMP TRIGGER disk_full BEFORE INSERT ON trajectory_epochs WHEN NEW.utime >= " +
                 std::to_string(refuse_from) + " BEGIN SELECT RAISE(ABORT, 'database or disk is full (test)'); END",
             "create the test trigger");
    WorkerConfig config;
    config.engine = {{"arc_length_s", "60"}, {"sensor_errors", "bias"}};
    config.store_batch_epochs = 1000;
    JobRunner r(db_, config,
                Publisher{[this](const geotraj::trajectory_t &t) { chunks_.push_back(t); },
                          [this](const geotraj::solution_t &s) { solutions_.push_back(s); }});
    const auto outcome = r.run_next();
    ASSERT_TRUE(outcome);
    EXPECT_FALSE(outcome->ok);
    storage::SolutionRepo solutions(db_);
    const auto stored = solutions.list(mission_id);
    ASSERT_EQ(stored.size(), 1u);
    EXPECT_EQ(stored[0].status, storage::SolutionStatus::Failed);
    EXPECT_NE(stored[0].message.find("internal error: "), std::string::npos) << stored[0].message;
    EXPECT_NE(stored[0].message.find("database or disk is full (test)"), std::string::npos) << stored[0].message;
    EXPECT_EQ(stored[0].trajectory_epochs, 0);
    EXPECT_EQ(rows_in(db_, "trajectory_epochs"), 0);
    EXPECT_EQ(rows_in(db_, "solution_drafts"), 0);
    EXPECT_EQ(storage::JobQueue(db_).find(outcome->job_id)->state, storage::JobState::Failed);
    EXPECT_EQ(storage::MissionRepo(db_).get(mission_id).state, storage::MissionState::Failed);
    EXPECT_TRUE(chunks_.empty());
    ASSERT_EQ(solutions_.size(), 1u);
    EXPECT_EQ(solutions_[0].status, geotraj::solution_t::STATUS_FAILED);

    // The same file, the trigger gone: the job run again stores the whole trajectory.
    db_.exec("DROP TRIGGER disk_full", "drop the test trigger");
    storage::JobQueue(db_).enqueue(mission_id);
    const auto again = r.run_next();
    ASSERT_TRUE(again && again->ok);
    const auto row = solutions.find(again->solution_id);
    EXPECT_GT(row->trajectory_epochs, 3000) << "several batches";
    EXPECT_EQ(rows_in(db_, "trajectory_epochs"), row->trajectory_epochs);
    EXPECT_EQ(static_cast<int64_t>(solutions.epochs(again->solution_id).size()), row->trajectory_epochs);
}

TEST_F(WorkerJobs, AMissionWithoutDgpsFailsWithItsReasonStoredAndPublished) {
    const int64_t mission_id = store_mission("no-dgps", false);
    const int64_t bad_setting = store_mission("bad-setting", true, {{"arc_length_s", "banana"}});
    JobRunner r = runner();
    for (int k = 0; k < 2; ++k) {
        const auto outcome = r.run_next();
        ASSERT_TRUE(outcome);
        EXPECT_FALSE(outcome->ok);
        const auto job = storage::JobQueue(db_).find(outcome->job_id);
        EXPECT_EQ(job->state, storage::JobState::Failed);
        EXPECT_EQ(job->solution_id, outcome->solution_id);
        const auto row = storage::SolutionRepo(db_).find(outcome->solution_id);
        ASSERT_TRUE(row);
        EXPECT_EQ(row->status, storage::SolutionStatus::Failed);
        EXPECT_EQ(row->message, job->error_message);
        std::printf("failed job %lld: %s\n", static_cast<long long>(job->id), row->message.c_str());
    }
    EXPECT_EQ(storage::MissionRepo(db_).get(mission_id).state, storage::MissionState::Failed);
    EXPECT_EQ(storage::MissionRepo(db_).get(bad_setting).state, storage::MissionState::Failed);
    ASSERT_EQ(solutions_.size(), 2u);
    EXPECT_TRUE(chunks_.empty());
    EXPECT_EQ(solutions_[0].status, geotraj::solution_t::STATUS_FAILED);
    EXPECT_EQ(solutions_[0].message, "no DGPS data: the mission has no DGPS fixes");
    EXPECT_EQ(solutions_[1].status, geotraj::solution_t::STATUS_FAILED);
    EXPECT_NE(solutions_[1].message.find("arc_length_s"), std::string::npos) << solutions_[1].message;
    EXPECT_EQ(solutions_[1].chunk_count, 0);
}

TEST(TrajectoryChunks, EachFitsOneDatagramWithALongChannelName) {
    const std::string channel(200, 'C');
    const int n = epochs_per_chunk(std::string(100, 'm'), channel, 65'000);
    std::vector<storage::TrajectoryEpochRow> epochs(static_cast<size_t>(3 * n + 1));
    for (size_t i = 0; i < epochs.size(); ++i) {
        epochs[i].utime = static_cast<int64_t>(i);
    }
    const auto chunks = trajectory_chunks(std::string(100, 'm'), 9, epochs, n);
    ASSERT_EQ(chunks.size(), 4u);
    EXPECT_EQ(chunks[3].n, 1);
    EXPECT_LT(datagram_bytes(channel, chunks[0].getEncodedSize()), 65'000);
    // one epoch more would not fit
    auto bigger = trajectory_chunks(std::string(100, 'm'), 9, epochs, n + 1);
    EXPECT_GE(datagram_bytes(channel, bigger[0].getEncodedSize()), 65'000 - 1);
    EXPECT_THROW(epochs_per_chunk("m", channel, 300), std::invalid_argument);
}

} // namespace
} // namespace geotraj::worker

namespace geotraj::worker {
namespace {

// Samples the recorder found missing by sequence number are stored with the mission and
// the solution says how many were lost.
TEST_F(WorkerJobs, TheSolutionSaysHowManySamplesTheRecordingLost) {
    const int64_t id = store_mission("lossy", true);
    storage::MissionRepo(db_).add_missing_by_seq(id, 12, 1);
    storage::MissionRepo(db_).add_missing_by_seq(id, 3, 0);
    const auto m = storage::MissionRepo(db_).get(id);
    EXPECT_EQ(m.imu_missing_by_seq, 15);
    EXPECT_EQ(m.dgps_missing_by_seq, 1);
    JobRunner r = runner();
    const auto outcome = r.run_next();
    ASSERT_TRUE(outcome && outcome->ok);
    const auto row = storage::SolutionRepo(db_).find(outcome->solution_id);
    ASSERT_TRUE(row);
    EXPECT_NE(row->message.find("the recording lost 15 IMU samples and 1 DGPS fixes (sequence gaps)"),
              std::string::npos)
        << row->message;
    ASSERT_EQ(solutions_.size(), 1u);
    EXPECT_EQ(solutions_[0].message, row->message);
}

// What the engine found in the input is stored with the solution: a 3-s IMU dropout (a new
// arc), a bridged one and two DGPS records without a position.
TEST_F(WorkerJobs, TheStoredSolutionSaysWhatTheInputHeld) {
    test::Flight f = *flight_;
    auto &imu = f.imu.samples;
    const int64_t before = imu[10000].utime, after = imu[10301].utime;
    imu.erase(imu.begin() + 10001, imu.begin() + 10301);
    imu.erase(imu.begin() + 5001, imu.begin() + 5011);
    f.dgps.fixes[40].fix_type = 0; // FIX_NONE
    f.dgps.fixes[41].fix_type = 0;
    test::store_flight(db_, "dropouts", "SIM-dropouts", f, true, {});
    JobRunner r = runner();
    const auto outcome = r.run_next();
    ASSERT_TRUE(outcome && outcome->ok);
    const auto row = storage::SolutionRepo(db_).find(outcome->solution_id);
    ASSERT_TRUE(row && row->input);
    EXPECT_EQ(row->input->imu_gaps_bridged, 1);
    EXPECT_EQ(row->input->imu_gap_breaks, 1);
    EXPECT_NEAR(row->input->imu_gap_longest_s, 3.0, 1e-9);
    EXPECT_NEAR(row->input->imu_gap_total_s, 3.1, 1e-9);
    EXPECT_EQ(row->input->dgps_no_position, 2);
    EXPECT_EQ(row->input->dgps_fixed + row->input->dgps_outside_imu, static_cast<int64_t>(f.dgps.fixes.size()) - 2);
    EXPECT_EQ(row->imu_missing, 10);
    for (const auto &e : storage::SolutionRepo(db_).epochs(outcome->solution_id)) {
        EXPECT_FALSE(e.utime > before && e.utime < after - 10'000) << e.utime;
    }
}

} // namespace
} // namespace geotraj::worker

namespace geotraj::worker {
namespace {

// A mission recorded in the IMU's own axes (turned in its box) with the mounting among its
// settings: the worker applies it on input, and stores the solution of the body-frame data.
TEST_F(WorkerJobs, AMissionInTheSensorsAxesIsMountedByItsSettings) {
    // (the noise model as set: its estimate stops at a tolerance far above rounding)
    const storage::Settings mounting = {
        {"imu_axes", "-y,-x,-z"}, {"imu_mounting_deg", "1.5,-2,3"}, {"noise_model", "fixed"}};
    adjust::AdjustConfig cfg;
    for (const auto &[key, value] : mounting) {
        adjust::apply_setting(cfg, key, value);
    }
    const Eigen::Matrix3d C_bs = adjust::sensor_to_body(cfg.imu_mounting).transpose();
    test::Flight turned = *flight_;
    for (nav::ImuSample &s : turned.imu.samples) {
        s.dtheta_b = C_bs * s.dtheta_b;
        s.dvel_b = C_bs * s.dvel_b;
    }
    const int64_t body_id = store_mission("body", true, {{"noise_model", "fixed"}});
    const int64_t sensor_id = test::store_flight(db_, "turned", "SIM-turned", turned, true, mounting);
    JobRunner r = runner();
    std::map<int64_t, int64_t> solution_of; // mission -> solution
    while (const auto outcome = r.run_next()) {
        ASSERT_TRUE(outcome->ok);
        solution_of[storage::JobQueue(db_).find(outcome->job_id)->mission_id] = outcome->solution_id;
    }
    storage::SolutionRepo solutions(db_);
    const auto body = solutions.epochs(solution_of.at(body_id));
    const auto mounted = solutions.epochs(solution_of.at(sensor_id));
    ASSERT_EQ(mounted.size(), body.size());
    double max_dh = 0.0, max_dyaw = 0.0;
    for (std::size_t i = 0; i < body.size(); ++i) {
        max_dh = std::max(max_dh, std::abs(mounted[i].h_m - body[i].h_m));
        max_dyaw = std::max(max_dyaw, std::abs(std::remainder(mounted[i].rpy_rad[2] - body[i].rpy_rad[2], 2 * M_PI)));
    }
    std::printf("worker: turned IMU with mounting settings vs body frame: heights within %.3g m, yaw within %.3g rad\n",
                max_dh, max_dyaw);
    EXPECT_LT(max_dh, 1e-6);
    EXPECT_LT(max_dyaw, 1e-9); // not applied, it would be the sensor's yaw, 90 deg off
}

} // namespace
} // namespace geotraj::worker
