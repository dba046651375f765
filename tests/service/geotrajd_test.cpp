// geotrajd as a process: real LCM in a private network namespace, a real SQLite file.
// End to end with bad input mixed in (status_t counters match what was sent), SIGTERM
// exits 0, and kill -9 mid-stream followed by a restart loses and duplicates nothing.
#include "../adjust/scenario.hpp"
#include "client/formats/flight_log.hpp"
#include "geotrajd_fixture.hpp"
#include "service/adjust/unknowns.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "storage/solution_repo.hpp"
#include "storage/statement.hpp"

#include <geotraj/solution_t.hpp>
#include <geotraj/trajectory_t.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <set>

namespace geotraj::service_test {
namespace {

using namespace std::chrono_literals;

class Geotrajd : public GeotrajdFixture {
protected:
    std::string config_yaml() const override {
        return daemon_config_yaml("  auto_close_s: 60\n",
                                  "engine:\n  arc_length_s: 60\n  lever_arm_m: [0.1, -0.2, -1.0]\n"
                                  "database: /nonexistent/overridden-by-db.sqlite\n");
    }

    Publisher pub_;
};

TEST_F(Geotrajd, RecordsAMissionWithBadInputMixedInAndStopsCleanlyOnSigterm) {
    auto daemon = start();
    constexpr int64_t kImu = 6000; // 30 s at 200 Hz
    constexpr int64_t kDgps = 30;
    constexpr int kRandom = 20;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> len(1, 200), byte(0, 255);
    auto garbage = [&](const char *channel) {
        std::vector<uint8_t> bytes(static_cast<size_t>(len(rng)));
        for (auto &b : bytes) {
            b = static_cast<uint8_t>(byte(rng));
        }
        pub_.send_raw(channel, bytes);
    };
    for (int64_t i = 0; i < 4; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i)); // before the OPEN: no mission
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("flight", "D-GEOT", geotraj::mission_t::OPEN));
    int64_t nan_sent = 0, dup_sent = 0, conflicting_sent = 0, ooo_sent = 0;
    for (int64_t i = 0; i < kImu; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i));
        if (i % 200 == 0) {
            pub_.send("GEOTRAJ_DGPS", dgps_msg("D-GEOT", i / 200));
        }
        if (i % 300 == 7) {
            for (const char *channel : {"GEOTRAJ_IMU", "GEOTRAJ_DGPS", "GEOTRAJ_MISSION"}) {
                garbage(channel);
            }
        }
        if (i % 1000 == 11) {
            auto bad = imu_msg("D-GEOT", i);
            bad.dtheta[1] = std::numeric_limits<double>::quiet_NaN();
            pub_.send("GEOTRAJ_IMU", bad);
            ++nan_sent;
            pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i));     // the same sample again
            pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i - 5)); // a stored one again
            dup_sent += 2;
            auto other = imu_msg("D-GEOT", i);
            other.dvel[0] = 0.5; // the same time, other values
            pub_.send("GEOTRAJ_IMU", other);
            ++conflicting_sent;
            auto late = imu_msg("D-GEOT", i - 5);
            late.utime += kImuPeriodUs / 2; // earlier than the latest, at a time not recorded
            pub_.send("GEOTRAJ_IMU", late);
            ++ooo_sent;
        }
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("flight", "D-GEOT", geotraj::mission_t::CLOSE, kT0 + 30'000'000));
    ASSERT_TRUE(status_becomes(
        [&](const geotraj::status_t &s) {
            return s.imu_stored == kImu && s.dgps_stored == kDgps && s.num_open == 0 &&
                   s.jobs_queued + s.jobs_running + s.jobs_done + s.jobs_failed == 1;
        },
        10s));
    const geotraj::status_t s = *status_.latest();
    std::printf("sent %lld IMU + %lld DGPS good, %d garbage per channel, %lld NaN, %lld duplicate, %lld "
                "conflicting, %lld out of order, 4 without mission\nstatus: received %lld + %lld, stored %lld + %lld, "
                "undecodable %lld, invalid %lld, duplicate %lld, conflicting %lld, out of order %lld, no mission %lld, "
                "queue full %lld, jobs queued %d\n",
                static_cast<long long>(kImu), static_cast<long long>(kDgps), kRandom, static_cast<long long>(nan_sent),
                static_cast<long long>(dup_sent), static_cast<long long>(conflicting_sent),
                static_cast<long long>(ooo_sent), static_cast<long long>(s.imu_received),
                static_cast<long long>(s.dgps_received), static_cast<long long>(s.imu_stored),
                static_cast<long long>(s.dgps_stored), static_cast<long long>(s.rejected_undecodable),
                static_cast<long long>(s.rejected_invalid), static_cast<long long>(s.rejected_duplicate),
                static_cast<long long>(s.rejected_conflicting), static_cast<long long>(s.rejected_out_of_order),
                static_cast<long long>(s.rejected_no_mission), static_cast<long long>(s.rejected_queue_full),
                s.jobs_queued);
    EXPECT_EQ(s.imu_received, 4 + kImu + kRandom + nan_sent + dup_sent + conflicting_sent + ooo_sent);
    EXPECT_EQ(s.dgps_received, kDgps + kRandom);
    EXPECT_EQ(s.rejected_undecodable, 3 * kRandom);
    EXPECT_EQ(s.rejected_invalid, nan_sent);
    EXPECT_EQ(s.rejected_duplicate, dup_sent);
    EXPECT_EQ(s.rejected_conflicting, conflicting_sent);
    EXPECT_EQ(s.rejected_out_of_order, ooo_sent);
    EXPECT_EQ(s.rejected_implausible_time, 0);
    EXPECT_EQ(s.rejected_no_mission, 4);
    EXPECT_EQ(s.rejected_queue_full, 0);
    EXPECT_EQ(s.missing_by_seq, 0);
    EXPECT_TRUE(daemon->running());
    EXPECT_EQ(daemon->stop(SIGTERM), 0);

    storage::Database db(db_path_);
    EXPECT_TRUE(db.quick_check().ok);
    storage::MissionRepo missions(db);
    const auto m = missions.find_by_name("flight");
    ASSERT_TRUE(m);
    EXPECT_NE(m->state, storage::MissionState::Recording); // closed, and maybe processed by now
    storage::SampleReader reader(db);
    EXPECT_EQ(reader.count_imu(m->id), kImu);
    EXPECT_EQ(reader.count_dgps(m->id), kDgps);
    storage::JobQueue jobs(db);
    ASSERT_EQ(jobs.jobs_of(m->id).size(), 1u);
}

