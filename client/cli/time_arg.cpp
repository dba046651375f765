// GPS time <-> UTC. GPS time runs without leap seconds from 1980-01-06 00:00:00 UTC; UTC has
// had 18 leap seconds inserted since then (IERS Bulletin C; IS-GPS-200 §20.3.3.5.2.4).
#include "client/cli/time_arg.hpp"

#include "service/nav/time.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace geotraj::client {

namespace {

constexpr int64_t kGpsEpochUnixS = 315'964'800; // 1980-01-06T00:00:00Z in seconds since 1970
// The largest GPS week accepted (the year 3896): far inside int64 µs, so no time arithmetic overflows.
constexpr int kMaxGpsWeek = 100'000;

// Days since 1970-01-01 of a proleptic Gregorian date, and back (the days_from_civil and
// civil_from_days algorithms of H. Hinnant, "chrono-Compatible Low-Level Date Algorithms").
int64_t days_from_civil(int64_t y, int m, int d) {
    y -= m <= 2 ? 1 : 0;
    const int64_t era = (y >= 0 ? y : y - 399) / 400;
    const int64_t yoe = y - era * 400;
    const int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    const int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + doe - 719468;
}

struct Civil {
    int64_t y;
    int m;
    int d;
};

Civil civil_from_days(int64_t z) {
    z += 719468;
    const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
    const int64_t doe = z - era * 146097;
    const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    const int64_t mp = (5 * doy + 2) / 153;
    const int d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
    const int m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
    return {yoe + era * 400 + (m <= 2 ? 1 : 0), m, d};
}

// The UTC days (y, m, 1) from which GPS - UTC grew by one second each.
constexpr std::array<std::array<int, 2>, 18> kLeapSecondStarts{{{1981, 7},
                                                                {1982, 7},
                                                                {1983, 7},
                                                                {1985, 7},
                                                                {1988, 1},
                                                                {1990, 1},
                                                                {1991, 1},
                                                                {1992, 7},
                                                                {1993, 7},
                                                                {1994, 7},
                                                                {1996, 1},
                                                                {1997, 7},
                                                                {1999, 1},
                                                                {2006, 1},
                                                                {2009, 1},
                                                                {2012, 7},
                                                                {2015, 7},
                                                                {2017, 1}}};

[[noreturn]] void bad_time(std::string_view text, const std::string &why) {
    throw std::runtime_error("bad time '" + std::string(text) + "': " + why);
}

// Reads exactly `n` digits at text[pos].
int digits(std::string_view text, size_t pos, size_t n, std::string_view whole) {
    int value = 0;
    if (pos + n > text.size()) {
        bad_time(whole, "expected YYYY-MM-DDThh:mm:ss[.s][Z|+hh:mm]");
    }
    const auto [end, ec] = std::from_chars(text.data() + pos, text.data() + pos + n, value);
    if (ec != std::errc() || end != text.data() + pos + n) {
        bad_time(whole, "expected YYYY-MM-DDThh:mm:ss[.s][Z|+hh:mm]");
    }
    return value;
}

void expect(std::string_view text, size_t pos, char c, std::string_view whole) {
    if (pos >= text.size() || text[pos] != c) {
        bad_time(whole, "expected YYYY-MM-DDThh:mm:ss[.s][Z|+hh:mm]");
    }
}

// µs on the GPS time scale of a civil date and time of day (whole seconds `second`, checked by
// the caller, and `micros`), `offset_min` minutes ahead of UTC; on the UTC scale (with the leap
// seconds since 1980) when `utc`, else already on the GPS scale. Throws std::runtime_error
// "no such date or time of day" or "before the GPS epoch 1980-01-06".
int64_t civil_to_utime(int year, int month, int day, int hour, int minute, int64_t second, int64_t micros,
                       int offset_min, bool utc) {
    const int64_t days = days_from_civil(year, month, day);
    const Civil back = civil_from_days(days);
    if (month < 1 || month > 12 || back.m != month || back.d != day || hour < 0 || hour > 23 || minute < 0 ||
        minute > 59) {
        throw std::runtime_error("no such date or time of day");
    }
    const int64_t unix_s = days * 86400 + hour * 3600 + minute * 60 + second - int64_t{offset_min} * 60;
    if (unix_s < kGpsEpochUnixS) {
        throw std::runtime_error("before the GPS epoch 1980-01-06");
    }
    const int64_t gps_s = unix_s - kGpsEpochUnixS + (utc ? gps_minus_utc_s(unix_s) : 0);
    return gps_s * nav::kMicrosPerSecond + micros;
}

int64_t parse_iso_utc(std::string_view text) {
    const int year = digits(text, 0, 4, text);
    expect(text, 4, '-', text);
    const int month = digits(text, 5, 2, text);
    expect(text, 7, '-', text);
    const int day = digits(text, 8, 2, text);
    if (text.size() <= 10 || (text[10] != 'T' && text[10] != ' ')) {
        bad_time(text, "expected YYYY-MM-DDThh:mm:ss[.s][Z|+hh:mm]");
    }
    const int hour = digits(text, 11, 2, text);
    expect(text, 13, ':', text);
    const int minute = digits(text, 14, 2, text);
    expect(text, 16, ':', text);
    const int second = digits(text, 17, 2, text);
    size_t pos = 19;
    int64_t micros = 0;
    if (pos < text.size() && text[pos] == '.') {
        ++pos;
        int64_t scale = 100'000;
        const size_t first = pos;
        while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
            micros += scale * (text[pos] - '0');
            scale /= 10;
            ++pos;
        }
        if (pos == first || pos - first > 6) {
            bad_time(text, "give 1 to 6 decimals of the second");
        }
    }
    int offset_min = 0;
    if (pos < text.size() && text[pos] == 'Z') {
        ++pos;
    } else if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
        const int sign = text[pos] == '+' ? 1 : -1;
        const int oh = digits(text, pos + 1, 2, text);
        expect(text, pos + 3, ':', text);
        const int om = digits(text, pos + 4, 2, text);
        offset_min = sign * (oh * 60 + om);
        pos += 6;
    }
    if (pos != text.size()) {
        bad_time(text, "unexpected '" + std::string(text.substr(pos)) + "' after the time");
    }
    if (second > 59) {
        bad_time(text, "no such date or time of day");
    }
    try {
        return civil_to_utime(year, month, day, hour, minute, second, micros, offset_min, true);
    } catch (const std::runtime_error &e) {
        bad_time(text, e.what());
    }
}

} // namespace

