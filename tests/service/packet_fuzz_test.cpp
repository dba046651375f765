// Mutated valid encodings of each channel the recorder listens to, through its real decode
// (decode_packet) and ingest path (Ingest on a real SQLite file), interleaved with the valid
// stream of another platform. Every packet is either refused with a reason or decoded to a
// message whose encoding is exactly the packet; every decoded sample is stored or counted by
// one reason; the valid stream is stored whole. A fixed seed makes a failure reproducible; the
// seed and the counts are printed.
#include "packet_mutator.hpp"
#include "service/recorder/ingest.hpp"
#include "service/recorder/packet_decode.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "stored_mission.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>

namespace geotraj::recorder {
namespace {

using namespace std::chrono_literals;
using namespace service_test;

// The messages the mutations start from: samples and controls of platform "FZ" (which records
// a mission of its own) and requests of "ops".
Encoding fuzz_base(Kind kind, int64_t k) {
    switch (kind) {
    case Kind::Imu:
        return encoding(imu_msg("FZ", k));
    case Kind::Dgps:
        return encoding(dgps_msg("FZ", k / 200));
    case Kind::Mission:
        break;
    }
    static constexpr std::array<int8_t, 4> kActions = {geotraj::mission_t::OPEN, geotraj::mission_t::CLOSE,
                                                       geotraj::mission_t::ABORT, geotraj::mission_t::REPROCESS};
    const int8_t action = kActions[static_cast<size_t>(k) % kActions.size()];
    auto m = mission_msg(std::string("fz-").append(std::to_string(k % 7)),
                         action == geotraj::mission_t::REPROCESS ? "ops" : "FZ", action, kT0 + k * kImuPeriodUs);
    m.setting_keys = {"lever_arm_m", "arc_length_s"};
    m.setting_values = {"0.1,-0.2,-1", "30"};
    m.num_settings = 2;
    return encoding(m);
}

template <class M> std::vector<uint8_t> reencoded(const Message &msg) { return encode(std::get<M>(msg)); }

TEST(PacketFuzz, MutatedEncodingsAreCountedNeverCrashAndLoseNothingElse) {
    constexpr uint64_t kSeed = 20260611;
    constexpr int64_t kValidImu = 6000;  // 30 s at 200 Hz of the valid platform
    constexpr int kMutatedPerValid = 20; // 120,000 mutated packets, 40,000 per channel
    const auto t0 = std::chrono::steady_clock::now();

    TempDir dir;
    storage::Database db(dir.path() / "geotraj.sqlite");
    RecorderConfig config;
    config.auto_close_after = 1h;
    RecorderCounters counters;
    Ingest ingest(db, config, counters);
    const SteadyTime s0 = std::chrono::steady_clock::now();
    const auto received = [&](int64_t utime) { return s0 + std::chrono::microseconds(utime - kT0); };
    ingest.process({mission_msg("valid", "D-GEOT", geotraj::mission_t::OPEN), received(kT0)});
    ingest.process({mission_msg("fz", "FZ", geotraj::mission_t::OPEN), received(kT0)});

    PacketMutator mutator(kSeed);
    std::array<std::array<int64_t, PacketMutator::kNames.size()>, kKinds> sent{}, refused{};
    std::array<int64_t, kKinds> decoded{};
    int64_t reencode_mismatches = 0, valid_dgps = 0;
    int64_t k = 0;
    for (int64_t i = 0; i < kValidImu; ++i) {
        const int64_t utime = imu_msg("D-GEOT", i).utime;
        ingest.process({imu_msg("D-GEOT", i), received(utime)});
        if (i % 200 == 0) {
            ingest.process({dgps_msg("D-GEOT", i / 200), received(utime)});
            ++valid_dgps;
        }
        for (int j = 0; j < kMutatedPerValid; ++j, ++k) {
            const auto kind = static_cast<Kind>(k % static_cast<int64_t>(kKinds));
            const auto kind_index = static_cast<size_t>(kind);
            size_t mutation = 0;
            const std::vector<uint8_t> packet = mutator.mutate(fuzz_base(kind, k), mutation);
            ++sent[kind_index][mutation];
            std::string why;
            const std::optional<Message> msg = decode_packet(kind, packet.data(), packet.size(), why);
            if (!msg) {
                EXPECT_FALSE(why.empty());
                ++refused[kind_index][mutation];
                continue;
            }
            ++decoded[kind_index];
            const std::vector<uint8_t> again = kind == Kind::Imu    ? reencoded<geotraj::imu_t>(*msg)
                                               : kind == Kind::Dgps ? reencoded<geotraj::dgps_t>(*msg)
                                                                    : reencoded<geotraj::mission_t>(*msg);
            reencode_mismatches += again == packet ? 0 : 1;
            ingest.process({*msg, received(utime)});
        }
    }
    ingest.process(
        {mission_msg("valid", "D-GEOT", geotraj::mission_t::CLOSE, kT0 + 31'000'000), received(kT0 + 31'000'000)});
    ingest.stop();
    const RecorderStats s = counters.snapshot();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::printf("seed %llu: %lld mutated packets in %.1f s\n", static_cast<unsigned long long>(kSeed),
                static_cast<long long>(k), seconds);
    static constexpr std::array<const char *, kKinds> kKindNames = {"imu_t", "dgps_t", "mission_t"};
    for (size_t kind = 0; kind < kKinds; ++kind) {
        std::printf("  %-9s decoded %5lld:", kKindNames[kind], static_cast<long long>(decoded[kind]));
        for (size_t m = 0; m < PacketMutator::kNames.size(); ++m) {
            if (sent[kind][m] > 0) {
                std::printf(" %s %lld/%lld refused;", PacketMutator::kNames[m],
                            static_cast<long long>(refused[kind][m]), static_cast<long long>(sent[kind][m]));
            }
        }
        std::printf("\n");
    }
    std::printf("  stored %lld IMU + %lld DGPS; rejected invalid %lld, duplicate %lld, conflicting %lld, out of "
                "order %lld, implausible time %lld, no mission %lld; %lld missions opened\n",
                static_cast<long long>(s.imu_stored), static_cast<long long>(s.dgps_stored),
                static_cast<long long>(s.rejected_invalid), static_cast<long long>(s.rejected_duplicate),
                static_cast<long long>(s.rejected_conflicting), static_cast<long long>(s.rejected_out_of_order),
                static_cast<long long>(s.rejected_implausible_time), static_cast<long long>(s.rejected_no_mission),
                static_cast<long long>(s.missions_opened));

    EXPECT_EQ(reencode_mismatches, 0) << "a packet was taken that is not the encoding of what it decoded to";
    for (size_t kind = 0; kind < kKinds; ++kind) {
        // No shorter, longer or foreign packet is ever a message.
        for (const size_t always : {size_t{1}, size_t{2}, size_t{6}}) {
            EXPECT_EQ(refused[kind][always], sent[kind][always]) << PacketMutator::kNames[always];
        }
        EXPECT_GT(decoded[kind], 0) << "some mutations keep a well-formed message";
    }
    EXPECT_GT(refused[2][4], 0) << "num_settings counts that do not fit are refused";
    // The valid platform lost nothing.
    const auto valid = stored_mission(db, "valid");
    ASSERT_TRUE(valid);
    EXPECT_EQ(valid->state, storage::MissionState::Closed);
    EXPECT_EQ(valid->imu, kValidImu);
    EXPECT_EQ(valid->dgps, valid_dgps);
    // Every decoded sample ended stored or counted by one reason.
    EXPECT_EQ(kValidImu + decoded[0], s.imu_stored + s.imu_rejected);
    EXPECT_EQ(valid_dgps + decoded[1], s.dgps_stored + s.dgps_rejected);
}

} // namespace
} // namespace geotraj::recorder
