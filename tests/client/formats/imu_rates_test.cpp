// IMU text as rates: the trapezoid against an analytic signal, units, the column map, gaps;
// a logger polling faster than its sensor: stale reads dropped and counted, the poll times put
// back on the sensor's line; a noise-free file keeps its repeated values; the option parsers.
#include "client/formats/imu_text.hpp"
#include "client/formats/imu_text_format.hpp"
#include "service/nav/time.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;
constexpr double kG = 9.80665;

using test::error_of;

client::ImuTextFormat rates_format(const std::string &units, const std::string &columns = "sow,gx,gy,gz,ax,ay,az") {
    return client::make_imu_text_format("imu.txt", "rates", units, columns, "", "auto");
}

// w_x = A sin(W t) deg/s, w_y = -A/2 cos(W t) deg/s, f_z = B cos(W t) g: every increment is
// the exact integral over its interval to within the trapezoid's own error, dt^3/12 max|w''|.
TEST(ImuRates, TrapezoidAgainstAnAnalyticSignal) {
    const test::TempDir dir;
    const double A = 30.0, B = 1.2, W = 2.0 * M_PI * 1.5, dt = 0.01, t0 = 302400.0;
    std::string text;
    for (int k = 0; k <= 1000; ++k) {
        const double t = k * dt;
        char line[256];
        std::snprintf(line, sizeof line, "%.6f %.17g %.17g 0 0.001 -0.002 %.17g\n", t0 + t, A * std::sin(W * t),
                      -0.5 * A * std::cos(W * t), B * std::cos(W * t));
        text += line;
    }
    client::TextSeriesReport report;
    const auto imu = client::read_imu_text(dir.write("rates.txt", text), 2300, rates_format("g,deg/s"), &report);
    ASSERT_EQ(imu.size(), 1000u); // the first sample starts the integration
    EXPECT_EQ(report.rows, 1001u);
    EXPECT_EQ(report.samples, 1000u);
    EXPECT_EQ(report.rates_units, "g,deg/s");
    // |w''| <= A W^2; (1 + 1e-9) for the rounding of the increments themselves
    const double bound_w = (1.0 + 1e-9) * dt * dt * dt / 12.0 * A * kDeg * W * W;
    const double bound_f = (1.0 + 1e-9) * dt * dt * dt / 12.0 * B * kG * W * W;
    double worst = 0.0;
    for (std::size_t k = 0; k < imu.size(); ++k) {
        const double a = static_cast<double>(k) * dt, b = a + dt;
        EXPECT_EQ(imu[k].utime, nav::gps_to_utime(2300, t0 + b));
        EXPECT_NEAR(imu[k].dt_s, dt, 1e-12);
        const double wx = A * kDeg / W * (std::cos(W * a) - std::cos(W * b));
        const double wy = -0.5 * A * kDeg / W * (std::sin(W * b) - std::sin(W * a));
        const double fz = B * kG / W * (std::sin(W * b) - std::sin(W * a));
        EXPECT_LE(std::abs(imu[k].dtheta_b.x() - wx), bound_w) << k;
        EXPECT_LE(std::abs(imu[k].dtheta_b.y() - wy), 0.5 * bound_w) << k;
        EXPECT_NEAR(imu[k].dtheta_b.z(), 0.0, 1e-18);
        EXPECT_NEAR(imu[k].dvel_b.x(), 0.001 * kG * dt, 1e-15);
        EXPECT_NEAR(imu[k].dvel_b.y(), -0.002 * kG * dt, 1e-15);
        EXPECT_LE(std::abs(imu[k].dvel_b.z() - fz), bound_f) << k;
        worst = std::max(worst, std::abs(imu[k].dtheta_b.x() - wx) / bound_w);
    }
    std::printf("trapezoid on a %.1f Hz sine at 100 Hz: largest error %.6f of the bound dt^3/12 max|w''|\n",
                W / (2 * M_PI), worst);
    EXPECT_GT(worst, 0.5); // the bound is tight: the error is the trapezoid's, not something smaller or larger
}

