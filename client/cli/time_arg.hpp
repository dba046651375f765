// Times on the command line and in output: GPS seconds of week (with a GPS week) or UTC in
// ISO 8601, converted to geotraj's µs on the GPS time scale (service/nav/time.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace geotraj::client {

// "151234.5" (GPS seconds of week, needs gps_week) or "2026-01-05T12:34:56.5Z" (UTC; a
// trailing Z, no zone, or a +hh:mm / -hh:mm offset) -> µs since the GPS epoch. Throws
// std::runtime_error("bad time '...': <why>").
int64_t parse_time_arg(std::string_view text, std::optional<int> gps_week);

// µs on the GPS time scale -> UTC "2026-01-05T12:34:38.500Z" (milliseconds).
std::string format_utc_iso(int64_t utime);

// µs on the GPS time scale of a calendar date and time of day given in UTC (utc) or on the GPS
// time scale (a GPST calendar, as RTKLIB writes it). Throws std::runtime_error "no such date or
// time of day" or "before the GPS epoch 1980-01-06".
int64_t calendar_to_utime(int year, int month, int day, int hour, int minute, double second, bool utc);

// GPS - UTC in whole seconds at a UTC instant given as seconds since 1970 (the leap seconds
// since the GPS epoch 1980-01-06; 18 s since 2017-01-01).
int gps_minus_utc_s(int64_t unix_s);

} // namespace geotraj::client
