// The recorder over real LCM (UDP multicast on loopback in a private network namespace)
// into a real SQLite file: counts exact, missions and jobs, bad input, resume, who may speak,
// mutated packets.
#include "packet_mutator.hpp"
#include "service/recorder/packet_decode.hpp"
#include "service/recorder/recorder.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "stored_mission.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <limits>
#include <random>

namespace geotraj::recorder {
namespace {

using namespace service_test;
using namespace std::chrono_literals;

class RecorderLcm : public ::testing::Test {
protected:
    std::unique_ptr<Recorder> start_recorder(RecorderConfig config = {}) {
        auto r = std::make_unique<Recorder>(kLcmUrl, db_path_, config);
        r->start();
        return r;
    }

    TempDir dir_;
    std::filesystem::path db_path_ = dir_.path() / "geotraj.sqlite";
    Publisher pub_;
};

TEST_F(RecorderLcm, StoresEveryMessageAndQueuesAJobOnClose) {
    auto rec = start_recorder();
    constexpr int64_t kImu = 4000; // 20 s at 200 Hz
    constexpr int64_t kDgps = 20;
    pub_.send("GEOTRAJ_MISSION", mission_msg("flight1", "D-GEOT", geotraj::mission_t::OPEN));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_opened == 1; }, 5s));
    for (int64_t i = 0; i < kImu; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i));
        if (i % 200 == 0) {
            pub_.send("GEOTRAJ_DGPS", dgps_msg("D-GEOT", i / 200));
        }
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("flight1", "D-GEOT", geotraj::mission_t::CLOSE, kT0 + 20'000'000));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_closed == 1; }, 10s));
    const RecorderStats s = rec->stats();
    std::printf("sent %lld IMU + %lld DGPS; received %lld + %lld, stored %lld + %lld, queue full %lld\n",
                static_cast<long long>(kImu), static_cast<long long>(kDgps), static_cast<long long>(s.imu_received),
                static_cast<long long>(s.dgps_received), static_cast<long long>(s.imu_stored),
                static_cast<long long>(s.dgps_stored), static_cast<long long>(s.rejected_queue_full));
    EXPECT_EQ(s.imu_received, kImu);
    EXPECT_EQ(s.dgps_received, kDgps);
    EXPECT_EQ(s.imu_stored, kImu);
    EXPECT_EQ(s.dgps_stored, kDgps);
    EXPECT_EQ(s.jobs_queued, 1);
    EXPECT_TRUE(s.open.empty());
    rec->stop();

    storage::Database db(db_path_);
    storage::MissionRepo missions(db);
    const auto m = missions.find_by_name("flight1");
    ASSERT_TRUE(m);
    EXPECT_EQ(m->state, storage::MissionState::Closed);
    EXPECT_EQ(m->closed_utime, kT0 + 20'000'000);
    storage::SampleReader reader(db);
    EXPECT_EQ(reader.count_imu(m->id), kImu);
    EXPECT_EQ(reader.count_dgps(m->id), kDgps);
    const auto fixes = reader.read_dgps(m->id);
    ASSERT_EQ(fixes.size(), static_cast<size_t>(kDgps));
    EXPECT_NEAR(fixes[0].lat_rad, 48.0 * 3.141592653589793 / 180.0, 1e-12); // degrees -> radians
    storage::JobQueue jobs(db);
    const auto list = jobs.jobs_of(m->id);
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0].state, storage::JobState::Queued);
}

