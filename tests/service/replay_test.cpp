// Simulated flights written by `geotraj simulate` into LCM log files and replayed into a
// running geotrajd with the real lcm-logplayer (in a private network namespace): every IMU
// and DGPS message of the log is stored, the mission closes by the log's CLOSE, the job
// runs, a subscriber receives every trajectory chunk and the solution, and the stored
// trajectory meets the engine's S2-class accuracy against the simulator's truth. Two
// platforms replayed at once, a reprocess request over LCM with other settings, a log with
// glitched times, and kill -9 during a replay followed by a restart and the replay again.
//
// Each test is its own ctest entry (tests/service/CMakeLists.txt, --gtest_filter).
#include "daemon_process.hpp"
#include "geotrajd_fixture.hpp"
#include "replay_util.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "storage/solution_repo.hpp"

#include <geotraj/solution_t.hpp>
#include <geotraj/trajectory_t.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <thread>

namespace geotraj::service_test {
namespace {

using namespace std::chrono_literals;

constexpr double kRadToDeg = 180.0 / 3.141592653589793;

// S2-class limits (tests/adjust/accuracy_test.cpp S2: navigation grade, 1 Hz DGPS, position
// RMS ~2.5 cm). Achieved on these 10-minute flights: see the figures the tests print.
constexpr double kPosRms3dLimitM = 0.05;
constexpr double kRollPitchRmsLimitDeg = 0.005;
constexpr double kYawRmsLimitDeg = 0.01;

class Replay : public GeotrajdFixture {
protected:
    std::string config_yaml() const override { return daemon_config_yaml("  auto_close_s: 60\n"); }

    SimulatedFlight simulate(const FlightOptions &o) {
        const auto t0 = std::chrono::steady_clock::now();
        SimulatedFlight f = simulate_flight(GEOTRAJ_EXE, dir_.path(), o);
        std::printf("geotraj simulate %s: %lld IMU, %lld DGPS, %lld mission messages in %.1f s\n", o.mission.c_str(),
                    static_cast<long long>(f.counts.imu), static_cast<long long>(f.counts.dgps),
                    static_cast<long long>(f.counts.mission), seconds_since(t0));
        return f;
    }

    // Replays the logs at once, each with its own lcm-logplayer; returns the wall time.
    double replay(const std::vector<const SimulatedFlight *> &flights, double speed) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<std::unique_ptr<DaemonProcess>> players;
        for (const SimulatedFlight *f : flights) {
            players.push_back(start_logplayer(LCM_LOGPLAYER_PATH, f->log_path, speed, kLcmUrl,
                                              (dir_.path() / "player.log").string()));
        }
        for (auto &p : players) {
            EXPECT_EQ(p->wait(), 0) << "lcm-logplayer failed";
        }
        return seconds_since(t0);
    }

