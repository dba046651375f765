// RTKLIB's solution file (.pos, written by rnx2rtkp, rtkpost and rtknavi; RTKLIB 2.4 manual,
// appendix B.5 "Solution file format"): '%' header lines, then one epoch a line.
//
// What is read, from the column header (the last '%' line naming the columns):
//   time      "GPST" or "UTC", as "yyyy/mm/dd hh:mm:ss.sss" or GPS "week tow"; UTC is put on
//             the GPS time scale with the leap seconds (client/cli/time_arg.hpp);
//   position  latitude(deg) longitude(deg) height(m), or x-ecef(m) y-ecef(m) z-ecef(m) (turned
//             into latitude, longitude, ellipsoidal height, Groves 2013 §2.4.2); degrees-minutes-
//             seconds and ENU baselines are refused;
//   Q         1 fix, 2 float, 3 sbas, 4 dgps, 5 single, 6 ppp: geotraj's FIX_FIXED, FIX_FLOAT,
//             FIX_DGPS (sbas, dgps), FIX_SINGLE, FIX_FLOAT (ppp: decimetres like a float); counted
//             per Q; 0 or others (no solution) are dropped and counted;
//   std       sdn sde sdu (m), or sdx sdy sdz sdxy sdyz sdzx turned from ECEF into NED (RTKLIB
//             writes the off-diagonal terms as sign(c) sqrt(|c|)); a std that is not positive is
//             an error naming the line;
//   velocity  vn ve vu (m/s) with sdvn sdve sdvu when present (vd = -vu);
//   heights   ellipsoidal when the header says "ellipsoidal" or says nothing (RTKLIB's default);
//             "geodetic" (above the geoid) needs a geoid: heights_above_geoid gives it (EGM96
//             through PROJ, client/trajectory/map_frame.hpp) or the read fails saying so.
// Rows repeating the previous one exactly are dropped and counted; a time going back, or the
// same time with other values, is an error naming both lines.
#pragma once

#include "client/formats/imu_text.hpp"
#include "service/nav/dgps_fix.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

struct RtklibReport {
    TextSeriesReport series;
    std::array<std::size_t, 7> per_q{}; // epochs of each Q (index 1..6); [0]: no solution, dropped
    bool heights_above_geoid = false;   // the file's heights were above the geoid (converted)
    std::string time_system;            // "GPST" or "UTC"
};

enum class GnssHeights { FromHeader, Ellipsoidal, Egm96 };

// Whether the file starts like an RTKLIB solution file (a '%' header with a column line).
bool looks_like_rtklib_pos(const std::string &path);

// The fixes of the file. `heights`: FromHeader follows the header (geodetic heights are
// converted with EGM96); Ellipsoidal or Egm96 override it for files whose header does not say
// (u-blox NAV-PVT hMSL converted to .pos, for one). Throws std::runtime_error naming the file
// and line.
std::vector<nav::DgpsFix> read_rtklib_pos(const std::string &path, GnssHeights heights, RtklibReport *report = nullptr);

// One line for the user: "FILE: RTKLIB .pos, GPST, 536 epochs (Q1 fix 349, Q2 float 187)...".
std::string describe_rtklib(const std::string &path, const RtklibReport &report);

} // namespace geotraj::client
