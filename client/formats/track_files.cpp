#include "client/formats/track_files.hpp"

#include "client/cli/output_file.hpp"
#include "client/cli/time_arg.hpp"
#include "client/formats/html_escape.hpp"
#include "service/nav/time.hpp"

#include <nlohmann/json.hpp>

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

nlohmann::json time_json(int64_t utime) {
    return {{"utime", utime},
            {"gps_week", nav::gps_week_of(utime)},
            {"gps_sow", nav::gps_sow_of(utime)},
            {"utc", format_utc_iso(utime)}};
}

} // namespace

void write_geojson_track(const std::string &path, const TrackInfo &info, const std::vector<TrackPoint> &points) {
    const nlohmann::json properties = {
        {"mission", info.mission},          {"solution_id", info.solution_id}, {"start", time_json(info.start_utime)},
        {"end", time_json(info.end_utime)}, {"epochs", info.epochs},           {"points", points.size()}};
    OutputFile out(path);
    std::fprintf(out.get(),
                 "{\"type\": \"Feature\",\n \"properties\": %s,\n \"geometry\": {\"type\": \"LineString\", "
                 "\"coordinates\": [",
                 properties.dump().c_str());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const TrackPoint &p = points[i];
        std::fprintf(out.get(), "%s\n  [%.8f, %.8f, %.3f]", i == 0 ? "" : ",", p.lon_rad * kRadToDeg,
                     p.lat_rad * kRadToDeg, p.h_m);
    }
    std::fprintf(out.get(), "\n ]}\n}\n");
    out.commit();
}

void write_kml_track(const std::string &path, const TrackInfo &info, const std::vector<TrackPoint> &points) {
    OutputFile out(path);
    const std::string name = html_escape(info.mission);
    const std::string description =
        html_escape("solution " + std::to_string(info.solution_id) + ", " + format_utc_iso(info.start_utime) + " to " +
                    format_utc_iso(info.end_utime) + ", " + std::to_string(points.size()) + " of " +
                    std::to_string(info.epochs) + " epochs");
    std::fprintf(out.get(),
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n"
                 "<Document>\n"
                 "  <name>%s</name>\n"
                 "  <Placemark>\n"
                 "    <name>%s</name>\n"
                 "    <description>%s</description>\n"
                 "    <LineString>\n"
                 "      <altitudeMode>absolute</altitudeMode>\n"
                 "      <coordinates>\n",
                 name.c_str(), name.c_str(), description.c_str());
    for (const TrackPoint &p : points) {
        std::fprintf(out.get(), "        %.8f,%.8f,%.3f\n", p.lon_rad * kRadToDeg, p.lat_rad * kRadToDeg, p.h_m);
    }
    std::fprintf(out.get(), "      </coordinates>\n"
                            "    </LineString>\n"
                            "  </Placemark>\n"
                            "</Document>\n"
                            "</kml>\n");
    out.commit();
}

} // namespace geotraj::client