// A platform that sends only DGPS (the IMU logger is down): the mission is recorded, its job
// fails with a reason a person can read, stored and published, and geotrajd keeps running.
TEST_F(Geotrajd, ADgpsOnlyMissionEndsFailedWithItsReason) {
    auto daemon = start();
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    pub_.send("GEOTRAJ_MISSION", mission_msg("dgps-only", "G", geotraj::mission_t::OPEN));
    constexpr int kFixes = 30;
    for (int i = 0; i < kFixes; ++i) {
        pub_.send("GEOTRAJ_DGPS", dgps_msg("G", i));
    }
    pub_.send("GEOTRAJ_MISSION",
              mission_msg("dgps-only", "G", geotraj::mission_t::CLOSE, kT0 + int64_t{kFixes} * 1'000'000));
    ASSERT_TRUE(status_becomes([](const geotraj::status_t &s) { return s.jobs_failed == 1; }, 30s));
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 1; }, 10s));
    const geotraj::solution_t published = solutions.messages().front();
    EXPECT_EQ(published.mission, "dgps-only");
    EXPECT_EQ(published.status, geotraj::solution_t::STATUS_FAILED);
    EXPECT_EQ(published.message, "no IMU data: the mission has 0 IMU samples");
    EXPECT_EQ(published.chunk_count, 0);
    const geotraj::status_t s = *status_.latest();
    EXPECT_EQ(s.dgps_stored, kFixes);
    EXPECT_EQ(s.imu_stored, 0);
    EXPECT_TRUE(daemon->running());
    EXPECT_EQ(daemon->stop(SIGTERM), 0);

    storage::Database db(db_path_);
    const auto m = storage::MissionRepo(db).find_by_name("dgps-only");
    ASSERT_TRUE(m);
    EXPECT_EQ(m->state, storage::MissionState::Failed);
    const auto jobs = storage::JobQueue(db).jobs_of(m->id);
    ASSERT_EQ(jobs.size(), 1U);
    EXPECT_EQ(jobs[0].state, storage::JobState::Failed);
    EXPECT_EQ(jobs[0].error_message, "no IMU data: the mission has 0 IMU samples");
    EXPECT_EQ(storage::SampleReader(db).count_dgps(m->id), kFixes);
}

