// The recorder's per-message checks without LCM: the queue, plausibility, who may speak,
// packets that are not well-formed encodings, and the conversion to rows.
#include "packet_mutator.hpp"
#include "service/recorder/bounded_queue.hpp"
#include "service/recorder/packet_decode.hpp"
#include "service/recorder/plausibility.hpp"
#include "service/recorder/sample_conversion.hpp"
#include "service/recorder/source_filter.hpp"
#include "service_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace geotraj::recorder {
namespace {

using service_test::dgps_msg;
using service_test::imu_msg;
using service_test::mission_msg;

// The queue between the LCM thread and the writer: samples fail at its capacity, control
// messages use the room kept for them, and everything comes out in the order it went in.
TEST(BoundedQueue, ControlMessagesUseTheReservedRoom) {
    BoundedQueue<int> q(3, 2);
    EXPECT_TRUE(q.try_push(1));
    EXPECT_TRUE(q.try_push(2));
    EXPECT_TRUE(q.try_push(3));
    EXPECT_FALSE(q.try_push(4)) << "a sample beyond the capacity is dropped";
    EXPECT_TRUE(q.try_push(100, true)) << "a control message is not";
    EXPECT_FALSE(q.try_push(5));
    EXPECT_TRUE(q.try_push(101, true));
    EXPECT_FALSE(q.try_push(102, true)) << "the reserve is bounded too";
    std::deque<int> out;
    q.pop_all(out, std::chrono::milliseconds(0));
    EXPECT_EQ(out, (std::deque<int>{1, 2, 3, 100, 101}));
    EXPECT_TRUE(q.try_push(6));
}

TEST(Plausibility, GoodSamplesPass) {
    EXPECT_EQ(implausible(imu_msg("A", 1)), "");
    EXPECT_EQ(implausible(dgps_msg("A", 1)), "");
}

TEST(Plausibility, ImuRejections) {
    auto m = imu_msg("A", 1);
    m.dvel[2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(implausible(m).find("dvel[2]"), std::string::npos) << implausible(m);
    m = imu_msg("A", 1);
    m.dtheta[0] = 1.0; // 200 rad/s at 200 Hz
    EXPECT_NE(implausible(m).find("dtheta[0]"), std::string::npos);
    m = imu_msg("A", 1);
    m.dt = 0.0;
    EXPECT_NE(implausible(m), "");
    m = imu_msg("A", 1);
    m.dt = std::numeric_limits<double>::infinity();
    EXPECT_NE(implausible(m), "");
    m = imu_msg("", 1);
    EXPECT_NE(implausible(m), "");
    m = imu_msg("A", 1);
    m.utime = 0;
    EXPECT_NE(implausible(m), "");
    m = imu_msg("A", 1);
    m.seq = -3;
    EXPECT_EQ(implausible(m), "seq -3 is negative");
}

TEST(Plausibility, DgpsRejections) {
    auto m = dgps_msg("A", 1);
    m.lat_deg = 91.0;
    EXPECT_NE(implausible(m).find("lat_deg"), std::string::npos);
    m = dgps_msg("A", 1);
    m.height_m = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(implausible(m).find("height_m"), std::string::npos);
    m = dgps_msg("A", 1);
    m.std_e_m = 0.0;
    EXPECT_NE(implausible(m).find("std_e_m"), std::string::npos);
    m = dgps_msg("A", 1);
    m.vel_ned[1] = 1e9;
    EXPECT_NE(implausible(m).find("vel_ned[1]"), std::string::npos);
    m.has_velocity = false; // the velocity is not looked at then
    EXPECT_EQ(implausible(m), "");
    m = dgps_msg("A", 1);
    m.fix_type = 9;
    EXPECT_NE(implausible(m).find("fix_type"), std::string::npos);
    m = dgps_msg("A", 1);
    m.num_sats = -1;
    EXPECT_NE(implausible(m).find("num_sats"), std::string::npos);
}

TEST(SourceFilter, EmptyListsAllowEveryName) {
    const SourceFilter all{RecorderConfig{}};
    EXPECT_FALSE(all.refuse_sample("anyone"));
    EXPECT_FALSE(all.refuse_control(mission_msg("m", "anyone", geotraj::mission_t::OPEN)));
}

TEST(SourceFilter, SamplesAndControlKeepToTheirLists) {
    RecorderConfig config;
    config.sources = {"D-GEOT", "D-GEOA"};
    config.control_sources = {"D-GEOT", "ops"};
    const SourceFilter f(config);
    EXPECT_FALSE(f.refuse_sample("D-GEOT"));
    EXPECT_FALSE(f.refuse_sample("D-GEOA"));
    EXPECT_EQ(f.refuse_sample("SIM"), Reason::SourceNotAllowed);
    EXPECT_FALSE(f.refuse_control(mission_msg("m", "D-GEOT", geotraj::mission_t::OPEN)));
    EXPECT_FALSE(f.refuse_control(mission_msg("m", "D-GEOT", geotraj::mission_t::CLOSE)));
    EXPECT_EQ(f.refuse_control(mission_msg("m", "D-GEOA", geotraj::mission_t::OPEN)), Reason::ControlNotAllowed);
    // "ops" may reprocess (the requester), but not open a mission of a platform "ops".
    EXPECT_FALSE(f.refuse_control(mission_msg("m", "ops", geotraj::mission_t::REPROCESS)));
    EXPECT_EQ(f.refuse_control(mission_msg("m", "ops", geotraj::mission_t::OPEN)), Reason::SourceNotAllowed);
    EXPECT_EQ(f.refuse_control(mission_msg("m", "mallory", geotraj::mission_t::REPROCESS)), Reason::ControlNotAllowed);
    config.control_sources = {"ops", ""};
    EXPECT_THROW(SourceFilter{config}, std::invalid_argument);
}

// Each message type decodes from its encoding, and the packets lcm-gen's decoder would throw on
// or allocate for are refused with a sentence naming the field.
TEST(PacketDecode, ValidEncodingsDecodeAndBrokenOnesSayWhy) {
    std::string why;
    const auto imu = service_test::encoding(imu_msg("D-GEOT", 7));
    const auto decoded = decode_packet(Kind::Imu, imu.bytes.data(), imu.bytes.size(), why);
    ASSERT_TRUE(decoded) << why;
    EXPECT_EQ(std::get<geotraj::imu_t>(*decoded).seq, 7);
    EXPECT_FALSE(decode_packet(Kind::Dgps, imu.bytes.data(), imu.bytes.size(), why));
    EXPECT_EQ(why, "the fingerprint is not the one of geotraj.dgps_t");

    auto bytes = imu.bytes;
    std::fill(bytes.begin() + 24, bytes.begin() + 28, 0); // source length 0 (std::length_error in lcm-gen's decoder)
    EXPECT_FALSE(decode_packet(Kind::Imu, bytes.data(), bytes.size(), why));
    EXPECT_EQ(why,
              "string 'source' has length 0 at byte 24 (" + std::to_string(imu.bytes.size() - 28) + " bytes left)");
    bytes = imu.bytes;
    bytes.push_back(0);
    EXPECT_FALSE(decode_packet(Kind::Imu, bytes.data(), bytes.size(), why));
    EXPECT_EQ(why, "1 byte after the end of the message");
    bytes = imu.bytes;
    bytes.resize(40);
    EXPECT_FALSE(decode_packet(Kind::Imu, bytes.data(), bytes.size(), why));
    EXPECT_NE(why.find("ends inside 'dtheta'"), std::string::npos) << why;

    auto open = mission_msg("m1", "D-GEOT", geotraj::mission_t::OPEN);
    open.num_settings = 1;
    open.setting_keys = {"lever_arm_m"};
    open.setting_values = {"0.1,0,-1"};
    const auto mission = service_test::encoding(open);
    ASSERT_TRUE(decode_packet(Kind::Mission, mission.bytes.data(), mission.bytes.size(), why)) << why;
    bytes = mission.bytes;
    const size_t count_at = mission.counts[0];
    for (size_t i = 0; i < 4; ++i) { // num_settings = 2^31 - 1: lcm-gen's decoder resizes to it first
        bytes[count_at + i] = i == 0 ? 0x7f : 0xff;
    }
    EXPECT_FALSE(decode_packet(Kind::Mission, bytes.data(), bytes.size(), why));
    EXPECT_NE(why.find("num_settings = 2147483647"), std::string::npos) << why;
    bytes = mission.bytes;
    bytes[count_at + 3] = 2; // two settings announced, one encoded
    EXPECT_FALSE(decode_packet(Kind::Mission, bytes.data(), bytes.size(), why));
    EXPECT_NE(why.find("ends inside 'setting_values'"), std::string::npos) << why;

    auto fix = service_test::encoding(dgps_msg("D-GEOT", 3));
    ASSERT_TRUE(decode_packet(Kind::Dgps, fix.bytes.data(), fix.bytes.size(), why)) << why;
    const size_t has_velocity_at = 24 + 4 + 7 + 6 * 8;
    ASSERT_EQ(fix.bytes[has_velocity_at], 1);
    fix.bytes[has_velocity_at] = 7;
    EXPECT_FALSE(decode_packet(Kind::Dgps, fix.bytes.data(), fix.bytes.size(), why));
    EXPECT_EQ(why, "boolean 'has_velocity' is 7 at byte " + std::to_string(has_velocity_at));
}

TEST(SampleConversion, DegreesBecomeRadians) {
    const auto m = dgps_msg("A", 3);
    const auto row = to_row(m, 7);
    EXPECT_EQ(row.mission_id, 7);
    EXPECT_EQ(row.utime, m.utime);
    EXPECT_DOUBLE_EQ(row.lat_rad, m.lat_deg * std::numbers::pi / 180.0);
    EXPECT_DOUBLE_EQ(row.lon_rad, m.lon_deg * std::numbers::pi / 180.0);
    EXPECT_EQ(row.h_m, m.height_m);
    EXPECT_EQ(row.fix_type, 4);
    const auto imu = to_row(imu_msg("A", 4), 7);
    EXPECT_EQ(imu.seq, 4);
    EXPECT_EQ(imu.dvel_mps[2], -0.049);
}

} // namespace
} // namespace geotraj::recorder
