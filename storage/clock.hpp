// The machine's clock on geotraj's time scale: int64 microseconds since the GPS epoch
// (1980-01-06 00:00:00 UTC), without leap seconds.
#pragma once

#include <cstdint>
#include <functional>

namespace geotraj::storage {

// GPS time runs ahead of UTC by the leap seconds inserted since 1980: 18 s since 2017-01-01
// (IERS Bulletin C: none announced since; the CGPM decided in 2022 to stop adding them by 2035).
inline constexpr int64_t kGpsMinusUtcSeconds = 18;

// Seconds from the Unix epoch (1970-01-01) to the GPS epoch (1980-01-06), without leap seconds.
inline constexpr int64_t kGpsEpochUnixSeconds = 315'964'800;

// std::chrono::system_clock::now() as µs on the GPS time scale.
int64_t system_clock_utime();

// Where the storage layer takes "now" from (created/updated/queued/started/finished times).
// Tests replace it to make those times predictable.
using Clock = std::function<int64_t()>;

} // namespace geotraj::storage