TEST_F(Geotrajd, KillNineMidStreamThenRestartLosesAndDuplicatesNothing) {
    constexpr int64_t kImu = 8000;
    std::random_device rd;
    const unsigned seed = rd();
    std::mt19937 rng(seed);
    const auto kill_after = std::chrono::milliseconds(std::uniform_int_distribution<int>(100, 400)(rng));

    auto daemon = start();
    pub_.send("GEOTRAJ_MISSION", mission_msg("crash", "C", geotraj::mission_t::OPEN));
    ASSERT_TRUE(status_becomes([&](const geotraj::status_t &s) { return s.num_open == 1; }, 5s));
    std::atomic<bool> killed{false};
    int64_t sent_before_kill = 0;
    std::thread feeder([&] {
        for (int64_t i = 0; i < kImu && !killed; ++i) {
            pub_.send("GEOTRAJ_IMU", imu_msg("C", i));
            sent_before_kill = i + 1;
        }
    });
    std::this_thread::sleep_for(kill_after);
    EXPECT_EQ(daemon->stop(SIGKILL), 128 + SIGKILL);
    killed = true;
    feeder.join();

    std::set<int64_t> committed;
    int64_t mission_id = 0;
    int64_t earlier_job = 0;
    int64_t half_written = 0;
    {
        storage::Database db(db_path_);
        storage::MissionRepo missions(db);
        const auto m = missions.find_by_name("crash");
        ASSERT_TRUE(m);
        EXPECT_EQ(m->state, storage::MissionState::Recording);
        mission_id = m->id;
        for (const auto &row : storage::SampleReader(db).read_imu(m->id)) {
            committed.insert(row.utime);
        }
        // A job the "crash" left running (another mission): the restart must queue it again.
        const auto other = missions.create("earlier", "E", kT0);
        missions.close(other.id, kT0 + 1);
        storage::JobQueue jobs(db);
        earlier_job = jobs.enqueue(other.id).id;
        ASSERT_TRUE(jobs.claim_next());
        // ... killed while it was storing its trajectory: a solution half written.
        storage::SolutionRepo solutions(db);
        half_written = solutions.begin_draft(other.id, earlier_job);
        std::vector<storage::TrajectoryEpochRow> some(3);
        for (size_t k = 0; k < some.size(); ++k) {
            some[k].utime = kT0 + static_cast<int64_t>(k) * 5000;
        }
        solutions.append_epochs(half_written, some);
    }

    daemon = start();
    EXPECT_EQ(status_.latest()->num_open, 1); // the mission resumed
    for (int64_t i = 0; i < kImu; ++i) {      // the whole stream again
        pub_.send("GEOTRAJ_IMU", imu_msg("C", i));
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("crash", "C", geotraj::mission_t::CLOSE));
    ASSERT_TRUE(status_becomes(
        [&](const geotraj::status_t &s) { return s.num_open == 0 && s.jobs_done + s.jobs_failed == 2; }, 10s));
    const geotraj::status_t s = *status_.latest();
    EXPECT_EQ(daemon->stop(SIGTERM), 0);

    storage::Database db(db_path_);
    const auto rows = storage::SampleReader(db).read_imu(mission_id);
    std::set<int64_t> stored;
    for (const auto &row : rows) {
        stored.insert(row.utime);
    }
    std::printf("kill -9 after %lld ms (seed %u): %lld IMU sent, %zu committed before the kill; after the restart "
                "%lld sent again, %lld stored, %lld rejected as already recorded; %zu rows in the mission\n",
                static_cast<long long>(kill_after.count()), seed, static_cast<long long>(sent_before_kill),
                committed.size(), static_cast<long long>(kImu), static_cast<long long>(s.imu_stored),
                static_cast<long long>(s.rejected_duplicate), rows.size());
    EXPECT_EQ(rows.size(), static_cast<size_t>(kImu));
    EXPECT_EQ(stored.size(), rows.size()); // no duplicates
    for (int64_t t : committed) {
        EXPECT_TRUE(stored.count(t)) << "committed sample at " << t << " lost";
    }
    EXPECT_EQ(s.imu_stored + static_cast<int64_t>(committed.size()), kImu);
    EXPECT_EQ(s.rejected_duplicate, static_cast<int64_t>(committed.size())) << "each one sent again is stored";
    EXPECT_EQ(s.rejected_out_of_order + s.rejected_conflicting, 0);
    // Both jobs ran after the restart and failed with a reason (neither mission has DGPS);
    // the one left running was claimed a second time.
    storage::JobQueue jobs(db);
    const auto earlier = jobs.find(earlier_job);
    EXPECT_EQ(earlier->attempts, 2);
    EXPECT_EQ(earlier->state, storage::JobState::Failed);
    const auto crash_jobs = jobs.jobs_of(mission_id);
    ASSERT_EQ(crash_jobs.size(), 1u);
    EXPECT_EQ(crash_jobs[0].state, storage::JobState::Failed);
    EXPECT_EQ(crash_jobs[0].error_message, "no DGPS data: the mission has no DGPS fixes");
    EXPECT_EQ(storage::MissionRepo(db).find(mission_id)->state, storage::MissionState::Failed);
    // The half-written solution is gone with its rows (neither job stored a trajectory); the
    // job's failed solution is all that is left of it.
    auto count = [&](const std::string &table) {
        storage::Statement st = db.prepare("SELECT count(*) FROM " + table, "count " + table);
        st.step();
        return st.int64(0);
    };
    EXPECT_EQ(count("solution_drafts"), 0);
    EXPECT_EQ(count("trajectory_epochs"), 0);
    storage::SolutionRepo solutions(db);
    const auto earlier_solutions = solutions.list(earlier->mission_id);
    ASSERT_EQ(earlier_solutions.size(), 1u);
    EXPECT_EQ(earlier_solutions[0].status, storage::SolutionStatus::Failed);
    EXPECT_EQ(earlier_solutions[0].trajectory_epochs, 0);
    EXPECT_FALSE(solutions.discard_draft(half_written));
}