    // Everything the user cares about of one replayed, processed flight: its samples are all
    // stored (but `rejected_imu` IMU and `rejected_dgps` DGPS messages the recorder had to
    // reject), the one solution is ok and accurate, every chunk arrived and equals the stored
    // trajectory. Returns the solution's accuracy.
    client::TruthComparison check_processed(const SimulatedFlight &f, const geotraj::solution_t &solution,
                                            const std::vector<geotraj::trajectory_t> &all_chunks,
                                            int64_t rejected_imu = 0, int64_t rejected_dgps = 0) {
        const int64_t imu = f.counts.imu - rejected_imu;
        const int64_t dgps = f.counts.dgps - rejected_dgps;
        storage::Database db(db_path_, storage::OpenMode::ReadOnly);
        const auto m = storage::MissionRepo(db).find_by_name(f.mission);
        EXPECT_TRUE(m) << f.mission;
        if (!m) {
            return {};
        }
        EXPECT_EQ(m->source, f.source);
        EXPECT_EQ(m->state, storage::MissionState::Processed);
        storage::SampleReader reader(db);
        EXPECT_EQ(reader.count_imu(m->id), imu) << f.mission;
        EXPECT_EQ(reader.count_dgps(m->id), dgps) << f.mission;
        EXPECT_EQ(f.counts.mission, 2); // OPEN and CLOSE

        EXPECT_EQ(solution.mission, f.mission);
        EXPECT_EQ(solution.status, geotraj::solution_t::STATUS_OK) << solution.message;
        EXPECT_EQ(solution.imu_samples, imu);
        EXPECT_EQ(solution.imu_missing, rejected_imu); // bridged
        EXPECT_EQ(solution.dgps_epochs, dgps);
        EXPECT_TRUE(solution.converged);
        const auto row = storage::SolutionRepo(db).find(solution.solution_id);
        EXPECT_TRUE(row);
        if (!row) {
            return {};
        }
        EXPECT_EQ(row->mission_id, m->id);
        EXPECT_EQ(row->status, storage::SolutionStatus::Ok);
        EXPECT_EQ(row->trajectory_epochs, solution.trajectory_epochs);
        // The start and one epoch per IMU epoch (a bridged, missing sample's too).
        EXPECT_EQ(row->trajectory_epochs, f.counts.imu + 1);
        for (size_t i = 0; i < 3; ++i) { // the mission's own lever arm (its OPEN's setting) was used
            EXPECT_NEAR(row->lever_arm_m[i], f.lever_arm_m[i], 1e-9) << f.mission;
        }

        // The chunks of this solution, in order, field by field equal to the stored rows.
        std::vector<const geotraj::trajectory_t *> chunks;
        for (const auto &c : all_chunks) {
            if (c.solution_id == solution.solution_id) {
                chunks.push_back(&c);
            }
        }
        EXPECT_EQ(static_cast<int32_t>(chunks.size()), solution.chunk_count);
        const std::vector<storage::TrajectoryEpochRow> stored = storage::SolutionRepo(db).epochs(solution.solution_id);
        size_t k = 0;
        int mismatches = 0;
        for (size_t c = 0; c < chunks.size(); ++c) {
            const auto &chunk = *chunks[c];
            EXPECT_EQ(chunk.mission, f.mission);
            EXPECT_EQ(chunk.chunk_index, static_cast<int32_t>(c));
            EXPECT_EQ(chunk.chunk_count, solution.chunk_count);
            for (size_t i = 0; i < static_cast<size_t>(chunk.n) && k < stored.size(); ++i, ++k) {
                const auto &r = stored[k];
                const bool same = chunk.utime[i] == r.utime && chunk.lat_deg[i] == r.lat_rad * kRadToDeg &&
                                  chunk.lon_deg[i] == r.lon_rad * kRadToDeg && chunk.height_m[i] == r.h_m &&
                                  chunk.vel_ned[i][0] == r.vel_ned_mps[0] && chunk.vel_ned[i][2] == r.vel_ned_mps[2] &&
                                  chunk.rpy_deg[i][2] == r.rpy_rad[2] * kRadToDeg &&
                                  chunk.std_pos_ned_m[i][0] == r.std_pos_ned_m[0] &&
                                  chunk.std_rpy_deg[i][2] == r.std_rpy_rad[2] * kRadToDeg;
                mismatches += same ? 0 : 1;
            }
        }
        EXPECT_EQ(k, stored.size()) << "the chunks hold fewer epochs than stored";
        EXPECT_EQ(mismatches, 0) << "published epochs differ from the stored ones";

        const client::TruthComparison a = solution_accuracy(db, solution.solution_id, f.truth_path);
        EXPECT_EQ(a.epochs, f.counts.imu + 1);
        EXPECT_LT(a.pos_rms_3d_m, kPosRms3dLimitM) << f.mission;
        EXPECT_LT(a.rpy_rms_deg.x(), kRollPitchRmsLimitDeg) << f.mission;
        EXPECT_LT(a.rpy_rms_deg.y(), kRollPitchRmsLimitDeg) << f.mission;
        EXPECT_LT(a.rpy_rms_deg.z(), kYawRmsLimitDeg) << f.mission;
        std::printf("%s: solution %lld, %lld epochs in %d chunks, sigma0 %.3f, %d iterations, %.1f s processing; vs "
                    "truth: position rms N %.4f E %.4f D %.4f (3D %.4f) m, max 3D-component %.4f m; roll %.5f pitch "
                    "%.5f yaw %.5f deg rms\n",
                    f.mission.c_str(), static_cast<long long>(solution.solution_id),
                    static_cast<long long>(solution.trajectory_epochs), solution.chunk_count, solution.sigma0,
                    solution.iterations, solution.processing_time_s, a.pos_rms_ned_m.x(), a.pos_rms_ned_m.y(),
                    a.pos_rms_ned_m.z(), a.pos_rms_3d_m, a.pos_max_ned_m.maxCoeff(), a.rpy_rms_deg.x(),
                    a.rpy_rms_deg.y(), a.rpy_rms_deg.z());
        return a;
    }

