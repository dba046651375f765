#include "client/formats/file_time.hpp"

#include "client/formats/numeric_text.hpp"
#include "service/nav/time.hpp"

#include <cmath>
#include <utility>

namespace geotraj::client {

namespace {

void check_sow(const std::string &path, int line_no, double sow_s) {
    if (!(sow_s >= 0.0 && sow_s <= static_cast<double>(nav::kSecondsPerWeek))) { // NaN fails too
        throw line_error(path, line_no,
                         "time " + format_number(sow_s) + " s is not a GPS second of week (0 to 604800)");
    }
}

} // namespace

FileClock::FileClock(std::string path, std::optional<int> gps_week)
    : path_(std::move(path)), week_(gps_week.value_or(0)) {}

int64_t FileClock::utime(double sow_s, int line_no) {
    check_sow(path_, line_no, sow_s);
    if (last_sow_s_ && *last_sow_s_ - sow_s > 0.5 * static_cast<double>(nav::kSecondsPerWeek)) {
        ++week_; // the seconds of week wrapped to 0 at the week's end
        ++rollovers_;
    }
    last_sow_s_ = sow_s;
    return nav::gps_to_utime(static_cast<int>(week_), sow_s);
}

int64_t file_utime(const std::string &path, int line_no, int gps_week, double sow_s) {
    check_sow(path, line_no, sow_s);
    return nav::gps_to_utime(gps_week, sow_s);
}

} // namespace geotraj::client