// A flood of samples fills the writer's queue (capacity 1, most samples are dropped); 20
// missions of other platforms opened and closed in the middle of the flood all arrive (their
// mission_t use the room kept for control), and close by their CLOSE, not by the idle timer.
TEST_F(RecorderLcm, ControlMessagesAreNeverDroppedByAFullQueue) {
    RecorderConfig config;
    config.queue_capacity = 1;
    config.auto_close_after = std::chrono::hours(1);
    auto rec = start_recorder(config);
    pub_.send("GEOTRAJ_MISSION", mission_msg("flood", "P9", geotraj::mission_t::OPEN));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_opened == 1; }, 5s));
    constexpr int kMissions = 20;
    // "m7", "Q7": appended to a string, as GCC 12 warns wrongly (-Wrestrict) on literal + to_string
    const auto name = [](const char *prefix, int64_t k) { return std::string(prefix).append(std::to_string(k)); };
    constexpr int64_t kImu = 4000;
    for (int64_t i = 0; i < kImu; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("P9", i));
        const int64_t k = i / 100;
        if (k < kMissions && i % 100 == 50) {
            pub_.send("GEOTRAJ_MISSION", mission_msg(name("m", k), name("Q", k), geotraj::mission_t::OPEN));
        } else if (k < kMissions && i % 100 == 80) {
            pub_.send("GEOTRAJ_MISSION",
                      mission_msg(name("m", k), name("Q", k), geotraj::mission_t::CLOSE, kT0 + 1'000'000 + k));
        }
    }
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_closed == kMissions; }, 10s))
        << rec->stats().missions_opened << " opened, " << rec->stats().missions_closed << " closed";
    rec->stop(); // the writer has committed everything it took
    const RecorderStats s = rec->stats();
    std::printf("queue capacity 1: %lld IMU received, %lld stored, %lld dropped as queue full; %d missions opened "
                "and closed in the flood\n",
                static_cast<long long>(s.imu_received), static_cast<long long>(s.imu_stored),
                static_cast<long long>(s.rejected_queue_full), kMissions);
    EXPECT_GT(s.rejected_queue_full, 0) << "the queue was full";
    EXPECT_EQ(s.imu_stored + s.rejected_queue_full, s.imu_received);
    EXPECT_EQ(s.missions_opened, kMissions + 1);
    storage::Database db(db_path_);
    storage::MissionRepo missions(db);
    for (int k = 0; k < kMissions; ++k) {
        const auto m = missions.find_by_name(name("m", k));
        ASSERT_TRUE(m) << k;
        EXPECT_EQ(m->state, storage::MissionState::Closed);
        EXPECT_EQ(m->closed_utime, kT0 + 1'000'000 + k) << "closed by its CLOSE message";
    }
}

