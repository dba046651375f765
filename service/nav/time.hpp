// Time conversions: geotraj carries int64 microseconds on the GPS time scale.
#pragma once

#include <cmath>
#include <cstdint>

namespace geotraj::nav {

inline constexpr int64_t kMicrosPerSecond = 1'000'000;
inline constexpr int64_t kSecondsPerWeek = 604'800;

inline double utime_to_s(int64_t utime) { return static_cast<double>(utime) * 1e-6; }
inline int64_t s_to_utime(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e6)); }

// GPS week and seconds of week -> µs since the GPS epoch.
inline int64_t gps_to_utime(int week, double sow_s) {
    return static_cast<int64_t>(week) * kSecondsPerWeek * kMicrosPerSecond + s_to_utime(sow_s);
}

} // namespace geotraj::nav
