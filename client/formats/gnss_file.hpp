// A GNSS input file of whichever format it is, told apart by its first lines: RTKLIB's .pos
// (client/formats/rtklib_pos.hpp) or the KF-GINS GNSS text (client/formats/gnss_text.hpp).
#pragma once

#include "client/formats/rtklib_pos.hpp"
#include "service/nav/dgps_fix.hpp"

#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

struct GnssFile {
    std::vector<nav::DgpsFix> fixes;
    std::string format;      // "rtklib" or "kfgins"
    std::string description; // one line on what was read and done; empty when nothing to say
    TextSeriesReport series;
};

// `gps_week` places the KF-GINS text's seconds of week (RTKLIB files carry their own time);
// `heights` applies to RTKLIB files. Throws std::runtime_error naming the file and line.
GnssFile read_gnss_file(const std::string &path, std::optional<int> gps_week, GnssHeights heights);

// "header", "ellipsoidal" or "egm96" (the --gnss-heights option). Throws std::runtime_error.
GnssHeights parse_gnss_heights(const std::string &text);

} // namespace geotraj::client