TEST_F(RecorderLcm, BadInputIsCountedByReasonAndNeverStored) {
    auto rec = start_recorder();
    std::mt19937 rng(12345);
    std::uniform_int_distribution<int> len(1, 300), byte(0, 255);
    constexpr int kRandom = 50;
    for (const char *channel : {"GEOTRAJ_IMU", "GEOTRAJ_DGPS", "GEOTRAJ_MISSION"}) {
        for (int k = 0; k < kRandom; ++k) {
            std::vector<uint8_t> bytes(static_cast<size_t>(len(rng)));
            for (auto &b : bytes) {
                b = static_cast<uint8_t>(byte(rng));
            }
            pub_.send_raw(channel, bytes);
        }
    }
    // No mission yet: 10 IMU and 3 DGPS.
    for (int64_t i = 0; i < 10; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("P1", i));
    }
    for (int64_t i = 0; i < 3; ++i) {
        pub_.send("GEOTRAJ_DGPS", dgps_msg("P1", i));
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("bad1", "P1", geotraj::mission_t::OPEN));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_opened == 1; }, 5s));
    int64_t good_imu = 0, good_dgps = 0, sent_imu = 10, sent_dgps = 3;
    auto imu = [&](geotraj::imu_t m) {
        pub_.send("GEOTRAJ_IMU", m);
        ++sent_imu;
    };
    auto dgps = [&](geotraj::dgps_t m) {
        pub_.send("GEOTRAJ_DGPS", m);
        ++sent_dgps;
    };
    for (int64_t i = 100; i < 200; ++i) { // good
        imu(imu_msg("P1", i));
        ++good_imu;
    }
    imu(imu_msg("P1", 199)); // duplicate of the previous sample
    imu(imu_msg("P1", 150)); // duplicate of a stored one
    auto other = imu_msg("P1", 199);
    other.dtheta[0] = 0.01;
    imu(other); // conflicting: the previous sample's time, other values
    auto late = imu_msg("P1", 150);
    late.utime += 1000;
    imu(late); // out of order: earlier than the latest, at a time not recorded
    auto nan = imu_msg("P1", 200);
    nan.dvel[1] = std::numeric_limits<double>::quiet_NaN();
    imu(nan); // invalid
    auto absurd = imu_msg("P1", 201);
    absurd.dtheta[2] = 1e6;
    imu(absurd);             // invalid
    imu(imu_msg("P1", 210)); // good, seq gap: 200..209 missing (10)
    ++good_imu;
    dgps(dgps_msg("P1", 0));
    dgps(dgps_msg("P1", 1));
    dgps(dgps_msg("P1", 1)); // duplicate
    auto early = dgps_msg("P1", 0);
    early.utime += 500'000;
    dgps(early); // out of order
    auto far = dgps_msg("P1", 2);
    far.lat_deg = 123.0;
    dgps(far); // invalid
    auto inf = dgps_msg("P1", 3);
    inf.std_d_m = std::numeric_limits<double>::infinity();
    dgps(inf);               // invalid
    dgps(dgps_msg("P1", 5)); // good, seq gap: 2..4 missing (3)
    good_dgps += 3;
    imu(imu_msg("OTHER", 5)); // a source with no mission
    pub_.send("GEOTRAJ_MISSION", mission_msg("bad1", "P1", geotraj::mission_t::CLOSE, kT0 + 60'000'000));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_closed == 1; }, 10s));

    const RecorderStats s = rec->stats();
    std::printf("received %lld IMU, %lld DGPS, %lld mission; stored %lld + %lld; undecodable %lld, invalid %lld, "
                "duplicate %lld, conflicting %lld, out of order %lld, no mission %lld, missing by seq %lld\n",
                static_cast<long long>(s.imu_received), static_cast<long long>(s.dgps_received),
                static_cast<long long>(s.mission_received), static_cast<long long>(s.imu_stored),
                static_cast<long long>(s.dgps_stored), static_cast<long long>(s.rejected_undecodable),
                static_cast<long long>(s.rejected_invalid), static_cast<long long>(s.rejected_duplicate),
                static_cast<long long>(s.rejected_conflicting), static_cast<long long>(s.rejected_out_of_order),
                static_cast<long long>(s.rejected_no_mission), static_cast<long long>(s.missing_by_seq));
    EXPECT_EQ(s.imu_received, kRandom + sent_imu);
    EXPECT_EQ(s.dgps_received, kRandom + sent_dgps);
    EXPECT_EQ(s.mission_received, kRandom + 2);
    EXPECT_EQ(s.rejected_undecodable, 3 * kRandom);
    EXPECT_EQ(s.rejected_no_mission, 10 + 3 + 1);
    EXPECT_EQ(s.rejected_duplicate, 3);
    EXPECT_EQ(s.rejected_conflicting, 1);
    EXPECT_EQ(s.rejected_out_of_order, 2);
    EXPECT_EQ(s.rejected_implausible_time, 0);
    EXPECT_EQ(s.rejected_invalid, 4);
    EXPECT_EQ(s.missing_by_seq, 10 + 3);
    EXPECT_EQ(s.rejected_queue_full, 0);
    EXPECT_EQ(s.imu_stored, good_imu);
    EXPECT_EQ(s.dgps_stored, good_dgps);
    rec->stop();

    storage::Database db(db_path_);
    storage::MissionRepo missions(db);
    const auto m = missions.find_by_name("bad1");
    ASSERT_TRUE(m);
    storage::SampleReader reader(db);
    EXPECT_EQ(reader.count_imu(m->id), good_imu);
    EXPECT_EQ(reader.count_dgps(m->id), good_dgps);
    // The mission keeps what it lost by sequence number.
    EXPECT_EQ(m->imu_missing_by_seq, 10);
    EXPECT_EQ(m->dgps_missing_by_seq, 3);
}

