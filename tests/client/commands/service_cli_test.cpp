// `geotraj status` and `geotraj process` against a real geotrajd over LCM (inside a private
// network namespace): the heartbeat printed, a reprocess request with other settings giving
// a second solution while the first is kept, and the messages when geotrajd is not there.
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "tests/service/daemon_process.hpp"
#include "tests/support/command_run.hpp"
#include "tests/support/processed_mission.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>

namespace geotraj {
namespace {

using namespace std::chrono_literals;

class ServiceCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() { flight_ = new test::Flight(test::short_survey_flight(180.0, 100.0)); }
    static void TearDownTestSuite() { delete flight_; }

    void SetUp() override {
        storage::Database db(db_path_);
        mission_id_ = test::store_flight(db, "flight-1", "SIM1", *flight_);
        const auto outcomes = test::run_queued_jobs(db);
        ASSERT_EQ(outcomes.size(), 1U);
        ASSERT_TRUE(outcomes[0].ok);
        first_solution_ = outcomes[0].solution_id;
        storage::MissionRepo(db).create("still-recording", "SIM2", flight_->imu.samples.front().utime);
        write_config();
    }
    // geotrajd's config; `recorder` adds keys of its recorder section (indented, one per line).
    void write_config(const std::string &recorder = "") {
        std::ofstream(config_path_) << "database: " << db_path_ << "\n"
                                    << "lcm_url: \"" << service_test::kLcmUrl << "\"\n"
                                    << "recorder:\n  auto_close_s: 600\n  heartbeat_s: 0.2\n"
                                    << recorder << "engine:\n  arc_length_s: 60\n  sensor_errors: bias\n";
    }
    void TearDown() override {
        if (HasFailure()) {
            std::printf("---- geotrajd log ----\n%s\n", test::read_text_file(log_path_).c_str());
        }
    }

    std::unique_ptr<service_test::DaemonProcess> start_geotrajd() {
        auto d = std::make_unique<service_test::DaemonProcess>(
            GEOTRAJD_PATH, std::vector<std::string>{"--config", config_path_}, log_path_);
        service_test::StatusListener status;
        if (!service_test::wait_until([&] { return status.latest().has_value(); }, 10s)) {
            throw std::runtime_error("geotrajd sent no heartbeat within 10 s");
        }
        return d;
    }

    test::CommandRun geotraj(const std::string &args) {
        return test::run_command(dir_, GEOTRAJ_EXE, args + " --config " + config_path_);
    }