// SI units, another column order, comma separators, a gap: the sample after the gap integrates
// its own rate over the nominal interval (the engine bridges the rest).
TEST(ImuRates, ColumnsUnitsAndGaps) {
    const test::TempDir dir;
    std::string text;
    for (int k = 0; k < 20; ++k) {
        if (k >= 8 && k < 13) {
            continue; // 50 ms lost
        }
        char line[160];
        std::snprintf(line, sizeof line, "%g, %g, -9.8, 0.5, %g, 0, %.2f, 7\n", 0.1 * k, 0.2, 0.01 * k,
                      100.0 + 0.01 * k);
        text += line;
    }
    client::TextSeriesReport report;
    const auto imu = client::read_imu_text(dir.write("rates.csv", text), std::nullopt,
                                           rates_format("m/s2,rad/s", "ax,ay,az,gx,gy,gz,sow,-"), &report);
    ASSERT_EQ(imu.size(), 14u);
    EXPECT_EQ(report.gaps, 1u);
    EXPECT_NEAR(report.longest_gap_s, 0.05, 1e-9);
    EXPECT_NEAR(imu[0].dvel_b.x(), 0.5 * (0.0 + 0.1) * 0.01, 1e-15);
    EXPECT_NEAR(imu[0].dtheta_b.x(), 0.5 * 0.01, 1e-15);
    EXPECT_NEAR(imu[0].dtheta_b.y(), 0.5 * (0.0 + 0.01) * 0.01, 1e-15);
    EXPECT_NEAR(imu[0].dvel_b.z(), -9.8 * 0.01, 1e-15);
    const nav::ImuSample &after = imu[7]; // row k = 13
    EXPECT_EQ(after.utime, nav::gps_to_utime(0, 100.13));
    EXPECT_NEAR(after.dt_s, 0.01, 1e-12);
    EXPECT_NEAR(after.dvel_b.x(), 1.3 * 0.01, 1e-15);
    EXPECT_NEAR(after.dtheta_b.y(), 0.13 * 0.01, 1e-15);
}

// A ~100 Hz sensor read by a logger every 6 to 9 ms: each poll writes the sensor's latest
// sample with the poll's time, so some samples are written twice. The stale reads are dropped
// (their count is known), and the fitted line gives the sensor's period and steady times.
TEST(PolledSamples, StaleReadsDroppedAndPollTimesFitted) {
    const test::TempDir dir;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> poll_ms(6, 9);
    std::normal_distribution<double> noise(0.0, 0.03);
    const double period_s = 0.00995, t0 = 1000.0;
    std::vector<double> sample_times;
    std::string text;
    std::size_t rows = 0, written_again = 0;
    int last_sample = -1;
    std::vector<double> values(6);
    for (double poll = t0 + 0.003; poll < t0 + 60.0; poll += 1e-3 * poll_ms(rng)) {
        const int k = static_cast<int>(std::floor((poll - t0) / period_s)); // the latest sample made
        if (k == last_sample) {
            ++written_again;
        } else {
            for (double &v : values) {
                v = std::round(noise(rng) * 1000.0) / 1000.0; // three decimals, as the walk's logger
            }
            values[5] += 1.0;
            sample_times.push_back(t0 + k * period_s);
            last_sample = k;
        }
        char line[200];
        std::snprintf(line, sizeof line, "%.6f %.3f %.3f %.3f %.3f %.3f %.3f\n", poll, values[0], values[1], values[2],
                      values[3], values[4], values[5]);
        text += line;
        ++rows;
    }
    const std::string path = dir.write("polled.txt", text);
    client::TextSeriesReport report;
    const auto imu = client::read_imu_text(path, std::nullopt, rates_format("g,deg/s"), &report);
    EXPECT_EQ(report.rows, rows);
    EXPECT_EQ(report.stale_reads, written_again);
    EXPECT_EQ(report.samples, sample_times.size() - 1);
    EXPECT_EQ(report.time_fit_lines, 1u);
    EXPECT_EQ(report.times_fitted, sample_times.size());
    EXPECT_NEAR(report.time_fit_period_s, period_s, 1e-7);
    // the fitted times are the sensor's plus the mean poll delay (about half a poll interval)
    double mean = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < imu.size(); ++k) {
        mean += nav::utime_to_s(imu[k].utime) - sample_times[k + 1];
    }
    mean /= static_cast<double>(imu.size());
    for (std::size_t k = 0; k < imu.size(); ++k) {
        worst = std::max(worst, std::abs(nav::utime_to_s(imu[k].utime) - sample_times[k + 1] - mean));
        EXPECT_NEAR(imu[k].dt_s, period_s, 1.1e-6); // the times are whole µs
    }
    std::printf("polled every 6-9 ms: %zu rows, %zu stale reads, period %.6f ms, residuals rms %.2f ms; fitted "
                "times late by %.2f ms on average, within %.3f ms of that\n",
                report.rows, report.stale_reads, report.time_fit_period_s * 1e3, report.time_fit_rms_s * 1e3,
                mean * 1e3, worst * 1e3);
    EXPECT_GT(mean, 0.0);
    EXPECT_LT(mean, 0.009);
    EXPECT_LT(worst, 0.05e-3);
    EXPECT_NE(client::describe_series(path, report).find(std::to_string(written_again) + " stale reads dropped"),
              std::string::npos);

    // as read, with --imu-time-fit none: the same samples on the poll times
    client::ImuTextFormat as_read = rates_format("g,deg/s");
    as_read.time_fit = client::TimeFit::None;
    client::TextSeriesReport report_as_read;
    const auto imu_as_read = client::read_imu_text(path, std::nullopt, as_read, &report_as_read);
    EXPECT_EQ(imu_as_read.size(), imu.size());
    EXPECT_EQ(report_as_read.stale_reads, written_again);
    EXPECT_EQ(report_as_read.times_fitted, 0u);
}

