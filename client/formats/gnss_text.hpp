// The KF-GINS GNSS text file: GPS seconds of week, lat (deg), lon (deg), ellipsoidal height (m),
// position std north, east, down (m); 13 columns add velocity north, east, down (m/s) and
// its std (m/s).
#pragma once

#include "client/formats/imu_text.hpp"
#include "service/nav/dgps_fix.hpp"

#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

// The fixes of a GNSS file (radians inside, fix_type 4). A row repeating the previous one
// exactly is dropped and counted in `report`; the same time with other values, or a time going
// back, is an error naming both lines; seconds of week wrap to 0 at the week's end
// (client/formats/file_time.hpp). Throws std::runtime_error naming the file and line of a bad row.
std::vector<nav::DgpsFix> read_gnss_text(const std::string &path, std::optional<int> gps_week,
                                         TextSeriesReport *report = nullptr);

} // namespace geotraj::client