    static test::Flight *flight_;
    test::TempDir dir_;
    std::string db_path_ = dir_.file("geotraj.sqlite");
    std::string config_path_ = dir_.file("geotrajd.yaml");
    std::string log_path_ = dir_.file("geotrajd.log");
    int64_t mission_id_ = 0;
    int64_t first_solution_ = 0;
};
test::Flight *ServiceCli::flight_ = nullptr;

TEST_F(ServiceCli, StatusPrintsTheHeartbeat) {
    auto daemon = start_geotrajd();
    test::CommandRun r = geotraj("status --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto status = nlohmann::json::parse(r.out);
    ASSERT_EQ(status["open_missions"].size(), 1U); // resumed after the start
    EXPECT_EQ(status["open_missions"][0]["name"], "still-recording");
    EXPECT_EQ(status["open_missions"][0]["platform"], "SIM2");
    EXPECT_EQ(status["imu_received"], 0);
    EXPECT_EQ(status["jobs"]["queued"], 0);
    EXPECT_EQ(status["rejected"]["undecodable"], 0);

    r = geotraj("status");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("open missions: 1\n  still-recording (platform SIM2)\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("jobs: 0 queued, 0 running, 1 done, 0 failed"), std::string::npos) << r.out;

    // --watch: one JSON object per heartbeat (0.2 s) until stopped.
    r = test::run_command(dir_, "timeout -s INT 2",
                          std::string(GEOTRAJ_EXE) + " status --watch --json --config " + config_path_);
    std::istringstream lines(r.out);
    int heartbeats = 0;
    for (std::string line; std::getline(lines, line);) {
        EXPECT_EQ(nlohmann::json::parse(line)["open_missions"].size(), 1U);
        ++heartbeats;
    }
    EXPECT_GE(heartbeats, 5) << r.out << r.err;
}

TEST_F(ServiceCli, ProcessGivesASecondSolutionWithOtherSettingsAndKeepsTheFirst) {
    auto daemon = start_geotrajd();
    test::CommandRun r = geotraj("process flight-1 --set arc_length_s=30 --set lever_arm_m=0,0,0 --wait --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto published = nlohmann::json::parse(r.out);
    EXPECT_EQ(published["mission"], "flight-1");
    EXPECT_EQ(published["status"], "ok");
    EXPECT_EQ(published["imu_samples"], static_cast<int64_t>(flight_->imu.samples.size()));

    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    storage::SolutionRepo solutions(db);
    const auto all = solutions.list(mission_id_);
    ASSERT_EQ(all.size(), 2U);
    EXPECT_EQ(all[0].id, first_solution_);
    EXPECT_EQ(all[1].id, published["solution_id"].get<int64_t>());
    EXPECT_EQ(all[1].status, storage::SolutionStatus::Ok);
    EXPECT_EQ(solutions.epochs(all[0].id).size(), solutions.epochs(all[1].id).size()); // the first is whole
    const auto jobs = storage::JobQueue(db).jobs_of(mission_id_);
    ASSERT_EQ(jobs.size(), 2U);
    EXPECT_EQ(jobs[1].settings, (storage::Settings{{"arc_length_s", "30"}, {"lever_arm_m", "0,0,0"}}));
    EXPECT_EQ(jobs[1].solution_id, all[1].id);

    // Without --wait: the job is confirmed queued.
    r = geotraj("process flight-1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("mission flight-1: job 3 queued", 0), 0U) << r.out;
}

// The request goes under --as NAME; with recorder.control_sources set, geotrajd takes it only
// from a listed name and counts the others.
TEST_F(ServiceCli, ProcessIsTakenOnlyUnderANameGeotrajdLists) {
    write_config("  control_sources: [ops]\n");
    auto daemon = start_geotrajd();
    test::CommandRun r = geotraj("process flight-1 --as mallory --timeout 1");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("geotrajd did not queue the request within 1 s"), std::string::npos) << r.err;
    r = geotraj("process flight-1 --as ops");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("mission flight-1: job 2 queued", 0), 0U) << r.out;
    r = geotraj("status --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["rejected"]["control_not_allowed"], 1);
}

TEST_F(ServiceCli, ProcessRefusesWhatCannotBeProcessed) {
    auto daemon = start_geotrajd();
    test::CommandRun r = geotraj("process nope");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj process: no mission named 'nope' in " + db_path_ + "\n");
    r = geotraj("process still-recording");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj process: mission 'still-recording' is still recording: it is processed when it closes\n");
    r = geotraj("process flight-1 --set arc_length_s=banana");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("arc_length_s"), std::string::npos) << r.err;
    r = geotraj("process flight-1 --set arc_length_s");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj process: --set arc_length_s: expected key=value\n");
    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    EXPECT_EQ(storage::JobQueue(db).jobs_of(mission_id_).size(), 1U); // nothing was asked of geotrajd
}

TEST_F(ServiceCli, SaysSoWhenGeotrajdIsNotRunning) {
    test::CommandRun r = geotraj("status --timeout 1");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj status: no heartbeat from geotrajd on GEOTRAJ_STATUS at " + service_test::kLcmUrl +
                         " within 1 s: is it running?\n");
    r = geotraj("process flight-1 --timeout 1");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj process: geotrajd did not queue the request within 1 s: is it running and listening "
                     "on GEOTRAJ_MISSION at " +
                         service_test::kLcmUrl + " (geotraj status)?\n");
}

} // namespace
} // namespace geotraj
