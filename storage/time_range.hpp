// A half-open interval of time [from_utime, to_utime), µs on the GPS time scale.
#pragma once

#include <cstdint>
#include <limits>

namespace geotraj::storage {

struct TimeRange {
    int64_t from_utime = std::numeric_limits<int64_t>::min(); // included
    int64_t to_utime = std::numeric_limits<int64_t>::max();   // excluded

    // Everything (except a row at exactly INT64_MAX, which no GPS time reaches).
    static constexpr TimeRange all() { return {}; }
    static constexpr TimeRange between(int64_t from, int64_t to) { return {from, to}; }

    constexpr bool contains(int64_t utime) const { return utime >= from_utime && utime < to_utime; }
};

} // namespace geotraj::storage