    // Solutions of the mission received so far.
    static std::vector<geotraj::solution_t> of_mission(const std::vector<geotraj::solution_t> &all,
                                                       const std::string &mission) {
        std::vector<geotraj::solution_t> out;
        for (const auto &s : all) {
            if (s.mission == mission) {
                out.push_back(s);
            }
        }
        return out;
    }
};

TEST_F(Replay, TenMinuteFlightAtTwentyTimesSpeedIsStoredProcessedAndPublished) {
    const SimulatedFlight flight = simulate({"replay-10min", "D-GEOT", 11, 600.0});
    ASSERT_EQ(flight.counts.imu, 600 * 200);
    auto daemon = start();
    Collector<geotraj::trajectory_t> chunks("GEOTRAJ_TRAJECTORY");
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");

    const double replay_s = replay({&flight}, 20.0);
    const auto t_close = std::chrono::steady_clock::now(); // the CLOSE is the log's last message
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 1; }, 100s)) << "no solution_t within 100 s";
    const double latency_s = seconds_since(t_close);
    ASSERT_TRUE(
        status_becomes([&](const geotraj::status_t &s) { return s.jobs_done == 1 && s.jobs_running == 0; }, 5s));
    const geotraj::status_t status = *status_.latest();
    EXPECT_EQ(status.imu_received, flight.counts.imu);
    EXPECT_EQ(status.dgps_received, flight.counts.dgps);
    EXPECT_EQ(status.imu_stored, flight.counts.imu);
    EXPECT_EQ(status.dgps_stored, flight.counts.dgps);
    EXPECT_EQ(status.missing_by_seq, 0);
    EXPECT_EQ(status.rejected_queue_full, 0);
    EXPECT_EQ(status.num_open, 0);
    EXPECT_EQ(daemon->stop(SIGTERM), 0);

    std::printf("replayed %lld IMU + %lld DGPS at -s 20 in %.1f s (%.0f messages/s); stored %lld + %lld; CLOSE to "
                "solution_t %.1f s\n",
                static_cast<long long>(flight.counts.imu), static_cast<long long>(flight.counts.dgps), replay_s,
                static_cast<double>(flight.counts.imu + flight.counts.dgps) / replay_s,
                static_cast<long long>(status.imu_stored), static_cast<long long>(status.dgps_stored), latency_s);
    check_processed(flight, solutions.messages()[0], chunks.messages());
}

TEST_F(Replay, TwoPlatformsReplayedAtOnceAreRecordedAndProcessedSeparately) {
    const SimulatedFlight a = simulate({"platform-a", "D-GEOA", 21, 600.0});
    const SimulatedFlight b = simulate({"platform-b", "D-GEOB", 22, 600.0, 3, "navigation", {-0.3, 0.1, -0.8}});
    auto daemon = start();
    Collector<geotraj::trajectory_t> chunks("GEOTRAJ_TRAJECTORY");
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");

    // Both at -s 20 at once: 8,000 messages/s into one geotrajd.
    const double replay_s = replay({&a, &b}, 20.0);
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 2; }, 100s))
        << solutions.size() << " solution_t within 100 s";
    ASSERT_TRUE(status_becomes([&](const geotraj::status_t &s) { return s.jobs_done == 2; }, 5s));
    const geotraj::status_t status = *status_.latest();
    EXPECT_EQ(status.imu_stored, a.counts.imu + b.counts.imu);
    EXPECT_EQ(status.dgps_stored, a.counts.dgps + b.counts.dgps);
    EXPECT_EQ(status.missing_by_seq, 0);
    EXPECT_EQ(daemon->stop(SIGTERM), 0);
    std::printf("two platforms replayed together at -s 20 in %.1f s\n", replay_s);

    const auto all = solutions.messages();
    const auto sa = of_mission(all, a.mission);
    const auto sb = of_mission(all, b.mission);
    ASSERT_EQ(sa.size(), 1u);
    ASSERT_EQ(sb.size(), 1u);
    check_processed(a, sa[0], chunks.messages());
    check_processed(b, sb[0], chunks.messages());
}

