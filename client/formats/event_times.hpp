// The event times file of `geotraj events`: the instants of photo exposures (or scanner
// events) whose exterior orientation is wanted.
//
// Format: UTF-8/ASCII text, one time per line, in file order (need not be sorted):
//   - GPS seconds of week, e.g. `345612.250` (needs --gps-week), or
//   - UTC in ISO 8601, e.g. `2026-01-05T12:34:56.250Z` (see client/cli/time_arg.hpp);
//   - optionally, after spaces or tabs, the event's label (e.g. the image file name) to the
//     end of the line or a `#`: `345612.250  IMG_0412.JPG`;
//   - `#` starts a comment to the end of the line; blank lines and leading or trailing
//     spaces and tabs are ignored. Windows line ends (CR LF) are accepted.
// Example:
//   # block 7, strip 2
//   345612.250
//   345614.750   # second exposure
//   345617.250   IMG_0413.JPG
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace geotraj::client {

struct EventTime {
    int line = 0;         // 1-based line of the file
    std::string text;     // the time as written
    std::string label;    // the label after the time, empty without one
    int64_t utime = 0;    // µs, GPS time scale
    bool gps_sow = false; // written as GPS seconds of week (not ISO UTC)
};

// The events of the file's text; `name` names the file in messages. Throws std::runtime_error
// "NAME line N: bad time '...': <why>" or "NAME holds no event times".
std::vector<EventTime> parse_event_times(std::string_view text, std::optional<int> gps_week, const std::string &name);

// Reads and parses the file. Throws std::runtime_error("cannot read FILE: <reason>") when it
// cannot be read, and the errors of parse_event_times.
std::vector<EventTime> read_event_times(const std::string &path, std::optional<int> gps_week);

} // namespace geotraj::client
