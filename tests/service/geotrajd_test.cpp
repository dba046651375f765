// geotrajd as a process: real LCM in a private network namespace, a real SQLite file.
// End to end with bad input mixed in (status_t counters match what was sent), SIGTERM
// exits 0, and kill -9 mid-stream followed by a restart loses and duplicates nothing.
#include "daemon_process.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <set>

namespace geotraj::service_test {
namespace {

using namespace std::chrono_literals;

class Geotrajd : public ::testing::Test {
protected:
    void SetUp() override {
        std::ofstream(config_path_) << "database: /nonexistent/overridden-by-db.sqlite\n"
                                       "lcm_url: \"" +
                                           kLcmUrl +
                                           "\"\n"
                                           "recorder:\n  auto_close_s: 60\n  heartbeat_s: 0.2\n"
                                           "log:\n  level: info\n"
                                           "engine:\n  arc_length_s: 60\n  lever_arm_m: [0.1, -0.2, -1.0]\n";
    }
    void TearDown() override {
        if (HasFailure()) {
            std::ifstream log(log_path_);
            std::printf("---- geotrajd log ----\n%s\n", std::string(std::istreambuf_iterator<char>(log), {}).c_str());
        }
    }

    std::unique_ptr<DaemonProcess> start() {
        status_.clear();
        auto d = std::make_unique<DaemonProcess>(
            GEOTRAJD_PATH, std::vector<std::string>{"--config", config_path_.string(), "--db", db_path_.string()},
            log_path_.string());
        if (!wait_until([&] { return status_.latest().has_value(); }, 10s)) {
            throw std::runtime_error("geotrajd sent no heartbeat within 10 s");
        }
        return d;
    }

    TempDir dir_;
    std::filesystem::path db_path_ = dir_.path() / "geotraj.sqlite";
    std::filesystem::path config_path_ = dir_.path() / "geotrajd.yaml";
    std::filesystem::path log_path_ = dir_.path() / "geotrajd.log";
    Publisher pub_;
    StatusListener status_;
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
    int64_t nan_sent = 0, dup_sent = 0, ooo_sent = 0;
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
            pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i)); // the same sample again
            ++dup_sent;
            pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i - 5));
            ++ooo_sent;
        }
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("flight", "D-GEOT", geotraj::mission_t::CLOSE, kT0 + 30'000'000));
    ASSERT_TRUE(wait_until(
        [&] {
            auto s = status_.latest();
            return s && s->imu_stored == kImu && s->dgps_stored == kDgps && s->jobs_queued == 1 && s->num_open == 0;
        },
        10s));
    const geotraj::status_t s = *status_.latest();
    std::printf("sent %lld IMU + %lld DGPS good, %d garbage per channel, %lld NaN, %lld duplicate, %lld out of "
                "order, 4 without mission\nstatus: received %lld + %lld, stored %lld + %lld, undecodable %lld, invalid "
                "%lld, duplicate %lld, out of order %lld, no mission %lld, queue full %lld, jobs queued %d\n",
                static_cast<long long>(kImu), static_cast<long long>(kDgps), kRandom, static_cast<long long>(nan_sent),
                static_cast<long long>(dup_sent), static_cast<long long>(ooo_sent),
                static_cast<long long>(s.imu_received), static_cast<long long>(s.dgps_received),
                static_cast<long long>(s.imu_stored), static_cast<long long>(s.dgps_stored),
                static_cast<long long>(s.rejected_undecodable), static_cast<long long>(s.rejected_invalid),
                static_cast<long long>(s.rejected_duplicate), static_cast<long long>(s.rejected_out_of_order),
                static_cast<long long>(s.rejected_no_mission), static_cast<long long>(s.rejected_queue_full),
                s.jobs_queued);
    EXPECT_EQ(s.imu_received, 4 + kImu + kRandom + nan_sent + dup_sent + ooo_sent);
    EXPECT_EQ(s.dgps_received, kDgps + kRandom);
    EXPECT_EQ(s.rejected_undecodable, 3 * kRandom);
    EXPECT_EQ(s.rejected_invalid, nan_sent);
    EXPECT_EQ(s.rejected_duplicate, dup_sent);
    EXPECT_EQ(s.rejected_out_of_order, ooo_sent);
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
    EXPECT_EQ(m->state, storage::MissionState::Closed);
    storage::SampleReader reader(db);
    EXPECT_EQ(reader.count_imu(m->id), kImu);
    EXPECT_EQ(reader.count_dgps(m->id), kDgps);
    storage::JobQueue jobs(db);
    ASSERT_EQ(jobs.jobs_of(m->id).size(), 1u);
    EXPECT_EQ(jobs.jobs_of(m->id)[0].state, storage::JobState::Queued);
}

TEST_F(Geotrajd, KillNineMidStreamThenRestartLosesAndDuplicatesNothing) {
    constexpr int64_t kImu = 8000;
    std::random_device rd;
    const unsigned seed = rd();
    std::mt19937 rng(seed);
    const auto kill_after = std::chrono::milliseconds(std::uniform_int_distribution<int>(100, 400)(rng));

    auto daemon = start();
    pub_.send("GEOTRAJ_MISSION", mission_msg("crash", "C", geotraj::mission_t::OPEN));
    ASSERT_TRUE(wait_until(
        [&] {
            auto s = status_.latest();
            return s && s->num_open == 1;
        },
        5s));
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
        jobs.enqueue(other.id);
        ASSERT_TRUE(jobs.claim_next());
    }

    daemon = start();
    EXPECT_EQ(status_.latest()->num_open, 1); // the mission resumed
    EXPECT_EQ(status_.latest()->jobs_queued, 1);
    EXPECT_EQ(status_.latest()->jobs_running, 0);
    for (int64_t i = 0; i < kImu; ++i) { // the whole stream again
        pub_.send("GEOTRAJ_IMU", imu_msg("C", i));
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("crash", "C", geotraj::mission_t::CLOSE));
    ASSERT_TRUE(wait_until(
        [&] {
            auto s = status_.latest();
            return s && s->num_open == 0 && s->jobs_queued == 2;
        },
        10s));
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
                static_cast<long long>(s.rejected_duplicate + s.rejected_out_of_order), rows.size());
    EXPECT_EQ(rows.size(), static_cast<size_t>(kImu));
    EXPECT_EQ(stored.size(), rows.size()); // no duplicates
    for (int64_t t : committed) {
        EXPECT_TRUE(stored.count(t)) << "committed sample at " << t << " lost";
    }
    EXPECT_EQ(s.imu_stored + static_cast<int64_t>(committed.size()), kImu);
    EXPECT_EQ(s.rejected_duplicate + s.rejected_out_of_order, static_cast<int64_t>(committed.size()));
    EXPECT_EQ(storage::MissionRepo(db).find(mission_id)->state, storage::MissionState::Closed);
}

TEST_F(Geotrajd, RefusesABadConfigWithAReadableReason) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"recorder:\n  auto_close: 30\n", "unknown key 'recorder.auto_close'"},
        {"engine:\n  arc_length_s: banana\n", "arc_length_s"},
        {"colour: blue\n", "unknown section 'colour'"},
        {"log:\n  level: loud\n", "unknown log level 'loud'"},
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
