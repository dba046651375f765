#include "client/formats/event_times.hpp"

#include "client/cli/gps_time_text.hpp"
#include "client/cli/time_arg.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace geotraj::client {

namespace {

std::string_view trim(std::string_view s) {
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (!s.empty() && space(s.front())) {
        s.remove_prefix(1);
    }
    while (!s.empty() && space(s.back())) {
        s.remove_suffix(1);
    }
    return s;
}

} // namespace

std::vector<EventTime> parse_event_times(std::string_view text, std::optional<int> gps_week, const std::string &name) {
    std::vector<EventTime> events;
    int line_no = 0;
    while (!text.empty()) {
        const size_t nl = text.find('\n');
        std::string_view line = text.substr(0, nl);
        text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
        ++line_no;
        if (const size_t hash = line.find('#'); hash != std::string_view::npos) {
            line = line.substr(0, hash);
        }
        line = trim(line);
        if (line.empty()) {
            continue;
        }
        EventTime e;
        e.line = line_no;
        // The time, then optionally the event's label after spaces or tabs.
        const size_t gap = line.find_first_of(" \t");
        const std::string_view time_text = line.substr(0, gap);
        if (gap != std::string_view::npos) {
            e.label = std::string(trim(line.substr(gap)));
        }
        e.text = std::string(time_text);
        e.gps_sow = is_gps_sow_text(time_text);
        try {
            e.utime = parse_time_arg(time_text, gps_week);
        } catch (const std::exception &ex) {
            throw std::runtime_error(name + " line " + std::to_string(line_no) + ": " + ex.what());
        }
        events.push_back(std::move(e));
    }
    if (events.empty()) {
        throw std::runtime_error(name + " holds no event times");
    }
    return events;
}

std::vector<EventTime> read_event_times(const std::string &path, std::optional<int> gps_week) {
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
    }
    std::string text;
    char buf[1 << 16];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
        text.append(buf, n);
    }
    const int read_errno = errno;
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) {
        throw std::runtime_error("cannot read " + path + ": " + std::strerror(read_errno));
    }
    return parse_event_times(text, gps_week, path);
}

} // namespace geotraj::client