TEST_F(RecorderLcm, IdleMissionClosesByItselfAndAbortQueuesNothing) {
    RecorderConfig config;
    config.auto_close_after = 300ms;
    auto rec = start_recorder(config);
    pub_.send("GEOTRAJ_MISSION", mission_msg("idle", "A", geotraj::mission_t::OPEN));
    pub_.send("GEOTRAJ_MISSION", mission_msg("aborted", "B", geotraj::mission_t::OPEN));
    for (int64_t i = 0; i < 50; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("A", i));
        pub_.send("GEOTRAJ_IMU", imu_msg("B", i));
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("aborted", "B", geotraj::mission_t::ABORT));
    ASSERT_TRUE(
        wait_until([&] { return rec->stats().missions_closed == 1 && rec->stats().missions_aborted == 1; }, 5s));
    EXPECT_EQ(rec->stats().jobs_queued, 1);
    rec->stop();
    storage::Database db(db_path_);
    storage::MissionRepo missions(db);
    storage::JobQueue jobs(db);
    const auto idle = missions.find_by_name("idle");
    const auto aborted = missions.find_by_name("aborted");
    ASSERT_TRUE(idle && aborted);
    EXPECT_EQ(idle->state, storage::MissionState::Closed);
    EXPECT_EQ(idle->closed_utime, kT0 + 49 * kImuPeriodUs); // its last sample's own time
    EXPECT_EQ(aborted->state, storage::MissionState::Aborted);
    EXPECT_EQ(jobs.jobs_of(idle->id).size(), 1u);
    EXPECT_TRUE(jobs.jobs_of(aborted->id).empty());
}

TEST_F(RecorderLcm, RestartResumesTheOpenMissionWithoutDuplicates) {
    {
        auto rec = start_recorder();
        pub_.send("GEOTRAJ_MISSION", mission_msg("resumed", "R", geotraj::mission_t::OPEN));
        ASSERT_TRUE(wait_until([&] { return rec->stats().missions_opened == 1; }, 5s));
        for (int64_t i = 0; i < 300; ++i) {
            pub_.send("GEOTRAJ_IMU", imu_msg("R", i));
        }
        ASSERT_TRUE(wait_until([&] { return rec->stats().imu_stored == 300; }, 5s));
    } // stopped without a CLOSE
    auto rec = start_recorder();
    ASSERT_EQ(rec->stats().open.size(), 1u);
    EXPECT_EQ(rec->stats().open[0].mission, "resumed");
    for (int64_t i = 0; i < 500; ++i) { // the first 300 again, then 200 new
        pub_.send("GEOTRAJ_IMU", imu_msg("R", i));
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("resumed", "R", geotraj::mission_t::CLOSE));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_closed == 1; }, 10s));
    const RecorderStats s = rec->stats();
    EXPECT_EQ(s.imu_stored, 200);
    EXPECT_EQ(s.rejected_duplicate, 300) << "the 300 stored before the restart";
    EXPECT_EQ(s.rejected_out_of_order, 0);
    rec->stop();
    storage::Database db(db_path_);
    storage::SampleReader reader(db);
    storage::MissionRepo missions(db);
    EXPECT_EQ(reader.count_imu(missions.find_by_name("resumed")->id), 500);
}

TEST_F(RecorderLcm, ReprocessQueuesAnotherJobWithItsSettings) {
    auto rec = start_recorder();
    pub_.send("GEOTRAJ_MISSION", mission_msg("again", "S", geotraj::mission_t::OPEN));
    pub_.send("GEOTRAJ_IMU", imu_msg("S", 0));
    pub_.send("GEOTRAJ_MISSION", mission_msg("again", "S", geotraj::mission_t::CLOSE));
    auto re = mission_msg("again", "", geotraj::mission_t::REPROCESS);
    re.num_settings = 1;
    re.setting_keys = {"arc_length_s"};
    re.setting_values = {"30"};
    pub_.send("GEOTRAJ_MISSION", re);
    ASSERT_TRUE(wait_until([&] { return rec->stats().jobs_queued == 2; }, 5s));
    rec->stop();
    storage::Database db(db_path_);
    storage::MissionRepo missions(db);
    storage::JobQueue jobs(db);
    const auto list = jobs.jobs_of(missions.find_by_name("again")->id);
    ASSERT_EQ(list.size(), 2u);
    EXPECT_TRUE(list[0].settings.empty());
    EXPECT_EQ(list[1].settings.at("arc_length_s"), "30");
}

