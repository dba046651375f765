// Times of the KF-GINS text files: GPS seconds of week, placed in a week given by the user;
// without a week they count as seconds of week 0, so files whose time starts at 0 work too.
#pragma once

#include "service/nav/time.hpp"

#include <cstdint>
#include <optional>

namespace geotraj::client {

inline int64_t file_time_to_utime(std::optional<int> gps_week, double sow_s) {
    return gps_week ? nav::gps_to_utime(*gps_week, sow_s) : nav::s_to_utime(sow_s);
}

} // namespace geotraj::client
