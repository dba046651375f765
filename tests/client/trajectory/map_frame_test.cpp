// The map frame (PROJ) against independent implementations: GeographicLib's UTM/UPS for
// easting, northing, convergence and scale, and the NGA's published EGM96 geoid heights for
// the geoid PROJ interpolates from its 15' grid.
#include "client/trajectory/map_frame.hpp"

#include <GeographicLib/UTMUPS.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using geotraj::client::MapFrame;
using geotraj::client::MapFrameSpec;
using geotraj::client::MapPoint;

constexpr double kDeg = M_PI / 180.0;

geotraj::nav::Geodetic at(double lat_deg, double lon_deg, double h_m = 0.0) {
    return geotraj::nav::Geodetic{lat_deg * kDeg, lon_deg * kDeg, h_m};
}

struct Reference {
    double x, y, gamma_deg, k;
};

// GeographicLib in a fixed zone (0 = UPS), northern or southern hemisphere.
Reference geographiclib(double lat, double lon, int zone, bool north) {
    Reference r{};
    int z = 0;
    bool n = false;
    GeographicLib::UTMUPS::Forward(lat, lon, z, n, r.x, r.y, r.gamma_deg, r.k, zone);
    EXPECT_EQ(z, zone);
    if (n != north) { // the other hemisphere's false northing, as the CRS has it
        r.y += n ? 10'000'000.0 : -10'000'000.0;
    }
    return r;
}

