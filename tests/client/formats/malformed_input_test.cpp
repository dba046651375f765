// Every malformed input of the text readers stops reading with a message that names the
// file, the line and what is wrong.
#include "client/formats/gnss_text.hpp"
#include "client/formats/imu_text.hpp"
#include "client/formats/truth_nav.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace {

using namespace geotraj;

// The message of the exception fn throws ("" when it does not throw).
std::string error_of(const std::function<void()> &fn) {
    try {
        fn();
    } catch (const std::exception &e) {
        return e.what();
    }
    return "";
}

std::string imu_error(const test::TempDir &dir, const std::string &text) {
    const std::string path = dir.write("imu.txt", text);
    return error_of([&] { client::read_imu_text(path, std::nullopt); });
}

std::string gnss_error(const test::TempDir &dir, const std::string &text) {
    const std::string path = dir.write("gnss.txt", text);
    return error_of([&] { client::read_gnss_text(path, std::nullopt); });
}

std::string truth_error(const test::TempDir &dir, const std::string &text) {
    const std::string path = dir.write("truth.nav", text);
    return error_of([&] { client::read_truth_nav(path, 2300); });
}

const std::string kImuRow = " 0 0 0 0 0 -0.098\n";

TEST(MalformedInput, ImuWrongColumnCount) {
    const test::TempDir dir;
    EXPECT_EQ(imu_error(dir, "# header\n0.01" + kImuRow + "0.02 0 0 0 0 0\n"),
              dir.file("imu.txt") + ":3: expected 7 numbers, found 6");
    EXPECT_EQ(imu_error(dir, "0.01 1 2 3 4 5 6 7\n"), dir.file("imu.txt") + ":1: expected 7 numbers, found 8");
}

TEST(MalformedInput, ImuNotANumber) {
    const test::TempDir dir;
    EXPECT_EQ(imu_error(dir, "0.01" + kImuRow + "0.02 0 0 abc 0 0 -0.098\n"),
              dir.file("imu.txt") + ":2: not a number: 'abc'");
    EXPECT_EQ(imu_error(dir, "0.01" + kImuRow + "0.02 0 0 1.5x 0 0 -0.098\n"),
              dir.file("imu.txt") + ":2: not a number: '1.5x'");
    EXPECT_EQ(imu_error(dir, "0.01;0;0;0;0;0;0\n"), dir.file("imu.txt") + ":1: not a number: '0.01;0;0;0;0;0;0'");
}

TEST(MalformedInput, ImuNonFinite) {
    const test::TempDir dir;
    EXPECT_EQ(imu_error(dir, "0.01 nan 0 0 0 0 -0.098\n"), dir.file("imu.txt") + ":1: not a finite number: 'nan'");
    EXPECT_EQ(imu_error(dir, "0.01" + kImuRow + "0.02 0 0 0 0 0 -inf\n"),
              dir.file("imu.txt") + ":2: not a finite number: '-inf'");
    EXPECT_EQ(imu_error(dir, "0.01 1e999 0 0 0 0 -0.098\n"), dir.file("imu.txt") + ":1: not a finite number: '1e999'");
}

TEST(MalformedInput, ImuTimeDoesNotIncrease) {
    const test::TempDir dir;
    EXPECT_EQ(imu_error(dir, "1234.49" + kImuRow + "1234.5" + kImuRow + "\n1234.5 0 0 0 0 0 -0.097\n"),
              dir.file("imu.txt") + ":4: time 1234.5 repeats line 2 with other values");
    EXPECT_EQ(imu_error(dir, "10" + kImuRow + "9.99" + kImuRow),
              dir.file("imu.txt") + ":2: time 9.99 goes back from 10 on line 1");
    // an exact duplicate is dropped, not an error
    EXPECT_EQ(imu_error(dir, "1234.49" + kImuRow + "1234.5" + kImuRow + "\n1234.5" + kImuRow), "");
}

// Times that are no second of week: an error naming the line, no overflow in the µs arithmetic.
TEST(MalformedInput, AbsurdTimes) {
    const test::TempDir dir;
    EXPECT_EQ(imu_error(dir, "1e300" + kImuRow),
              dir.file("imu.txt") + ":1: time 1e+300 s is not a GPS second of week (0 to 604800)");
    EXPECT_EQ(imu_error(dir, "0.01" + kImuRow + "604800.5" + kImuRow),
              dir.file("imu.txt") + ":2: time 604800.5 s is not a GPS second of week (0 to 604800)");
    EXPECT_EQ(imu_error(dir, "-0.01" + kImuRow),
              dir.file("imu.txt") + ":1: time -0.01 s is not a GPS second of week (0 to 604800)");
    EXPECT_EQ(gnss_error(dir, "1e18 45 10 100 0.1 0.1 0.2\n"),
              dir.file("gnss.txt") + ":1: time 1e+18 s is not a GPS second of week (0 to 604800)");
    const std::string truth = dir.write("truth.nav", "2300 1e300 45 10 100 0 0 0 0 0 0\n");
    EXPECT_EQ(error_of([&] { client::read_truth_nav(truth, 2300); }),
              truth + ":1: time 1e+300 s is not a GPS second of week (0 to 604800)");
}