// A noise-free simulated file at a steady 100 Hz whose values stand still for a while: the
// repeats come one full period apart, they are samples, not stale reads.
TEST(PolledSamples, SteadyRepeatsOfANoiseFreeFileAreKept) {
    const test::TempDir dir;
    std::string text;
    for (int k = 0; k < 500; ++k) {
        const double v = k < 100 || k > 300 ? 0.001 * k : 0.1; // still from k = 100 to 300
        char line[160];
        std::snprintf(line, sizeof line, "%.2f %.6f 0 0 0 0 -9.8\n", 200.0 + 0.01 * k, v);
        text += line;
    }
    client::TextSeriesReport report;
    const auto imu = client::read_imu_text(dir.write("still.txt", text), std::nullopt, rates_format(""), &report);
    EXPECT_EQ(report.stale_reads, 0u);
    EXPECT_EQ(report.times_fitted, 0u);
    EXPECT_EQ(imu.size(), 499u);
    EXPECT_EQ(report.gaps, 0u);
}

TEST(ImuTextFormat, OptionsAndTheirErrors) {
    EXPECT_EQ(rates_format("g,deg/s").accel_to_si, kG);
    EXPECT_EQ(rates_format("g,deg/s").gyro_to_si, kDeg);
    EXPECT_EQ(rates_format("m/s^2,rad/s").accel_to_si, 1.0);
    const client::ImuColumns c = client::parse_imu_columns("ax,ay,az,gx,gy,gz,tick_ms");
    EXPECT_EQ(c.count, 7u);
    EXPECT_EQ(c.time, 6u);
    EXPECT_TRUE(c.tick_ms);
    EXPECT_EQ(c.gyro[2], 5u);
    EXPECT_EQ(c.accel[0], 0u);
    EXPECT_EQ(client::make_imu_text_format("/d/imu.csv", "rates", "", "ax,ay,az,gx,gy,gz,tick_ms", "", "auto").tag_path,
              "/d/imu.csv.tag");
    EXPECT_EQ(error_of([] { rates_format("g,deg"); }),
              "unknown --imu-units 'g,deg': expected ACCEL,GYRO with ACCEL m/s2 or g and GYRO rad/s or deg/s, such "
              "as g,deg/s");
    EXPECT_EQ(error_of([] {
                  client::make_imu_text_format("i", "increments", "g,deg/s", "sow,gx,gy,gz,ax,ay,az", "", "auto");
              }),
              "--imu-units applies to --imu-format rates (increments are in rad and m/s)");
    EXPECT_EQ(error_of([] { client::parse_imu_columns("sow,gx,gy,gz,ax,ay"); }),
              "--imu-columns 'sow,gx,gy,gz,ax,ay': name each of gx, gy, gz, ax, ay, az once (az is missing)");
    EXPECT_EQ(error_of([] { client::parse_imu_columns("sow,gx,gx,gz,ax,ay,az"); }),
              "--imu-columns 'sow,gx,gx,gz,ax,ay,az': name each of gx, gy, gz, ax, ay, az once (gx is given twice)");
    EXPECT_EQ(error_of([] { client::parse_imu_columns("gx,gy,gz,ax,ay,az"); }),
              "--imu-columns 'gx,gy,gz,ax,ay,az': name exactly one time column, sow or tick_ms");
    EXPECT_EQ(error_of([] { client::parse_imu_columns("t,gx,gy,gz,ax,ay,az"); }),
              "--imu-columns 't,gx,gy,gz,ax,ay,az': unknown column 't'; columns are sow or tick_ms, gx gy gz, ax ay "
              "az, and - for one to ignore");
    EXPECT_EQ(
        error_of([] { client::make_imu_text_format("i", "rates", "", "sow,gx,gy,gz,ax,ay,az", "x.tag", "auto"); }),
        "--imu-tag places a tick_ms column in time, and --imu-columns 'sow,gx,gy,gz,ax,ay,az' has none");
    const test::TempDir dir;
    const std::string path = dir.write("imu.csv", "x\n1,2,3,4,5,6,7\n1,2,3,4,5,6,8\n");
    EXPECT_EQ(error_of([&] {
                  client::read_imu_text(
                      path, std::nullopt,
                      client::make_imu_text_format(path, "rates", "", "ax,ay,az,gx,gy,gz,tick_ms", "", "auto"));
              }),
              path + ": the tick_ms column is placed in time by an RTKLIB time tag, and " + path +
                  ".tag does not exist (give the tag file with --imu-tag)");
    const std::string bad = dir.write("bad.txt", "1,2,,3,4,5,6\n");
    EXPECT_EQ(error_of([&] { client::read_imu_text(bad, std::nullopt); }), bad + ":1: empty field between commas");
}

} // namespace