TEST_F(Replay, ReprocessOverLcmWithOtherSettingsAddsASecondSolutionAndKeepsTheFirst) {
    const SimulatedFlight flight = simulate({"reprocess", "D-GEOR", 31, 600.0});
    auto daemon = start();
    Collector<geotraj::trajectory_t> chunks("GEOTRAJ_TRAJECTORY");
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    replay({&flight}, 20.0);
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 1; }, 100s)) << "no first solution_t";

    // What `geotraj process --set smoother=false` sends.
    geotraj::mission_t request = mission_msg(flight.mission, "", geotraj::mission_t::REPROCESS);
    request.setting_keys = {"smoother"};
    request.setting_values = {"false"};
    request.num_settings = 1;
    Publisher().send("GEOTRAJ_MISSION", request);
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 2; }, 100s)) << "no solution_t for the reprocess";
    ASSERT_TRUE(
        status_becomes([&](const geotraj::status_t &s) { return s.jobs_done == 2 && s.jobs_running == 0; }, 5s));
    EXPECT_EQ(daemon->stop(SIGTERM), 0);

    const auto received = solutions.messages();
    EXPECT_NE(received[0].solution_id, received[1].solution_id);
    check_processed(flight, received[0], chunks.messages());
    check_processed(flight, received[1], chunks.messages());

    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    const auto m = storage::MissionRepo(db).find_by_name(flight.mission);
    ASSERT_TRUE(m);
    const auto stored = storage::SolutionRepo(db).list(m->id);
    ASSERT_EQ(stored.size(), 2u) << "both solutions are kept";
    EXPECT_EQ(stored[0].id, received[0].solution_id);
    EXPECT_EQ(stored[1].id, received[1].solution_id);
    const auto jobs = storage::JobQueue(db).jobs_of(m->id);
    ASSERT_EQ(jobs.size(), 2u);
    EXPECT_TRUE(jobs[0].settings.empty());
    EXPECT_EQ(jobs[1].settings, (storage::Settings{{"smoother", "false"}}));
    EXPECT_EQ(jobs[1].solution_id, stored[1].id);
    EXPECT_EQ(stored[1].job_id, jobs[1].id);
    // the least-squares arcs end to end instead of the smoother: the standard deviations differ
    const auto first = storage::SolutionRepo(db).epochs(stored[0].id);
    const auto second = storage::SolutionRepo(db).epochs(stored[1].id);
    ASSERT_EQ(first.size(), second.size());
    double max_std_diff_m = 0.0;
    for (size_t i = 0; i < first.size(); ++i) {
        max_std_diff_m = std::max(max_std_diff_m, std::abs(first[i].std_pos_ned_m[0] - second[i].std_pos_ned_m[0]));
    }
    EXPECT_GT(max_std_diff_m, 1e-4);
    std::printf("reprocess with smoother=false: solutions %lld and %lld kept; largest change of the north std %.4f m\n",
                static_cast<long long>(stored[0].id), static_cast<long long>(stored[1].id), max_std_diff_m);
}

// Issue 11, item 4: one IMU message and one DGPS fix of a replayed flight carry far-future
// utimes (a clock glitch: 12.7 days and 36 minutes ahead). Replayed beside the clean log of the
// same flight, the recorder rejects just those two as implausible time, stores every other
// sample, and the flight processes to the clean one's accuracy against the truth.
TEST_F(Replay, GlitchedTimesAreRejectedAndTheFlightProcessesLikeTheCleanOne) {
    const SimulatedFlight clean = simulate({"clean", "D-GEOC", 61, 300.0, 3});
    const SimulatedFlight glitched = with_glitched_times(simulate({"glitched", "D-GEOG", 61, 300.0, 3}), dir_.path(),
                                                         30'000, int64_t{1} << 40, 150, int64_t{1} << 31);
    auto daemon = start();
    Collector<geotraj::trajectory_t> chunks("GEOTRAJ_TRAJECTORY");
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    const double replay_s = replay({&clean, &glitched}, 20.0);
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 2; }, 100s)) << solutions.size() << " solution_t";
    ASSERT_TRUE(status_becomes([&](const geotraj::status_t &s) { return s.jobs_done == 2; }, 5s));
    const geotraj::status_t status = *status_.latest();
    EXPECT_EQ(daemon->stop(SIGTERM), 0);
    std::printf("clean and glitched logs replayed together at -s 20 in %.1f s: stored %lld IMU + %lld DGPS, "
                "implausible time %lld, missing by seq %lld\n",
                replay_s, static_cast<long long>(status.imu_stored), static_cast<long long>(status.dgps_stored),
                static_cast<long long>(status.rejected_implausible_time),
                static_cast<long long>(status.missing_by_seq));
    EXPECT_EQ(status.rejected_implausible_time, 2);
    EXPECT_EQ(status.imu_stored, clean.counts.imu + glitched.counts.imu - 1);
    EXPECT_EQ(status.dgps_stored, clean.counts.dgps + glitched.counts.dgps - 1);
    EXPECT_EQ(status.rejected_out_of_order + status.rejected_duplicate + status.rejected_conflicting, 0);
    EXPECT_EQ(status.missing_by_seq, 2); // the glitched two, by sequence number

    const auto all = solutions.messages();
    const auto sc = of_mission(all, clean.mission);
    const auto sg = of_mission(all, glitched.mission);
    ASSERT_EQ(sc.size(), 1u);
    ASSERT_EQ(sg.size(), 1u);
    const client::TruthComparison c = check_processed(clean, sc[0], chunks.messages());
    const client::TruthComparison g = check_processed(glitched, sg[0], chunks.messages(), 1, 1);
    std::printf("position rms 3D clean %.4f m, glitched %.4f m; yaw rms clean %.5f deg, glitched %.5f deg\n",
                c.pos_rms_3d_m, g.pos_rms_3d_m, c.rpy_rms_deg.z(), g.rpy_rms_deg.z());
    EXPECT_NEAR(g.pos_rms_3d_m, c.pos_rms_3d_m, 0.02 * c.pos_rms_3d_m); // one DGPS fix of 301 fewer
    EXPECT_NEAR(g.rpy_rms_deg.z(), c.rpy_rms_deg.z(), 0.02 * c.rpy_rms_deg.z());
}

