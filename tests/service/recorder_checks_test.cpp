// The recorder's per-sample checks without LCM: plausibility and time/sequence order.
#include "service/recorder/bounded_queue.hpp"
#include "service/recorder/plausibility.hpp"
#include "service/recorder/sample_conversion.hpp"
#include "service/recorder/series_check.hpp"
#include "service_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace geotraj::recorder {
namespace {

using service_test::dgps_msg;
using service_test::imu_msg;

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

TEST(SeriesCheck, DuplicatesOutOfOrderAndGaps) {
    SeriesCheck s;
    int64_t missing = -1;
    EXPECT_EQ(s.check(100, 5, missing), Order::Accept);
    EXPECT_EQ(missing, 0);
    EXPECT_EQ(s.check(100, 6, missing), Order::Duplicate);
    EXPECT_EQ(s.check(99, 6, missing), Order::OutOfOrder);
    EXPECT_EQ(s.check(110, 9, missing), Order::Accept);
    EXPECT_EQ(missing, 3); // 6, 7 and 8 never arrived
    EXPECT_EQ(s.check(120, 10, missing), Order::Accept);
    EXPECT_EQ(missing, 0);
    s.prime(1000, 50);
    EXPECT_EQ(s.check(1000, 51, missing), Order::Duplicate);
    s.reset();
    EXPECT_EQ(s.check(1, 0, missing), Order::Accept);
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
