// RTKLIB .pos files: a real one written by another tool (the rtk-walk's gnss_1730_sf.pos)
// against the same epochs the data set's author took from the receiver's NAV-PVT (gnss.txt),
// and small files in the other layouts RTKLIB writes (ECEF, UTC, week and time of week).
#include "client/formats/gnss_file.hpp"
#include "client/formats/gnss_text.hpp"
#include "client/formats/rtklib_pos.hpp"
#include "client/trajectory/map_frame.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/time.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace geotraj::client {
namespace {

constexpr double kDeg = M_PI / 180.0;
const std::string kWalk = std::string(GEOTRAJ_SHARED_DATA) + "/real/rtk-walk-0827/";

std::string error_of(const std::string &path) {
    try {
        read_rtklib_pos(path, GnssHeights::FromHeader);
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return "";
}

const std::string kHeader = "% program   : RTKLIB ver.2.4.3\n"
                            "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp)\n"
                            "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)"
                            "   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";

TEST(RtklibPos, RealWalkMatchesTheReceiversOwnEpochs) {
    const test::TempDir dir;
    const std::string pos = dir.file("walk.pos"), txt = dir.file("gnss.txt");
    ASSERT_EQ(std::system(("gzip -dc '" + kWalk + "raw/gnss_1730_sf.pos.gz' > '" + pos + "'").c_str()), 0);
    ASSERT_EQ(std::system(("gzip -dc '" + kWalk + "gnss.txt.gz' > '" + txt + "'").c_str()), 0);
    ASSERT_TRUE(looks_like_rtklib_pos(pos));
    EXPECT_FALSE(looks_like_rtklib_pos(txt));

    const GnssFile g = read_gnss_file(pos, std::nullopt, GnssHeights::Egm96);
    EXPECT_EQ(g.format, "rtklib");
    EXPECT_EQ(g.description, pos + ": RTKLIB .pos, GPST, 536 epochs (Q1 fix 349, Q2 float 187); heights above the "
                                   "geoid made ellipsoidal with EGM96");
    const std::vector<nav::DgpsFix> ref = read_gnss_text(txt, 2381);
    ASSERT_EQ(g.fixes.size(), ref.size());
    const MapFrame egm96(MapFrameSpec{"", "egm96"});
    std::size_t fixed = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        const nav::DgpsFix &a = g.fixes[i], &b = ref[i];
        // the .pos truncates the NAV-PVT time to the millisecond
        ASSERT_LE(a.utime - b.utime, 0) << i;
        ASSERT_GT(a.utime - b.utime, -1000) << i;
        EXPECT_NEAR(a.pos.lat_rad / kDeg, b.pos.lat_rad / kDeg, 0.6e-7);
        EXPECT_NEAR(a.pos.lon_rad / kDeg, b.pos.lon_rad / kDeg, 0.6e-7);
        // .pos heights are hMSL; gnss.txt's the receiver's ellipsoidal height = hMSL - 21.388 m.
        // Here they are made ellipsoidal with EGM96 instead: h = hMSL + N_EGM96.
        const double N = -egm96.to_map(nav::Geodetic{a.pos.lat_rad, a.pos.lon_rad, 0.0}).height_m;
        EXPECT_NEAR(a.pos.h_m - N, b.pos.h_m + 21.388, 1.5e-3);
        EXPECT_NEAR(a.std_ned_m.x(), b.std_ned_m.x(), 1e-4);
        EXPECT_NEAR(a.std_ned_m.z(), b.std_ned_m.z(), 1e-6);
        EXPECT_TRUE(a.has_velocity);
        fixed += a.fix_type == 4 ? 1 : 0;
    }
    EXPECT_EQ(fixed, 349u);
    // without the option the header says nothing about heights: taken as ellipsoidal, as RTKLIB's default
    const std::vector<nav::DgpsFix> raw = read_rtklib_pos(pos, GnssHeights::FromHeader);
    EXPECT_NEAR(raw[0].pos.h_m, 1601.435, 1e-9);
}

TEST(RtklibPos, LayoutsTimesAndQuality) {
    const test::TempDir dir;
    // llh, GPST calendar: a fix, a row without solution, an exact duplicate, a float, a single
    const std::string llh =
        dir.write("a.pos", kHeader + "2025/08/28 17:30:39.750   40.096691600 -105.147166500 1580.0480   1 "
                                     "25 0.0100 0.0100 0.0200 0.0 0.0 0.0 0.00 99.9\n"
                                     "2025/08/28 17:30:40.000   40.0 -105.1 1580.0   0 0 0.0 0.0 0.0 0.0 "
                                     "0.0 0.0 0.00 0.0\n"
                                     "2025/08/28 17:30:40.250   40.096691600 -105.147166500 1580.0480   2 "
                                     "25 0.1000 0.1000 0.2000 0.0 0.0 0.0 0.00 1.2\n"
                                     "2025/08/28 17:30:40.250   40.096691600 -105.147166500 1580.0480   2 "
                                     "25 0.1000 0.1000 0.2000 0.0 0.0 0.0 0.00 1.2\n"
                                     "2025/08/28 17:30:40.500   40.096691600 -105.147166500 1580.0480   5 "
                                     "9 1.5000 1.4000 3.0000 0.0 0.0 0.0 0.00 0.0\n");
    RtklibReport r;
    const auto f = read_rtklib_pos(llh, GnssHeights::FromHeader, &r);
    ASSERT_EQ(f.size(), 3u);
    EXPECT_EQ(r.per_q[0], 1u);
    EXPECT_EQ(r.series.duplicates_dropped, 1u);
    EXPECT_EQ(f[0].utime, nav::gps_to_utime(2381, 408639.75)); // 2025-08-28 is Thursday of week 2381
    EXPECT_EQ(f[0].fix_type, 4);
    EXPECT_EQ(f[1].fix_type, 3);
    EXPECT_EQ(f[2].fix_type, 1);
    EXPECT_DOUBLE_EQ(f[2].std_ned_m.y(), 1.4);
    EXPECT_FALSE(f[0].has_velocity);

    // the same epoch in UTC (18 leap seconds in 2025) and as GPS week and time of week
    std::string utc_header = kHeader;
    utc_header.replace(utc_header.find("GPST"), 4, "UTC ");
    const std::string utc =
        dir.write("u.pos", utc_header + "2025/08/28 17:30:21.750   40.0966916 -105.1471665 1580.048 1 25 "
                                        "0.01 0.01 0.02 0 0 0 0 99\n");
    EXPECT_EQ(read_rtklib_pos(utc, GnssHeights::FromHeader)[0].utime, f[0].utime);
    const std::string tow = dir.write("w.pos", kHeader + "2381 408639.750   40.0966916 -105.1471665 1580.048 1 25 "
                                                         "0.01 0.01 0.02 0 0 0 0 99\n");
    EXPECT_EQ(read_rtklib_pos(tow, GnssHeights::FromHeader)[0].utime, f[0].utime);

    // ECEF with its covariance: the same point and its NED std
    const nav::Geodetic p{40.0966916 * kDeg, -105.1471665 * kDeg, 1580.048};
    const Eigen::Vector3d x = nav::geodetic_to_ecef(p);
    char row[256];
    std::snprintf(row, sizeof row, "2025/08/28 17:30:39.750 %.4f %.4f %.4f 1 25 0.0200 0.0200 0.0200 0 0 0 0 99\n",
                  x.x(), x.y(), x.z());
    const std::string ecef = dir.write(
        "e.pos", "%  GPST                   x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   sdy(m)   sdz(m)"
                 "  sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio\n" +
                     std::string(row));
    const auto e = read_rtklib_pos(ecef, GnssHeights::FromHeader);
    EXPECT_NEAR(e[0].pos.lat_rad, p.lat_rad, 1e-9);
    EXPECT_NEAR(e[0].pos.h_m, p.h_m, 1e-3);
    EXPECT_NEAR(e[0].std_ned_m.norm(), std::sqrt(3.0) * 0.02, 1e-9) << "a rotation keeps the trace";

    // geodetic heights in the header: converted with EGM96
    std::string geo_header = kHeader;
    geo_header.replace(geo_header.find("ellipsoidal"), 11, "geodetic");
    const std::string geo = dir.write("g.pos", geo_header + "2381 408639.750   40.0966916 -105.1471665 1580.048 1 25 "
                                                            "0.01 0.01 0.02 0 0 0 0 99\n");
    RtklibReport gr;
    const auto gf = read_rtklib_pos(geo, GnssHeights::FromHeader, &gr);
    EXPECT_TRUE(gr.heights_above_geoid);
    EXPECT_NEAR(gf[0].pos.h_m - 1580.048, -16.11, 0.01) << "EGM96 N near Boulder, CO";
}

TEST(RtklibPos, ErrorsNameTheFileAndLine) {
    const test::TempDir dir;
    const std::string row = "2025/08/28 17:30:39.750   40.0966916 -105.1471665 1580.048 1 25 0.01 0.01 0.02 0 0 0 0 "
                            "99\n";
    const std::string back = dir.write("b.pos", kHeader + row +
                                                    "2025/08/28 17:30:39.500   40.0966916 -105.1471665 1580.048 1 25 "
                                                    "0.01 0.01 0.02 0 0 0 0 99\n");
    EXPECT_EQ(error_of(back), back + ":5: time 2025/08/28 17:30:39.500 goes back from line 4");
    const std::string zero = dir.write("z.pos", kHeader + "2025/08/28 17:30:39.750 40.0 -105.0 1580.0 1 25 0.0 0.01 "
                                                          "0.02 0 0 0 0 99\n");
    EXPECT_EQ(error_of(zero), zero + ":4: position std N is 0 m, not positive");
    const std::string date = dir.write("d.pos", kHeader + "2025/02/30 17:30:39.750 40.0 -105.0 1580.0 1 25 0.01 0.01 "
                                                          "0.02 0 0 0 0 99\n");
    EXPECT_EQ(error_of(date), date + ":4: bad time '2025/02/30 17:30:39.750': no such date or time of day");
    const std::string dms = dir.write("m.pos", "%  GPST                  latitude(d'\") longitude(d'\") height(m) Q ns "
                                               "sdn(m) sde(m) sdu(m)\n");
    EXPECT_NE(error_of(dms).find("m.pos:1: latitude and longitude in degrees, minutes, seconds"), std::string::npos)
        << error_of(dms);
    const std::string enu = dir.write("n.pos", "%  GPST  e-baseline(m) n-baseline(m) u-baseline(m) Q ns sde(m) sdn(m) "
                                               "sdu(m)\n");
    EXPECT_NE(error_of(enu).find("an ENU baseline has no absolute position"), std::string::npos) << error_of(enu);
    const std::string fields = dir.write("f.pos", kHeader + "2025/08/28 17:30:39.750 40.0 -105.0 1580.0 1 25\n");
    EXPECT_EQ(error_of(fields), fields + ":4: expected 15 fields (the column header's), found 7");
    const std::string kf = dir.write("k.txt", "408639.75 40.0 -105.0 1580.0 0.01 0.01 0.02\n");
    try {
        read_gnss_file(kf, 2381, GnssHeights::Egm96);
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()), "--gnss-heights egm96 applies to RTKLIB .pos files; " + kf +
                                             " is KF-GINS text, whose heights are ellipsoidal");
    }
}

} // namespace
} // namespace geotraj::client
