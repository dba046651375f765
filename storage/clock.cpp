#include "storage/clock.hpp"

#include <chrono>

namespace geotraj::storage {

int64_t system_clock_utime() {
    const auto unix_us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    return unix_us - kGpsEpochUnixSeconds * 1'000'000 + kGpsMinusUtcSeconds * 1'000'000;
}

} // namespace geotraj::storage