TEST_F(Geotrajd, ProcessesAReplayedSimulatedFlightAndPublishesEveryChunkAndTheSolution) {
    sim::ImuSimConfig imu_config = sim::imu_preset("bias-only");
    imu_config.rate_hz = 100.0;
    sim::FlightPlan plan = test::survey_plan(240.0, 2);
    plan.line_length_m = 3000.0;
    const test::Flight flight = test::simulate_flight(plan, imu_config, sim::DgpsSimConfig{});
    std::ofstream(config_path_) << "lcm_url: \"" + kLcmUrl +
                                       "\"\nrecorder:\n  heartbeat_s: 0.2\n"
                                       "engine:\n  arc_length_s: 60\n  sensor_errors: bias\n";
    auto daemon = start();
    Collector<geotraj::trajectory_t> chunks("GEOTRAJ_TRAJECTORY");
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");

    const auto &imu = flight.imu.samples;
    const auto &fixes = flight.dgps.fixes;
    pub_.send("GEOTRAJ_MISSION", mission_msg("sim", "SIM", geotraj::mission_t::OPEN, imu.front().utime));
    size_t d = 0;
    const auto t_start = std::chrono::steady_clock::now();
    for (size_t i = 0; i < imu.size(); ++i) {
        while (d < fixes.size() && fixes[d].utime <= imu[i].utime) {
            pub_.send("GEOTRAJ_DGPS", client::dgps_message(fixes[d], static_cast<int64_t>(d), "SIM"));
            ++d;
        }
        pub_.send("GEOTRAJ_IMU", client::imu_message(imu[i], static_cast<int64_t>(i), "SIM"));
    }
    while (d < fixes.size()) {
        pub_.send("GEOTRAJ_DGPS", client::dgps_message(fixes[d], static_cast<int64_t>(d), "SIM"));
        ++d;
    }
    const double send_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    pub_.send("GEOTRAJ_MISSION", mission_msg("sim", "SIM", geotraj::mission_t::CLOSE, imu.back().utime));
    const auto t_close = std::chrono::steady_clock::now();
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 1; }, 30s));
    const double latency_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_close).count();
    const geotraj::solution_t solution = solutions.messages()[0];
    ASSERT_EQ(solution.status, geotraj::solution_t::STATUS_OK) << solution.message;
    ASSERT_TRUE(status_becomes([&](const geotraj::status_t &s) { return s.jobs_done == 1; }, 5s));
    const geotraj::status_t status = *status_.latest();
    EXPECT_EQ(status.imu_stored, static_cast<int64_t>(imu.size()));
    EXPECT_EQ(status.dgps_stored, static_cast<int64_t>(fixes.size()));
    EXPECT_EQ(solution.imu_samples, static_cast<int64_t>(imu.size()));

    const auto received = chunks.messages();
    ASSERT_EQ(static_cast<int32_t>(received.size()), solution.chunk_count);
    int64_t epochs = 0;
    double sum_sq = 0.0, max_err = 0.0;
    constexpr double kRad = 3.141592653589793 / 180.0;
    for (size_t c = 0; c < received.size(); ++c) {
        const auto &chunk = received[c];
        EXPECT_EQ(chunk.chunk_index, static_cast<int32_t>(c));
        EXPECT_EQ(chunk.solution_id, solution.solution_id);
        for (size_t k = 0; k < static_cast<size_t>(chunk.n); ++k) {
            const double t = static_cast<double>(chunk.utime[k] - imu_config.t0_utime) * 1e-6;
            const nav::NavState truth = sim::truth_state(flight.traj, t, imu_config.t0_utime);
            const nav::Geodetic p{chunk.lat_deg[k] * kRad, chunk.lon_deg[k] * kRad, chunk.height_m[k]};
            const double err = adjust::position_difference_ned(p, truth.pos).norm();
            sum_sq += err * err;
            max_err = std::max(max_err, err);
        }
        epochs += chunk.n;
    }
    EXPECT_EQ(epochs, solution.trajectory_epochs);
    const double rms = std::sqrt(sum_sq / static_cast<double>(epochs));
    std::printf("simulated flight: %zu IMU + %zu DGPS sent in %.2f s, stored %lld + %lld; solution %lld: %lld "
                "epochs in %d chunks, sigma0 %.3f, %d iterations; position error vs truth rms %.3f m, max %.3f m; "
                "CLOSE to solution %.2f s\n",
                imu.size(), fixes.size(), send_s, static_cast<long long>(status.imu_stored),
                static_cast<long long>(status.dgps_stored), static_cast<long long>(solution.solution_id),
                static_cast<long long>(solution.trajectory_epochs), solution.chunk_count, solution.sigma0,
                solution.iterations, rms, max_err, latency_s);
    EXPECT_LT(rms, 0.5);
    EXPECT_EQ(daemon->stop(SIGTERM), 0);
}

