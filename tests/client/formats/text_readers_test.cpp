// The KF-GINS text readers: round trips through files, comments, blank lines, GPS weeks.
#include "client/formats/gnss_text.hpp"
#include "client/formats/imu_text.hpp"
#include "client/formats/truth_nav.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;

[[gnu::format(printf, 1, 2)]] std::string fmt(const char *format, ...) {
    char buf[512];
    std::va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    return buf;
}

TEST(ImuText, RoundTripWithCommentsAndBlankLines) {
    const test::TempDir dir;
    std::string text = "# KF-GINS IMU file\n\n";
    for (int k = 0; k < 5; ++k) {
        const double t = 302400.0 + 0.005 * k;
        text += fmt("%.9f %.17g %.17g %.17g %.17g %.17g %.17g\r\n", t, 1e-6 * k, -2e-6, 3e-7, 0.01 * k, -0.002, -0.049);
        if (k == 2) {
            text += "   # a comment in the middle\n\t\n";
        }
    }
    const std::string path = dir.write("imu.txt", text);
    const auto imu = client::read_imu_text(path, 2300);
    ASSERT_EQ(imu.size(), 5u);
    for (int k = 0; k < 5; ++k) {
        const auto &s = imu[static_cast<std::size_t>(k)];
        EXPECT_EQ(s.utime, nav::gps_to_utime(2300, 302400.0 + 0.005 * k));
        EXPECT_DOUBLE_EQ(s.dt_s, 0.005);
        EXPECT_EQ(s.dtheta_b, Eigen::Vector3d(1e-6 * k, -2e-6, 3e-7));
        EXPECT_EQ(s.dvel_b, Eigen::Vector3d(0.01 * k, -0.002, -0.049));
    }
}

TEST(ImuText, WithoutWeekTimesFromZeroAndDtFromTheNominalInterval) {
    const test::TempDir dir;
    const std::string path = dir.write("imu.txt", "0 0 0 0 0 0 -0.098\n0.01 0 0 0 0 0 -0.098\n0.0201 0 0 0 0 0 0\n"
                                                  "0.0401 1 2 3 4 5 6\n");
    client::TextSeriesReport report;
    const auto imu = client::read_imu_text(path, std::nullopt, &report);
    ASSERT_EQ(imu.size(), 4u);
    EXPECT_EQ(imu[0].utime, 0);
    EXPECT_EQ(imu[1].utime, 10000);
    EXPECT_EQ(imu[3].utime, 40100);
    EXPECT_DOUBLE_EQ(imu[0].dt_s, 0.0101) << "the first row: the nominal (median) interval";
    EXPECT_DOUBLE_EQ(imu[1].dt_s, 0.01) << "within 1.5 nominal: the row's own interval";
    EXPECT_DOUBLE_EQ(imu[2].dt_s, 0.0101);
    EXPECT_DOUBLE_EQ(imu[3].dt_s, 0.0101) << "after a gap: the nominal interval, the rest is left to bridge";
    EXPECT_EQ(report.gaps, 1u);
    EXPECT_NEAR(report.longest_gap_s, 0.0099, 1e-12);
    EXPECT_EQ(report.duplicates_dropped, 0u);
}

// A logger that wrote records twice and lost some: exact duplicates dropped and counted, the
// gaps found against the nominal rate and reported, the week rollover followed.
TEST(ImuText, DuplicatesGapsAndWeekRollover) {
    const test::TempDir dir;
    std::string text;
    const auto row = [](double t, double v) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "%.3f 0 0 %.6f 0 0 -0.098\n", t, v);
        return std::string(buf);
    };
    double t = 604799.0;
    for (int i = 0; i < 300; ++i, t += 0.01) {
        const double sow = t >= 604800.0 ? t - 604800.0 : t;
        if (i >= 100 && i < 150) {
            continue; // a 0.5 s dropout across the week's end
        }
        text += row(sow, 1e-5 * i);
        if (i % 10 == 3) {
            text += row(sow, 1e-5 * i); // written twice
        }
    }
    const std::string path = dir.write("imu.txt", text);
    client::TextSeriesReport report;
    const auto imu = client::read_imu_text(path, 2400, &report);
    ASSERT_EQ(imu.size(), 250u);
    EXPECT_EQ(report.rows, 275u);
    EXPECT_EQ(report.duplicates_dropped, 25u);
    EXPECT_EQ(report.gaps, 1u);
    EXPECT_NEAR(report.longest_gap_s, 0.5, 1e-9);
    EXPECT_NEAR(report.total_gap_s, 0.5, 1e-9);
    EXPECT_EQ(report.week_rollovers, 1);
    EXPECT_EQ(imu.back().utime, nav::gps_to_utime(2401, 604799.0 + 2.99 - 604800.0));
    for (std::size_t i = 1; i < imu.size(); ++i) {
        ASSERT_GT(imu[i].utime, imu[i - 1].utime);
        ASSERT_NEAR(imu[i].dt_s, 0.01, 1e-9);
    }
    EXPECT_EQ(client::describe_series("imu.txt", report),
              "imu.txt: 275 rows, nominal interval 0.010000 s; 25 exact duplicates dropped; 1 gaps (longest 0.500 s, "
              "0.500 s in all) left to the adjustment to bridge; seconds of week wrapped to 0 1 times (week rollover)");
}