// recorder.sources and recorder.control_sources: what unlisted names send is dropped and
// counted by reason, before it takes room in the queue; the listed ones record and reprocess.
TEST_F(RecorderLcm, OnlyListedSourcesAreRecordedAndOnlyListedNamesControlMissions) {
    RecorderConfig config;
    config.sources = {"D-GEOT", "D-GEOA"};
    config.control_sources = {"D-GEOT", "ops"};
    auto rec = start_recorder(config);
    constexpr int64_t kImu = 400;
    pub_.send("GEOTRAJ_MISSION", mission_msg("listed", "D-GEOT", geotraj::mission_t::OPEN));
    pub_.send("GEOTRAJ_MISSION", mission_msg("no-control", "D-GEOA", geotraj::mission_t::OPEN)); // control
    pub_.send("GEOTRAJ_MISSION", mission_msg("stranger", "SIM", geotraj::mission_t::OPEN));      // control
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_opened == 1; }, 5s));
    for (int64_t i = 0; i < kImu; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i));
        pub_.send("GEOTRAJ_IMU", imu_msg("SIM", i)); // source not allowed
        if (i % 200 == 0) {
            pub_.send("GEOTRAJ_DGPS", dgps_msg("D-GEOT", i / 200));
            pub_.send("GEOTRAJ_DGPS", dgps_msg("SIM", i / 200));    // source not allowed
            pub_.send("GEOTRAJ_DGPS", dgps_msg("D-GEOA", i / 200)); // allowed, but its OPEN was not
        }
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("listed", "D-GEOT", geotraj::mission_t::CLOSE, kT0 + 2'000'000));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_closed == 1; }, 10s));
    pub_.send("GEOTRAJ_MISSION", mission_msg("listed", "mallory", geotraj::mission_t::REPROCESS)); // control
    pub_.send("GEOTRAJ_MISSION", mission_msg("listed", "ops", geotraj::mission_t::REPROCESS));
    ASSERT_TRUE(wait_until([&] { return rec->stats().jobs_queued == 2; }, 5s));
    rec->stop();
    const RecorderStats s = rec->stats();
    std::printf("listed D-GEOT: %lld IMU + %lld DGPS stored; dropped: source not allowed %lld, control not allowed "
                "%lld, no mission %lld\n",
                static_cast<long long>(s.imu_stored), static_cast<long long>(s.dgps_stored),
                static_cast<long long>(s.rejected_source_not_allowed),
                static_cast<long long>(s.rejected_control_not_allowed), static_cast<long long>(s.rejected_no_mission));
    EXPECT_EQ(s.imu_stored, kImu);
    EXPECT_EQ(s.dgps_stored, 2);
    EXPECT_EQ(s.rejected_source_not_allowed, kImu + 2);
    EXPECT_EQ(s.rejected_control_not_allowed, 3);
    EXPECT_EQ(s.rejected_no_mission, 2);
    EXPECT_EQ(s.mission_rejected, 3);
    EXPECT_EQ(s.missions_opened, 1);
    EXPECT_EQ(s.jobs_queued, 2); // the close and the reprocess request of "ops"

    storage::Database db(db_path_);
    storage::MissionRepo missions(db);
    EXPECT_FALSE(missions.find_by_name("no-control"));
    EXPECT_FALSE(missions.find_by_name("stranger"));
    const auto m = missions.find_by_name("listed");
    ASSERT_TRUE(m);
    EXPECT_EQ(storage::SampleReader(db).count_imu(m->id), kImu);
    EXPECT_EQ(storage::JobQueue(db).jobs_of(m->id).size(), 2u);
}

