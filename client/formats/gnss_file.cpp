#include "client/formats/gnss_file.hpp"

#include "client/formats/gnss_text.hpp"

#include <stdexcept>

namespace geotraj::client {

GnssFile read_gnss_file(const std::string &path, std::optional<int> gps_week, GnssHeights heights) {
    GnssFile g;
    if (looks_like_rtklib_pos(path)) {
        RtklibReport report;
        g.fixes = read_rtklib_pos(path, heights, &report);
        g.format = "rtklib";
        g.description = describe_rtklib(path, report);
        g.series = report.series;
        return g;
    }
    if (heights == GnssHeights::Egm96) {
        throw std::runtime_error("--gnss-heights egm96 applies to RTKLIB .pos files; " + path +
                                 " is KF-GINS text, whose heights are ellipsoidal");
    }
    g.fixes = read_gnss_text(path, gps_week, &g.series);
    g.format = "kfgins";
    if (series_notable(g.series)) {
        g.description = describe_series(path, g.series);
    }
    return g;
}

GnssHeights parse_gnss_heights(const std::string &text) {
    if (text == "header") {
        return GnssHeights::FromHeader;
    }
    if (text == "ellipsoidal") {
        return GnssHeights::Ellipsoidal;
    }
    if (text == "egm96") {
        return GnssHeights::Egm96;
    }
    throw std::runtime_error("unknown --gnss-heights '" + text + "': use header, ellipsoidal or egm96");
}

} // namespace geotraj::client
