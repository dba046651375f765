// Times on the command line: GPS seconds of week and UTC ISO 8601 against known instants.
#include "client/cli/time_arg.hpp"

#include "service/nav/time.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace geotraj::client {
namespace {

std::string error_of(const std::string &text, std::optional<int> week) {
    try {
        parse_time_arg(text, week);
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return "no error";
}

TEST(TimeArg, GpsSecondsOfWeek) {
    EXPECT_EQ(parse_time_arg("151234.5", 2400), nav::gps_to_utime(2400, 151234.5));
    EXPECT_EQ(parse_time_arg("0", 2048), nav::gps_to_utime(2048, 0.0));
}

TEST(TimeArg, UtcAgainstTheSecondWeekRollover) {
    // GPS week 2048 began 2019-04-07 00:00:00 GPS time = 2019-04-06 23:59:42 UTC (GPS-UTC 18 s).
    EXPECT_EQ(parse_time_arg("2019-04-06T23:59:42Z", std::nullopt), nav::gps_to_utime(2048, 0.0));
    EXPECT_EQ(parse_time_arg("2019-04-07T00:00:00Z", std::nullopt), nav::gps_to_utime(2048, 18.0));
    EXPECT_EQ(parse_time_arg("2019-04-07T00:00:00.25", std::nullopt), nav::gps_to_utime(2048, 18.25));
    EXPECT_EQ(parse_time_arg("2019-04-07T02:00:00+02:00", std::nullopt), nav::gps_to_utime(2048, 18.0));
    // The GPS epoch itself.
    EXPECT_EQ(parse_time_arg("1980-01-06T00:00:00Z", std::nullopt), 0);
}

TEST(TimeArg, TheLeapSecondOf2017) {
    // 2016-12-31T23:59:60 was inserted: one UTC second later is two GPS seconds later.
    const int64_t before = parse_time_arg("2016-12-31T23:59:59Z", std::nullopt);
    const int64_t after = parse_time_arg("2017-01-01T00:00:00Z", std::nullopt);
    EXPECT_EQ(after - before, 2 * nav::kMicrosPerSecond);
    EXPECT_EQ(format_utc_iso(before), "2016-12-31T23:59:59.000Z");
    EXPECT_EQ(format_utc_iso(after), "2017-01-01T00:00:00.000Z");
}

TEST(TimeArg, FormatIsTheInverseOfParse) {
    for (const char *text : {"2026-12-14T03:42:41.125Z", "2000-02-29T12:00:00.000Z", "1999-12-31T23:59:59.999Z"}) {
        EXPECT_EQ(format_utc_iso(parse_time_arg(text, std::nullopt)), text);
    }
    EXPECT_EQ(format_utc_iso(nav::gps_to_utime(2048, 18.0)), "2019-04-07T00:00:00.000Z");
}

TEST(TimeArg, BadTimesSayWhy) {
    EXPECT_EQ(error_of("151234.5", std::nullopt),
              "bad time '151234.5': GPS seconds of week need --gps-week (or give UTC as YYYY-MM-DDThh:mm:ssZ)");
    EXPECT_EQ(error_of("700000", 2400), "bad time '700000': GPS seconds of week must be in [0, 604800)");
    EXPECT_EQ(error_of("-1", 2400), "bad time '-1': GPS seconds of week must be in [0, 604800)");
    EXPECT_EQ(error_of("noon", 2400), "bad time 'noon': neither GPS seconds of week nor UTC YYYY-MM-DDThh:mm:ss[.s]Z");
    EXPECT_EQ(error_of("2026-02-30T00:00:00Z", std::nullopt),
              "bad time '2026-02-30T00:00:00Z': no such date or time of day");
    EXPECT_EQ(error_of("2026-01-05 12:00", std::nullopt),
              "bad time '2026-01-05 12:00': expected YYYY-MM-DDThh:mm:ss[.s][Z|+hh:mm]");
    EXPECT_EQ(error_of("2026-01-05T12:00:00Zx", std::nullopt),
              "bad time '2026-01-05T12:00:00Zx': unexpected 'x' after the time");
    EXPECT_EQ(error_of("1979-01-05T12:00:00Z", std::nullopt),
              "bad time '1979-01-05T12:00:00Z': before the GPS epoch 1980-01-06");
    EXPECT_EQ(error_of("", 2400), "bad time '': empty");
    EXPECT_EQ(error_of("10", 2'000'000'000), "bad time '10': the GPS week must be in [0, 100000]");
}

} // namespace
} // namespace geotraj::client
