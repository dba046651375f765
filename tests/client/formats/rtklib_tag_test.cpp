// RTKLIB time-tag files: small ones written here from the format's facts (src/stream.c: the
// 64-byte header with the start tick in its last 4 bytes, the GPST start as uint32 seconds
// since 1970 and a float64 fraction, then tick/position records), and the real walk's logger
// files (../shared/data/real/rtk-walk-0827/raw): its tag, and its IMU CSV read from rates in g
// and deg/s with ticks placed by that tag, against the numbers of the data set's README and the
// converted imu.txt beside it.
#include "client/formats/imu_text.hpp"
#include "client/formats/numeric_text.hpp"
#include "client/formats/rtklib_tag.hpp"
#include "service/adjust/imu_mounting.hpp"
#include "service/nav/time.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace geotraj;
const std::string kRaw = std::string(GEOTRAJ_SHARED_DATA) + "/real/rtk-walk-0827/raw/";
const std::string kWalk = std::string(GEOTRAJ_SHARED_DATA) + "/real/rtk-walk-0827/";
constexpr int64_t kGpsEpochUnix_s = 315964800; // 1980-01-06

using test::error_of;

void put_le(std::string &out, uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) {
        out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    }
}

// A tag file: header with `version` and the start tick, the start time, then the records.
std::string tag_bytes(const std::string &version, uint32_t start_tick, uint32_t seconds, double fraction,
                      const std::vector<std::pair<uint32_t, uint64_t>> &records, int position_bytes) {
    std::string out = "TIMETAG RTKLIB " + version;
    out.resize(60, '\0');
    put_le(out, start_tick, 4);
    put_le(out, seconds, 4);
    uint64_t bits = 0;
    std::memcpy(&bits, &fraction, sizeof bits);
    put_le(out, bits, 8);
    for (const auto &[tick, position] : records) {
        put_le(out, tick, 4);
        put_le(out, position, position_bytes);
    }
    return out;
}

TEST(RtklibTag, SmallFilesFromTheFormatsFacts) {
    const test::TempDir dir;
    // 2026-01-05 12:00:00.25 GPST = GPS week 2400, 129600.25 s (Monday 12:00)
    const uint32_t seconds = static_cast<uint32_t>(kGpsEpochUnix_s + 2400LL * 604800 + 129600);
    const std::string four =
        dir.write("a.tag", tag_bytes("2.4.3", 12345, seconds, 0.25, {{0, 0}, {100, 500}, {2000, 9000}}, 4));
    const client::RtklibTimeTag a = client::read_rtklib_tag(four);
    EXPECT_EQ(a.version, "2.4.3");
    EXPECT_EQ(a.start_tick_ms, 12345u);
    EXPECT_EQ(a.start_utime, nav::gps_to_utime(2400, 129600.25));
    EXPECT_EQ(a.position_bytes, 4);
    ASSERT_EQ(a.records.size(), 3u);
    EXPECT_EQ(a.records[1].tick_ms, 100u);
    EXPECT_EQ(a.records[2].position, 9000u);

    // 8-byte positions (RTKLIB's ::P=8): three records of 12 bytes are not whole 8-byte ones
    const std::string eight =
        dir.write("b.tag", tag_bytes("EX", 0, seconds, 0.5, {{5, 10}, {20, 5000000000ULL}, {40, 5000000100ULL}}, 8));
    const client::RtklibTimeTag b = client::read_rtklib_tag(eight);
    EXPECT_EQ(b.position_bytes, 8);
    ASSERT_EQ(b.records.size(), 3u);
    EXPECT_EQ(b.records[1].position, 5000000000ULL);

    const std::string junk = dir.write("c.tag", std::string(80, 'x'));
    EXPECT_EQ(error_of([&] { client::read_rtklib_tag(junk); }),
              junk + ": not an RTKLIB time tag file (no 64-byte \"TIMETAG RTKLIB\" header and start time)");
    const std::string cut = dir.write("d.tag", tag_bytes("2.4.3", 0, seconds, 0.0, {{0, 0}}, 4) + "abc");
    EXPECT_EQ(error_of([&] { client::read_rtklib_tag(cut); }),
              cut + ": the 11 bytes after the start time are not whole records of tick and file position (8 or 12 "
                    "bytes) that never go back");
    const std::string early = dir.write("e.tag", tag_bytes("2.4.3", 0, 1000, 0.0, {{0, 0}}, 4));
    EXPECT_EQ(error_of([&] { client::read_rtklib_tag(early); }),
              early + ": the start time (1000 s + 0 s since 1970) is not a time between 1980 and 2100");
    const std::string empty = dir.write("f.tag", tag_bytes("2.4.3", 0, seconds, 0.0, {}, 4));
    EXPECT_EQ(error_of([&] { client::read_rtklib_tag(empty); }),
              empty + ": no records after the start time (nothing was logged)");
    EXPECT_EQ(error_of([&] { client::read_rtklib_tag(dir.file("none.tag")); }),
              "cannot open " + dir.file("none.tag") + ": No such file or directory");
}

