// Times of the KF-GINS text files: GPS seconds of week, placed in a week given by the user;
// without a week they count from week 0, so files whose time starts at 0 work too.
//
// A second of week must be finite and lie in [0, 604800]; anything else (1e300, -5) is an
// error naming the line, never an overflow. A time that falls back by more than half a week
// belongs to the next week: a flight across Sunday 00:00 GPS time, when the seconds of week
// wrap to 0 (IS-GPS-200, the week and time of week); the clock counts those rollovers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace geotraj::client {

class FileClock {
public:
    FileClock(std::string path, std::optional<int> gps_week);
    // µs on the GPS time scale of the seconds of week `sow_s` read on line `line_no`. Throws
    // std::runtime_error "FILE:LINE: time X s is not a GPS second of week (0 to 604800)".
    int64_t utime(double sow_s, int line_no);
    int rollovers() const { return rollovers_; }

private:
    std::string path_;
    int64_t week_;
    std::optional<double> last_sow_s_;
    int rollovers_ = 0;
};

// The same for a time with its own week (a week column): µs on the GPS time scale, with the
// same checks of the second of week.
int64_t file_utime(const std::string &path, int line_no, int gps_week, double sow_s);

} // namespace geotraj::client
