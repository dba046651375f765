#include "client/cli/gps_time_text.hpp"

#include "client/cli/time_arg.hpp"
#include "service/nav/time.hpp"

#include <cinttypes>
#include <cstdio>

namespace geotraj::client {

namespace {

std::string sow_text(int64_t utime) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", gps_week_sow(utime).sow_s);
    return buf;
}
} // namespace

GpsWeekSow gps_week_sow(int64_t utime) { return {nav::gps_week_of(utime), nav::gps_sow_of(utime)}; }

bool is_gps_sow_text(std::string_view text) {
    return text.find('-', 1) == std::string_view::npos && text.find(':') == std::string_view::npos;
}

std::string format_gps_week_sow(int64_t utime, int decimals) {
    char buf[48];
    const GpsWeekSow g = gps_week_sow(utime);
    std::snprintf(buf, sizeof buf, "%" PRId64 " %.*f", g.week, decimals < 0 ? 0 : (decimals > 6 ? 6 : decimals),
                  g.sow_s);
    return buf;
}

std::string format_time_range(int64_t from_utime, int64_t to_utime, bool as_gps_sow) {
    if (!as_gps_sow) {
        return format_utc_iso(from_utime) + " to " + format_utc_iso(to_utime);
    }
    const int64_t w0 = gps_week_sow(from_utime).week, w1 = gps_week_sow(to_utime).week;
    if (w0 == w1) {
        return sow_text(from_utime) + " to " + sow_text(to_utime) + " of GPS week " + std::to_string(w0);
    }
    return "week " + std::to_string(w0) + " " + sow_text(from_utime) + " to week " + std::to_string(w1) + " " +
           sow_text(to_utime);
}

} // namespace geotraj::client