TEST(MalformedInput, ImuSingleRow) {
    const test::TempDir dir;
    EXPECT_EQ(imu_error(dir, "0.01" + kImuRow),
              dir.file("imu.txt") + ": only one IMU row; the sample interval needs at least two");
}

TEST(MalformedInput, MissingAndEmptyFiles) {
    const test::TempDir dir;
    const std::string missing = dir.file("missing.txt");
    EXPECT_EQ(error_of([&] { client::read_imu_text(missing, std::nullopt); }),
              "cannot open " + missing + ": No such file or directory");
    EXPECT_EQ(error_of([&] { client::read_gnss_text(dir.file(""), std::nullopt); }),
              "cannot open " + dir.file("") + ": it is a directory");
    EXPECT_EQ(imu_error(dir, ""), dir.file("imu.txt") + ": no data");
    EXPECT_EQ(gnss_error(dir, "# only a comment\n\n   \n"), dir.file("gnss.txt") + ": no data");
    EXPECT_EQ(truth_error(dir, "\n"), dir.file("truth.nav") + ": no data");
}

TEST(MalformedInput, GnssColumns) {
    const test::TempDir dir;
    EXPECT_EQ(gnss_error(dir, "1 45 10 100 0.1 0.1 0.2 1\n"),
              dir.file("gnss.txt") + ":1: expected 7 or 13 numbers, found 8");
    EXPECT_EQ(gnss_error(dir, "1 45 10 100 0.1 0.1 0.2\n2 45 10 100 0.1 0.1 0.2 0 0 0 0.1 0.1 0.1\n"),
              dir.file("gnss.txt") + ":2: expected 7 numbers, found 13 (line 1 has 7)");
}

TEST(MalformedInput, GnssValues) {
    const test::TempDir dir;
    EXPECT_EQ(gnss_error(dir, "1 45 10 100 0.1 0.1 0.2\n2 45 10 abc 0.1 0.1 0.2\n"),
              dir.file("gnss.txt") + ":2: not a number: 'abc'");
    EXPECT_EQ(gnss_error(dir, "1 45 10 100 0.1 0 0.2\n"),
              dir.file("gnss.txt") + ":1: position std must be positive, found 0");
    EXPECT_EQ(gnss_error(dir, "1 45 10 100 0.1 0.1 0.2 0 0 0 0.1 -0.1 0.1\n"),
              dir.file("gnss.txt") + ":1: velocity std must be positive, found -0.1");
    EXPECT_EQ(gnss_error(dir, "1 95 10 100 0.1 0.1 0.2\n"),
              dir.file("gnss.txt") + ":1: latitude 95 deg is outside [-90, 90]");
    EXPECT_EQ(gnss_error(dir, "1 45 10 100 0.1 0.1 0.2\n1 45 10 100.5 0.1 0.1 0.2\n"),
              dir.file("gnss.txt") + ":2: time 1 repeats line 1 with other values");
    EXPECT_EQ(gnss_error(dir, "1 45 10 100 0.1 0.1 0.2\n1 45 10 100 0.1 0.1 0.2\n"), "") << "exact duplicate dropped";
    EXPECT_EQ(gnss_error(dir, "1 45 10 inf 0.1 0.1 0.2\n"), dir.file("gnss.txt") + ":1: not a finite number: 'inf'");
}

TEST(MalformedInput, TruthRows) {
    const test::TempDir dir;
    EXPECT_EQ(truth_error(dir, "1 45 10 100 0 0 0 0 0\n"),
              dir.file("truth.nav") + ":1: expected 10 or 11 numbers, found 9");
    EXPECT_EQ(truth_error(dir, "2300 1 45 10 100 0 0 0 0 0 0\n2300 2 45 10 100 0 0 0 0 NaN 0\n"),
              dir.file("truth.nav") + ":2: not a finite number: 'NaN'");
    EXPECT_EQ(truth_error(dir, "2300.5 1 45 10 100 0 0 0 0 0 0\n"),
              dir.file("truth.nav") + ":1: GPS week 2300.5 is not a week number");
    EXPECT_EQ(truth_error(dir, "2300 2 45 10 100 0 0 0 0 0 0\n2300 1.5 45 10 100 0 0 0 0 0 0\n"),
              dir.file("truth.nav") + ":2: time 1.5 does not increase (previous 2)");
}

} // namespace