// Mutated valid encodings on every channel (service_packet_fuzz_test runs many more through the
// same decoder without the network), interleaved with a valid platform's stream: the recorder
// keeps running, counts every packet, stores every valid sample.
TEST_F(RecorderLcm, MutatedPacketsOnEveryChannelAreCountedAndLoseNothingElse) {
    constexpr uint64_t kSeed = 911;
    constexpr int64_t kValidImu = 2000;
    constexpr int kMutatedPerValid = 6; // 4,000 mutated packets per channel
    const auto t0 = std::chrono::steady_clock::now();
    RecorderConfig config;
    config.auto_close_after = std::chrono::hours(1);
    auto rec = start_recorder(config);
    pub_.send("GEOTRAJ_MISSION", mission_msg("valid", "D-GEOT", geotraj::mission_t::OPEN));
    pub_.send("GEOTRAJ_MISSION", mission_msg("fz", "FZ", geotraj::mission_t::OPEN));
    ASSERT_TRUE(wait_until([&] { return rec->stats().missions_opened == 2; }, 5s));

    static constexpr std::array<const char *, kKinds> kChannels = {"GEOTRAJ_IMU", "GEOTRAJ_DGPS", "GEOTRAJ_MISSION"};
    PacketMutator mutator(kSeed);
    std::array<int64_t, kKinds> sent{}, malformed{};
    int64_t valid_dgps = 0, k = 0;
    for (int64_t i = 0; i < kValidImu; ++i) {
        pub_.send("GEOTRAJ_IMU", imu_msg("D-GEOT", i));
        if (i % 200 == 0) {
            pub_.send("GEOTRAJ_DGPS", dgps_msg("D-GEOT", i / 200));
            ++valid_dgps;
        }
        for (int j = 0; j < kMutatedPerValid; ++j, ++k) {
            const auto kind = static_cast<size_t>(k % static_cast<int64_t>(kKinds));
            Encoding base = kind == 0   ? encoding(imu_msg("FZ", i))
                            : kind == 1 ? encoding(dgps_msg("FZ", i / 200))
                                        : encoding(mission_msg(std::string("fz-").append(std::to_string(k % 5)), "FZ",
                                                               static_cast<int8_t>(1 + k % 4), kT0 + i * kImuPeriodUs));
            size_t mutation = 0;
            const std::vector<uint8_t> packet = mutator.mutate(base, mutation);
            std::string why;
            malformed[kind] += decode_packet(static_cast<Kind>(kind), packet.data(), packet.size(), why) ? 0 : 1;
            ++sent[kind];
            pub_.send_raw(kChannels[kind], packet);
        }
    }
    pub_.send("GEOTRAJ_MISSION", mission_msg("valid", "D-GEOT", geotraj::mission_t::CLOSE, kT0 + 11'000'000));
    const int64_t valid_mission_sent = 3;
    ASSERT_TRUE(wait_until(
        [&] {
            const RecorderStats s = rec->stats();
            return s.mission_received == sent[2] + valid_mission_sent && s.queue_depth == 0;
        },
        10s));
    rec->stop();
    const RecorderStats s = rec->stats();
    std::printf("seed %llu: %lld mutated IMU, %lld DGPS, %lld mission packets (%lld, %lld, %lld malformed) in %.1f s; "
                "undecodable %lld, invalid %lld, duplicate %lld, conflicting %lld, out of order %lld, implausible "
                "time %lld, no mission %lld, queue full %lld; valid platform %lld IMU + %lld DGPS sent\n",
                static_cast<unsigned long long>(kSeed), static_cast<long long>(sent[0]),
                static_cast<long long>(sent[1]), static_cast<long long>(sent[2]), static_cast<long long>(malformed[0]),
                static_cast<long long>(malformed[1]), static_cast<long long>(malformed[2]),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                static_cast<long long>(s.rejected_undecodable), static_cast<long long>(s.rejected_invalid),
                static_cast<long long>(s.rejected_duplicate), static_cast<long long>(s.rejected_conflicting),
                static_cast<long long>(s.rejected_out_of_order), static_cast<long long>(s.rejected_implausible_time),
                static_cast<long long>(s.rejected_no_mission), static_cast<long long>(s.rejected_queue_full),
                static_cast<long long>(kValidImu), static_cast<long long>(valid_dgps));
    EXPECT_EQ(s.imu_received, kValidImu + sent[0]);
    EXPECT_EQ(s.dgps_received, valid_dgps + sent[1]);
    EXPECT_EQ(s.mission_received, sent[2] + valid_mission_sent);
    EXPECT_EQ(s.rejected_undecodable, malformed[0] + malformed[1] + malformed[2]);
    EXPECT_EQ(s.rejected_queue_full, 0);
    EXPECT_EQ(s.imu_received, s.imu_stored + s.imu_rejected) << "every IMU packet stored or counted by one reason";
    EXPECT_EQ(s.dgps_received, s.dgps_stored + s.dgps_rejected);

    storage::Database db(db_path_);
    const auto valid = stored_mission(db, "valid");
    ASSERT_TRUE(valid);
    EXPECT_EQ(valid->state, storage::MissionState::Closed);
    EXPECT_EQ(valid->imu, kValidImu);
    EXPECT_EQ(valid->dgps, valid_dgps);
}

} // namespace
} // namespace geotraj::recorder