TEST_F(Geotrajd, RefusesABadConfigWithAReadableReason) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"recorder:\n  auto_close: 30\n", "unknown key 'recorder.auto_close'"},
        {"engine:\n  arc_length_s: banana\n", "arc_length_s"},
        {"colour: blue\n", "unknown section 'colour'"},
        {"log:\n  level: loud\n", "unknown log level 'loud'"},
        {"recorder:\n  sources: D-GEOT\n", "'recorder.sources' must be a list of names"},
        {"recorder:\n  sources: [D-GEOT, D-GEOA, D-GEOT]\n", "'recorder.sources' lists 'D-GEOT' twice"},
        {"recorder:\n  control_sources: [ops, \"\"]\n", "'recorder.control_sources' holds an empty name"},
    };
    for (const auto &[yaml, expected] : cases) {
        std::ofstream(config_path_) << yaml;
        std::filesystem::remove(log_path_);
        DaemonProcess d(GEOTRAJD_PATH, {"--config", config_path_.string(), "--db", db_path_.string()},
                        log_path_.string());
        EXPECT_EQ(d.wait(), 1) << yaml;
        std::ifstream log(log_path_);
        const std::string text(std::istreambuf_iterator<char>(log), {});
        EXPECT_NE(text.find(expected), std::string::npos) << "config:\n" << yaml << "log:\n" << text;
    }
}

} // namespace
} // namespace geotraj::service_test