TEST(GnssText, SevenColumnRoundTrip) {
    const test::TempDir dir;
    const std::string path = dir.write("gnss.txt", "# sow lat lon h sn se sd\n"
                                                   "100.0 -33.87000000001 151.21000000002 2000.125 0.05 0.06 0.08\n"
                                                   "101.0 -33.87 151.2101 2001.5 0.05 0.05 0.09\n");
    const auto fixes = client::read_gnss_text(path, std::nullopt);
    ASSERT_EQ(fixes.size(), 2u);
    EXPECT_EQ(fixes[0].utime, 100'000'000);
    EXPECT_DOUBLE_EQ(fixes[0].pos.lat_rad, -33.87000000001 * kDeg);
    EXPECT_DOUBLE_EQ(fixes[0].pos.lon_rad, 151.21000000002 * kDeg);
    EXPECT_DOUBLE_EQ(fixes[0].pos.h_m, 2000.125);
    EXPECT_EQ(fixes[0].std_ned_m, Eigen::Vector3d(0.05, 0.06, 0.08));
    EXPECT_FALSE(fixes[0].has_velocity);
    EXPECT_EQ(fixes[0].fix_type, 4);
    EXPECT_EQ(fixes[1].utime, 101'000'000);
}

TEST(GnssText, ThirteenColumnsCarryVelocity) {
    const test::TempDir dir;
    const std::string path =
        dir.write("gnss.txt", "1000.5 45.5 -120.25 300.0 0.02 0.02 0.04 1.5 -70.25 0.125 0.01 0.011 0.02\n"
                              "1001.5 45.5 -120.24 300.0 0.02 0.02 0.04 1.5 -70.25 0.125 0.01 0.011 0.02\n");
    const auto fixes = client::read_gnss_text(path, 2400);
    ASSERT_EQ(fixes.size(), 2u);
    EXPECT_EQ(fixes[0].utime, nav::gps_to_utime(2400, 1000.5));
    EXPECT_TRUE(fixes[0].has_velocity);
    EXPECT_EQ(fixes[0].vel_n, Eigen::Vector3d(1.5, -70.25, 0.125));
    EXPECT_EQ(fixes[0].std_vel_ned_mps, Eigen::Vector3d(0.01, 0.011, 0.02));
    EXPECT_DOUBLE_EQ(fixes[0].pos.lon_rad, -120.25 * kDeg);
}

void expect_attitude(const nav::NavState &x, double roll_deg, double pitch_deg, double yaw_deg) {
    const nav::Euler e = nav::quat_to_euler(x.q_bn);
    EXPECT_NEAR(e.roll_rad, roll_deg * kDeg, 1e-12);
    EXPECT_NEAR(e.pitch_rad, pitch_deg * kDeg, 1e-12);
    EXPECT_NEAR(nav::wrap_pi(e.yaw_rad - yaw_deg * kDeg), 0.0, 1e-12);
}

TEST(TruthNav, ElevenColumnsWithWeek) {
    const test::TempDir dir;
    const std::string path = dir.write("truth.nav", "2300 345600.000 30.5 114.25 20.5 1 2 3 1.5 -2.5 135.0\n"
                                                    "2300 345600.005 30.5 114.25 20.5 1 2 3 1.5 -2.5 -179.0\n");
    const auto with_week = client::read_truth_nav(path, 2300);
    ASSERT_EQ(with_week.size(), 2u);
    EXPECT_EQ(with_week[0].utime, nav::gps_to_utime(2300, 345600.0));
    EXPECT_EQ(with_week[1].utime, nav::gps_to_utime(2300, 345600.005));
    EXPECT_DOUBLE_EQ(with_week[0].pos.lat_rad, 30.5 * kDeg);
    EXPECT_DOUBLE_EQ(with_week[0].pos.h_m, 20.5);
    EXPECT_EQ(with_week[0].vel_n, Eigen::Vector3d(1, 2, 3));
    expect_attitude(with_week[0], 1.5, -2.5, 135.0);
    expect_attitude(with_week[1], 1.5, -2.5, -179.0);
    // without --gps-week, times are seconds of week 0 like those of the IMU and GNSS files
    const auto no_week = client::read_truth_nav(path, std::nullopt);
    EXPECT_EQ(no_week[0].utime, 345'600'000'000);
}

TEST(TruthNav, TenColumnsWithoutWeek) {
    const test::TempDir dir;
    const std::string path =
        dir.write("truth.txt", "0.000000000 -33.87 151.21 2000.0 0.0 70.0 0.0 0.0 0.0 90.0\n"
                               "0.010000000 -33.87 151.2100075 2000.0 0.0 70.0 0.0 15.0 0.0 -90.0\n");
    const auto truth = client::read_truth_nav(path, std::nullopt);
    ASSERT_EQ(truth.size(), 2u);
    EXPECT_EQ(truth[0].utime, 0);
    EXPECT_EQ(truth[1].utime, 10000);
    EXPECT_DOUBLE_EQ(truth[1].pos.lon_rad, 151.2100075 * kDeg);
    expect_attitude(truth[0], 0.0, 0.0, 90.0);
    expect_attitude(truth[1], 15.0, 0.0, -90.0);
    const auto in_week = client::read_truth_nav(path, 2000);
    EXPECT_EQ(in_week[1].utime, nav::gps_to_utime(2000, 0.01));
}

} // namespace