class RealWalkLogger : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir;
        for (const std::string &name :
             {std::string("raw/imu_1730.csv"), std::string("raw/imu_1730.csv.tag"), std::string("imu.txt")}) {
            const std::string to = dir_->file(std::filesystem::path(name).filename().string());
            const std::string cmd = "gzip -dc '" + kWalk + name + ".gz' > '" + to + "'";
            if (std::system(cmd.c_str()) != 0) {
                setup_error_ = "cannot unpack the walk: " + cmd;
            }
        }
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    void SetUp() override { ASSERT_TRUE(setup_error_.empty()) << setup_error_; }
    static std::string file(const std::string &name) { return dir_->file(name); }
    static client::ImuTextFormat walk_format() {
        return client::make_imu_text_format(file("imu_1730.csv"), "rates", "g,deg/s", "ax,ay,az,gx,gy,gz,tick_ms", "",
                                            "auto");
    }

private:
    static test::TempDir *dir_;
    static std::string setup_error_;
};
test::TempDir *RealWalkLogger::dir_ = nullptr;
std::string RealWalkLogger::setup_error_;

// The tag of the walk's IMU stream: the logger opened it at 408640.961 s of GPS week 2381 (the
// README's IMU start, 408640.954 s, is its first sample on the fitted line, below); one record
// per write; the last position is the CSV's size plus one byte a line (logged with CRLF,
// stored with LF).
TEST_F(RealWalkLogger, TagStartsTheStreamInWeek2381) {
    const client::RtklibTimeTag tag = client::read_rtklib_tag(file("imu_1730.csv.tag"));
    EXPECT_EQ(tag.version, "EX");
    EXPECT_EQ(nav::gps_week_of(tag.start_utime), 2381);
    EXPECT_NEAR(nav::gps_sow_of(tag.start_utime), 408640.961, 0.5e-6);
    EXPECT_EQ(tag.position_bytes, 4);
    ASSERT_EQ(tag.records.size(), 9560u);
    EXPECT_EQ(tag.records.back().tick_ms, 134271u);
    std::ifstream csv(file("imu_1730.csv"), std::ios::binary);
    std::size_t bytes = 0, lines = 0;
    for (char c; csv.get(c); ++bytes) {
        lines += c == '\n' ? 1 : 0;
    }
    EXPECT_EQ(tag.records.back().position, bytes + lines);
}

// README: first/last lines partial; 6958 of 20455 rows repeat the previous row (stale reads);
// 13497 samples on a line of period 9.9496 ms, residuals std 2.0 ms, 408640.954-408775.234 s.
TEST_F(RealWalkLogger, CsvRatesFromTicksAndTagAsTheReadmeCounts) {
    client::TextSeriesReport r;
    const auto imu = client::read_imu_text(file("imu_1730.csv"), 2381, walk_format(), &r);
    EXPECT_EQ(r.rows, 20455u);
    EXPECT_EQ(r.partial_lines, 2u);
    EXPECT_EQ(r.stale_reads, 6958u);
    EXPECT_EQ(r.duplicates_dropped, 0u);
    EXPECT_EQ(r.times_fitted, 13497u);
    EXPECT_EQ(r.time_fit_lines, 1u);
    EXPECT_EQ(r.times_kept_as_read, 0u);
    EXPECT_EQ(r.gaps, 0u);
    EXPECT_NEAR(r.time_fit_period_s, 9.9496e-3, 0.5e-7);
    EXPECT_NEAR(r.time_fit_rms_s, 2.0e-3, 0.05e-3);
    ASSERT_EQ(imu.size(), 13496u);
    EXPECT_NEAR(nav::gps_sow_of(imu.front().utime - nav::s_to_utime(imu.front().dt_s)), 408640.954, 0.5e-3);
    EXPECT_NEAR(nav::gps_sow_of(imu.back().utime), 408775.234, 0.5e-3);
    std::printf("%s\n", client::describe_series("imu_1730.csv", r).c_str());
}

// The same samples as the data set's own conversion (imu.txt: the same tick mapping, the
// stale reads dropped, the LS line, the axes turned forward = -y, right = -x, down = -z, the
// trapezoid): times within imu.txt's own error (rounded to 10 µs, and its line's period is
// 0.1 ppm off the exact least-squares one: 13 µs by the end), increments within the rounding
// of the interval to geotraj's integer microseconds (1 µs of 9.95 ms, 1e-4).
TEST_F(RealWalkLogger, MountedIncrementsAreTheConvertedFile) {
    std::vector<nav::ImuSample> imu = client::read_imu_text(file("imu_1730.csv"), 2381, walk_format());
    adjust::ImuMounting mounting;
    mounting.axes_sb = adjust::parse_imu_axes("-y,-x,-z");
    adjust::mount_imu(imu, mounting);
    const std::vector<nav::ImuSample> converted = client::read_imu_text(file("imu.txt"), 2381);
    ASSERT_EQ(imu.size(), converted.size());
    double worst_t = 0.0, worst_rel = 0.0;
    for (std::size_t k = 0; k < imu.size(); ++k) {
        worst_t = std::max(worst_t, std::abs(nav::utime_to_s(imu[k].utime - converted[k].utime)));
        for (int i = 0; i < 3; ++i) {
            const double a = converted[k].dtheta_b[i], v = converted[k].dvel_b[i];
            worst_rel = std::max(worst_rel, std::abs(imu[k].dtheta_b[i] - a) / (std::abs(a) + 1e-12));
            worst_rel = std::max(worst_rel, std::abs(imu[k].dvel_b[i] - v) / (std::abs(v) + 1e-12));
        }
    }
    std::printf("walk raw csv vs converted imu.txt: times within %.1f us, increments within %.2e (relative)\n",
                worst_t * 1e6, worst_rel);
    EXPECT_LE(worst_t, 15e-6);
    EXPECT_LT(worst_rel, 1.01e-4);
}

} // namespace
