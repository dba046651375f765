// Warnings by reason, at most one line per reason and interval; the lines held back are
// counted and reported with the next line of that reason.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace geotraj::recorder {

class RateLimitedLog {
public:
    explicit RateLimitedLog(std::chrono::milliseconds interval) : interval_(interval) {}

    // Logs "<reason>: <detail>" with spdlog::warn, unless this reason was logged within the interval.
    void warn(const std::string &reason, const std::string &detail);

private:
    struct Entry {
        std::chrono::steady_clock::time_point last{};
        int64_t suppressed = 0;
        bool logged = false;
    };
    std::chrono::milliseconds interval_;
    std::map<std::string, Entry> entries_;
};

} // namespace geotraj::recorder