int64_t calendar_to_utime(int year, int month, int day, int hour, int minute, double second, bool utc) {
    if (!(second >= 0.0 && second < 61.0)) {
        throw std::runtime_error("no such date or time of day");
    }
    const int64_t whole_s = static_cast<int64_t>(std::floor(second));
    const int64_t micros = std::llround((second - static_cast<double>(whole_s)) * 1e6);
    return civil_to_utime(year, month, day, hour, minute, whole_s, micros, 0, utc);
}

int gps_minus_utc_s(int64_t unix_s) {
    int leap = 0;
    for (const auto &[y, m] : kLeapSecondStarts) {
        if (unix_s >= days_from_civil(y, m, 1) * 86400) {
            ++leap;
        }
    }
    return leap;
}

int64_t parse_time_arg(std::string_view text, std::optional<int> gps_week) {
    if (text.empty()) {
        bad_time(text, "empty");
    }
    if (text.find('-', 1) != std::string_view::npos || text.find(':') != std::string_view::npos) {
        return parse_iso_utc(text);
    }
    double sow_s = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), sow_s);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(sow_s)) {
        bad_time(text, "neither GPS seconds of week nor UTC YYYY-MM-DDThh:mm:ss[.s]Z");
    }
    if (sow_s < 0.0 || sow_s >= static_cast<double>(nav::kSecondsPerWeek)) {
        bad_time(text, "GPS seconds of week must be in [0, 604800)");
    }
    if (!gps_week) {
        bad_time(text, "GPS seconds of week need --gps-week (or give UTC as YYYY-MM-DDThh:mm:ssZ)");
    }
    if (*gps_week < 0 || *gps_week > kMaxGpsWeek) {
        bad_time(text, "the GPS week must be in [0, " + std::to_string(kMaxGpsWeek) + "]");
    }
    return nav::gps_to_utime(*gps_week, sow_s);
}

std::string format_utc_iso(int64_t utime) {
    const int64_t gps_ms = static_cast<int64_t>(std::floor(static_cast<double>(utime) / 1000.0));
    const int64_t gps_s = gps_ms >= 0 ? gps_ms / 1000 : (gps_ms - 999) / 1000;
    const int64_t ms = gps_ms - gps_s * 1000;
    // GPS - UTC at the instant: the offset computed at (gps - offset) settles in two steps.
    int64_t unix_s = gps_s + kGpsEpochUnixS;
    unix_s -= gps_minus_utc_s(unix_s);
    unix_s = gps_s + kGpsEpochUnixS - gps_minus_utc_s(unix_s);
    const int64_t days = unix_s >= 0 ? unix_s / 86400 : (unix_s - 86399) / 86400;
    const int64_t sod = unix_s - days * 86400;
    const Civil c = civil_from_days(days);
    char buf[40];
    std::snprintf(buf, sizeof buf, "%04lld-%02d-%02dT%02lld:%02lld:%02lld.%03lldZ", static_cast<long long>(c.y), c.m,
                  c.d, static_cast<long long>(sod / 3600), static_cast<long long>(sod / 60 % 60),
                  static_cast<long long>(sod % 60), static_cast<long long>(ms));
    return buf;
}

} // namespace geotraj::client