std::string message_of(const MapFrameSpec &spec) {
    try {
        MapFrame frame(spec);
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return "";
}

struct Case {
    const char *crs;
    int zone; // 0: UPS
    bool north;
    std::vector<std::pair<double, double>> points; // lat, lon deg
};

// Easting/northing to 1 mm, convergence to 1e-6 deg, scale to 1e-9, on flight-like tracks and at
// the edges: both zone boundaries (6 and 12 deg for zone 32), 3 deg beyond one, the southern
// hemisphere near the equator and at mid latitudes, and both polar UPS projections.
TEST(MapFrame, ProjectedCoordinatesMatchGeographicLibUtmUps) {
    const std::vector<Case> cases = {
        {"EPSG:32632",
         32,
         true,
         {{48.0, 9.0}, {48.01, 9.02}, {47.5, 6.0}, {47.5, 12.0}, {52.0, 11.999999}, {45.0, 3.0}}},
        {"EPSG:32633", 33, true, {{47.5, 12.0}, {47.5, 12.000001}, {60.0, 17.5}}},
        {"EPSG:32734", 34, false, {{-33.9, 18.5}, {-0.001, 21.0}, {-33.9, 24.0}, {-79.9, 19.0}}},
        {"EPSG:32759", 59, false, {{-45.0, 170.0}, {-44.99, 170.05}}},
        {"EPSG:32661", 0, true, {{85.0, 30.0}, {89.9, -150.0}, {84.0, 179.0}}},
        {"EPSG:32761", 0, false, {{-88.0, -100.0}, {-81.0, 45.0}}},
    };
    for (const Case &c : cases) {
        const MapFrame frame(MapFrameSpec{c.crs, ""});
        ASSERT_TRUE(frame.projected());
        EXPECT_FALSE(frame.changes_height());
        for (const auto &[lat, lon] : c.points) {
            SCOPED_TRACE(std::string(c.crs) + " at " + std::to_string(lat) + ", " + std::to_string(lon));
            const MapPoint p = frame.to_map(at(lat, lon, 123.4));
            const Reference r = geographiclib(lat, lon, c.zone, c.north);
            EXPECT_NEAR(p.easting_m, r.x, 1e-3);
            EXPECT_NEAR(p.northing_m, r.y, 1e-3);
            EXPECT_NEAR(p.convergence_rad / kDeg, r.gamma_deg, 1e-6);
            EXPECT_NEAR(p.scale_factor, r.k, 1e-9);
            EXPECT_DOUBLE_EQ(p.height_m, 123.4); // ellipsoidal heights pass through
        }
    }
}

// A simulated survey line: every epoch of 20 km at 10 m spacing in zone 32, the largest
// difference printed.
TEST(MapFrame, SurveyLineMatchesGeographicLibToAMillimetre) {
    const MapFrame frame(MapFrameSpec{"EPSG:32632", ""});
    double worst_m = 0.0, worst_gamma_deg = 0.0;
    for (int i = 0; i <= 2000; ++i) {
        const double lat = 47.9 + 0.0009 * i * 0.7, lon = 10.5 + 0.0013 * i * 0.7;
        const MapPoint p = frame.to_map(at(lat, lon, 800.0));
        const Reference r = geographiclib(lat, lon, 32, true);
        worst_m = std::max({worst_m, std::abs(p.easting_m - r.x), std::abs(p.northing_m - r.y)});
        worst_gamma_deg = std::max(worst_gamma_deg, std::abs(p.convergence_rad / kDeg - r.gamma_deg));
    }
    std::printf("UTM 32N vs GeographicLib over 2001 epochs: max |dE|,|dN| %.2e m, max |d gamma| %.2e deg\n", worst_m,
                worst_gamma_deg);
    EXPECT_LT(worst_m, 1e-3);
    EXPECT_LT(worst_gamma_deg, 1e-6);
}

// EGM96 geoid heights N at the NGA's test points (the EGM96 distribution's test output, from the
// spherical-harmonic expansion to degree 360): PROJ interpolates its 15' grid, whose
// interpolation error is a few centimetres there. H = h - N.
TEST(MapFrame, Egm96HeightsMatchThePublishedTestValues) {
    struct Point {
        double lat, lon, N;
    };
    const std::vector<Point> nga = {{38.6281550, 269.7791550, -31.628}, {-14.6212170, 305.0211140, -2.969},
                                    {46.8743190, 102.4487290, -43.575}, {-23.6174460, 133.8747120, 15.871},
                                    {38.6254730, 359.9995000, 50.066},  {-0.4667440, 0.0023000, 17.329}};
    const MapFrame geographic(MapFrameSpec{"", "egm96"});
    EXPECT_FALSE(geographic.projected());
    EXPECT_TRUE(geographic.changes_height());
    const MapFrame utm_compound(MapFrameSpec{"EPSG:32632+5773", ""});
    const MapFrame utm_option(MapFrameSpec{"EPSG:32632", "egm96"});
    const MapFrame vertical_code(MapFrameSpec{"", "EPSG:5773"});
    for (const Point &q : nga) {
        SCOPED_TRACE(std::to_string(q.lat) + ", " + std::to_string(q.lon));
        const double lon = q.lon > 180.0 ? q.lon - 360.0 : q.lon;
        const double h = 100.0;
        const double H = geographic.to_map(at(q.lat, lon, h)).height_m;
        EXPECT_NEAR(h - H, q.N, 0.06);
        EXPECT_NEAR(vertical_code.to_map(at(q.lat, lon, h)).height_m, H, 1e-9);
        if (std::abs(lon - 9.0) < 20.0) { // where UTM zone 32 reaches
            EXPECT_NEAR(utm_compound.to_map(at(q.lat, lon, h)).height_m, H, 1e-9);
            EXPECT_NEAR(utm_option.to_map(at(q.lat, lon, h)).height_m, H, 1e-9);
        }
    }
}

TEST(MapFrame, ErrorsAreOneSentenceNamingTheInput) {
    EXPECT_EQ(message_of({"EPSG:999999", ""}), "--crs 'EPSG:999999' is not a coordinate reference system PROJ knows");
    const std::string geographic = message_of({"EPSG:4326", ""});
    EXPECT_NE(geographic.find("--crs 'EPSG:4326' (WGS 84) is not a projected CRS"), std::string::npos) << geographic;
    const std::string not_vertical = message_of({"EPSG:32632", "EPSG:32633"});
    EXPECT_NE(not_vertical.find("--height 'EPSG:32633' (WGS 84 / UTM zone 33N) is not a vertical CRS"),
              std::string::npos)
        << not_vertical;
    EXPECT_NE(message_of({"EPSG:32632+5773", "egm96"}).find("has heights of its own"), std::string::npos);
    // EGM2008 heights need a grid Debian's proj-data does not ship.
    const std::string missing = message_of({"EPSG:32632", "EPSG:3855"});
    EXPECT_NE(missing.find("needs the grid file"), std::string::npos) << missing;
    EXPECT_NE(missing.find("which is not installed"), std::string::npos) << missing;
    // A CRS whose axes are westing and southing (South African Lo29).
    const std::string axes = message_of({"EPSG:2053", ""});
    EXPECT_NE(axes.find("does not have east and north axes"), std::string::npos) << axes;
    // PROJ strings are CRSs too.
    const MapFrame proj_string(MapFrameSpec{"+proj=utm +zone=32 +datum=WGS84", ""});
    const MapPoint p = proj_string.to_map(at(48.0, 9.0));
    EXPECT_NEAR(p.easting_m, geographiclib(48.0, 9.0, 32, true).x, 1e-3);
}

TEST(MapFrame, PrjNamesTheCrs) {
    const MapFrame utm(MapFrameSpec{"EPSG:32632", ""});
    EXPECT_EQ(utm.name(), "WGS 84 / UTM zone 32N");
    EXPECT_NE(utm.prj_wkt().find("PROJCS[\"WGS_1984_UTM_Zone_32N\""), std::string::npos) << utm.prj_wkt();
    const MapFrame compound(MapFrameSpec{"EPSG:32632", "egm96"});
    EXPECT_EQ(compound.name(), "WGS 84 / UTM zone 32N + EGM96 height");
    EXPECT_NE(compound.prj_wkt().find("EGM96"), std::string::npos) << compound.prj_wkt();
}

} // namespace