// kill -9 at a random moment of a replay, restart, replay the whole log again: every sample
// committed before the kill is still there, none twice, the rest is filled in, and the
// mission is processed as if nothing had happened.
TEST_F(Replay, KillNineDuringAReplayThenReplayingAgainCompletesTheMission) {
    const SimulatedFlight flight = simulate({"crash-replay", "D-GEOK", 41, 600.0});
    std::random_device rd;
    const unsigned seed = rd();
    std::mt19937 rng(seed);
    const auto kill_after = std::chrono::milliseconds(std::uniform_int_distribution<int>(2'000, 15'000)(rng));

    auto daemon = start();
    {
        auto player =
            start_logplayer(LCM_LOGPLAYER_PATH, flight.log_path, 20.0, kLcmUrl, (dir_.path() / "player.log").string());
        std::this_thread::sleep_for(kill_after);
        EXPECT_EQ(daemon->stop(SIGKILL), 128 + SIGKILL);
        player->stop(SIGTERM);
    }
    std::set<int64_t> committed;
    int64_t mission_id = 0;
    {
        storage::Database db(db_path_, storage::OpenMode::ReadOnly);
        const auto m = storage::MissionRepo(db).find_by_name(flight.mission);
        ASSERT_TRUE(m);
        EXPECT_EQ(m->state, storage::MissionState::Recording);
        mission_id = m->id;
        storage::SampleReader(db).for_each_imu(m->id, storage::TimeRange::all(),
                                               [&](const storage::ImuRow &r) { committed.insert(r.utime); });
    }

    daemon = start();
    EXPECT_EQ(status_.latest()->num_open, 1) << "the mission resumed";
    Collector<geotraj::trajectory_t> chunks("GEOTRAJ_TRAJECTORY");
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    replay({&flight}, 20.0);
    ASSERT_TRUE(wait_until([&] { return solutions.size() == 1; }, 100s)) << "no solution_t after the restart";
    ASSERT_TRUE(status_becomes([&](const geotraj::status_t &s) { return s.jobs_done == 1; }, 5s));
    const geotraj::status_t status = *status_.latest();
    EXPECT_EQ(daemon->stop(SIGTERM), 0);
    std::printf("kill -9 after %lld ms of the replay (seed %u): %zu IMU samples committed before it; after the "
                "restart %lld stored, %lld rejected as already recorded\n",
                static_cast<long long>(kill_after.count()), seed, committed.size(),
                static_cast<long long>(status.imu_stored), static_cast<long long>(status.rejected_duplicate));
    EXPECT_GT(committed.size(), 0u);
    EXPECT_LT(committed.size(), static_cast<size_t>(flight.counts.imu));
    EXPECT_EQ(status.imu_stored + static_cast<int64_t>(committed.size()), flight.counts.imu);
    EXPECT_EQ(status.rejected_out_of_order + status.rejected_conflicting + status.rejected_implausible_time, 0)
        << "what came again was stored already: duplicates";
    {
        storage::Database db(db_path_, storage::OpenMode::ReadOnly);
        std::set<int64_t> stored;
        storage::SampleReader(db).for_each_imu(mission_id, storage::TimeRange::all(),
                                               [&](const storage::ImuRow &r) { stored.insert(r.utime); });
        int lost = 0;
        for (int64_t t : committed) {
            lost += stored.count(t) == 0 ? 1 : 0;
        }
        EXPECT_EQ(lost, 0) << "samples committed before the kill are missing";
    }
    check_processed(flight, solutions.messages()[0], chunks.messages());
}

} // namespace
} // namespace geotraj::service_test
