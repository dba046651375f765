// The ground track as a map file for a quick look: GeoJSON (RFC 7946) or KML 2.2 (OGC 07-147r2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace geotraj::client {

struct TrackPoint {
    int64_t utime = 0;
    double lat_rad = 0.0;
    double lon_rad = 0.0;
    double h_m = 0.0; // ellipsoidal for GeoJSON, EGM96 (above mean sea level) for KML
};

struct TrackInfo {
    std::string mission;
    int64_t solution_id = 0;
    int64_t start_utime = 0; // the exported time range (first and last epoch)
    int64_t end_utime = 0;
    int64_t epochs = 0; // epochs of the range the points were thinned from
};

// A GeoJSON Feature whose geometry is a LineString of [lon, lat, h] (degrees, 8 decimals,
// about 1 mm; height in metres above the WGS84 ellipsoid as RFC 7946 section 3.1.1 has it)
// and whose properties are mission, solution_id, start/end as utime (µs, GPS time scale),
// GPS week + seconds of week and UTC ISO-8601, epochs and points. Written under a temporary
// name; throws std::runtime_error "cannot write FILE: reason".
void write_geojson_track(const std::string &path, const TrackInfo &info, const std::vector<TrackPoint> &points);

// A KML document with one Placemark (name = mission, description = solution and time range)
// holding a LineString of lon,lat,alt (degrees, m) with altitudeMode absolute, whose altitude
// is above mean sea level (OGC 07-147r2, altitudeMode): the points' h_m must be EGM96 heights
// (client/trajectory/map_frame.hpp), the geoid Google Earth draws the terrain on.
void write_kml_track(const std::string &path, const TrackInfo &info, const std::vector<TrackPoint> &points);

} // namespace geotraj::client
