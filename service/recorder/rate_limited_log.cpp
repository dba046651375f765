#include "service/recorder/rate_limited_log.hpp"

#include <spdlog/spdlog.h>

namespace geotraj::recorder {

void RateLimitedLog::warn(const std::string &reason, const std::string &detail) {
    const auto now = std::chrono::steady_clock::now();
    Entry &e = entries_[reason];
    if (e.logged && now - e.last < interval_) {
        ++e.suppressed;
        return;
    }
    if (e.suppressed > 0) {
        spdlog::warn("{}: {} (and {} more since the last report)", reason, detail, e.suppressed);
    } else {
        spdlog::warn("{}: {}", reason, detail);
    }
    e.last = now;
    e.suppressed = 0;
    e.logged = true;
}

} // namespace geotraj::recorder
