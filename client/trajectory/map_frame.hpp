// The user's map frame: a coordinate reference system (CRS) and a height system for the
// deliverables, through PROJ (the one place in geotraj that knows CRSs; Debian libproj-dev,
// the geoid grids of proj-data).
//
// Input: a position on WGS84 with its ellipsoidal height (EPSG:4979), as the trajectory is.
// Output (MapPoint):
//   projected CRS (--crs EPSG:32632, a PROJ string, WKT): easting and northing in metres, in
//     that order whatever the CRS's own axis order (PROJ's normalisation for visualisation);
//     a CRS whose axes do not point east and north (westing/southing) is refused;
//   no CRS: WGS84 latitude and longitude (the input's), only the height may change.
//   height: ellipsoidal (WGS84, the default), egm96 (EPSG:5773, from PROJ's EGM96 15' grid
//     egm96_15.gtx), or any vertical CRS PROJ knows (EPSG:CODE), or the heights of a compound
//     --crs (EPSG:32632+5773). A transformation whose grid is not installed is refused, never
//     replaced by PROJ's "ballpark" one that would leave the ellipsoidal height unchanged.
//   grid convergence gamma: the bearing of grid north measured clockwise from true north
//     (positive east of the central meridian in the northern hemisphere for transverse
//     Mercator), from the projection's partial derivatives: true north (d phi) lies at grid
//     bearing atan2(dE/dphi, dN/dphi) = -gamma. 0 without a projection.
//   scale factor k: the point scale along the meridian, |d(E, N)/d phi| / M on the
//     projection's own ellipsoid (for the conformal projections surveys use, UTM/TM, LCC,
//     stereographic, the same in every direction). 1 without a projection.
//
// The grid frame g of a projected CRS: x easting, y northing, z up (right-handed). It is local
// ENU turned about the vertical by the convergence: v_g = R_z(gamma) v_ENU with
// R_z(a) = [[cos a, -sin a, 0], [sin a, cos a, 0], [0, 0, 1]] (true north, (0, 1, 0) in ENU, lies
// at grid bearing -gamma). Directions only: the projection's scale is not part of it.
#pragma once

#include "service/nav/earth.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>

namespace geotraj::client {

struct MapFrameSpec {
    std::string crs;    // empty: WGS84 latitude/longitude; else EPSG:CODE, a PROJ string or WKT
    std::string height; // empty or "ellipsoidal", "egm96", or a vertical CRS (EPSG:CODE)
};

struct MapPoint {
    double easting_m = 0.0;  // projected CRS only
    double northing_m = 0.0; // projected CRS only
    double height_m = 0.0;   // in the frame's height system
    double convergence_rad = 0.0;
    double scale_factor = 1.0;
};

class MapFrame {
public:
    // Throws std::runtime_error with one sentence: unknown CRS, a CRS that is not projected,
    // a height that is not a vertical CRS, a grid file that is not installed.
    explicit MapFrame(const MapFrameSpec &spec);
    ~MapFrame();
    MapFrame(MapFrame &&) noexcept;
    MapFrame &operator=(MapFrame &&) noexcept;
    MapFrame(const MapFrame &) = delete;
    MapFrame &operator=(const MapFrame &) = delete;

    // True with a projected CRS (easting/northing), false for latitude/longitude output.
    bool projected() const;
    // True when heights are not WGS84 ellipsoidal.
    bool changes_height() const;
    // Throws std::runtime_error naming the point when PROJ cannot transform it (outside the
    // projection's domain or the geoid grid).
    MapPoint to_map(const nav::Geodetic &pos) const;
    // The target CRS's name, e.g. "WGS 84 / UTM zone 32N + EGM96 height".
    std::string name() const;
    // The target CRS as WKT for a .prj file beside an output (ESRI WKT1 where it can be
    // written so, as GIS software reads .prj files; WKT2:2019 otherwise).
    std::string prj_wkt() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// C_ENU^g = R_z(gamma): local ENU to the grid frame (easting, northing, up).
Eigen::Matrix3d enu_to_grid(double convergence_rad);

} // namespace geotraj::client
