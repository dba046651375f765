// GPS week and seconds of week of a utime, and times written the way the user gave them.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace geotraj::client {

struct GpsWeekSow {
    int64_t week = 0;
    double sow_s = 0.0; // seconds of week, [0, 604800)
};

// utime (µs since the GPS epoch, >= 0) -> GPS week and seconds of week.
GpsWeekSow gps_week_sow(int64_t utime);

// Whether a time argument is written as GPS seconds of week (a plain number) rather than as
// an ISO 8601 date (the rule of parse_time_arg, client/cli/time_arg.hpp).
bool is_gps_sow_text(std::string_view text);

// "2400 345600.500" (week, seconds of week with `decimals` decimals, 0 to 6).
std::string format_gps_week_sow(int64_t utime, int decimals = 3);

// The range [from, to] for a message: as seconds of week ("345000.000 to 345240.000 of GPS
// week 2400", or with the week at each end when they differ) when `as_gps_sow`, else as UTC
// ("2026-01-05T12:00:00.000Z to 2026-01-05T12:04:00.000Z").
std::string format_time_range(int64_t from_utime, int64_t to_utime, bool as_gps_sow);

} // namespace geotraj::client
