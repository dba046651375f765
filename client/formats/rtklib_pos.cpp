#include "client/formats/rtklib_pos.hpp"

#include "client/cli/time_arg.hpp"
#include "client/formats/file_time.hpp"
#include "client/formats/numeric_text.hpp"
#include "client/trajectory/map_frame.hpp"
#include "service/nav/earth.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace geotraj::client {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kFixSingle = 1, kFixDgps = 2, kFixFloat = 3, kFixFixed = 4; // geotraj::dgps_t::FIX_*

std::vector<std::string> tokens_of(const std::string &line) {
    std::vector<std::string> t;
    std::istringstream ss(line);
    for (std::string w; ss >> w;) {
        t.push_back(w);
    }
    return t;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// A column name without its unit: "sdn(m)" -> "sdn".
std::string column_key(const std::string &name) { return lower(name.substr(0, name.find('('))); }

int integer(const std::string &text, const std::string &whole, const std::string &path, int line_no) {
    int v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || ptr != text.data() + text.size()) {
        throw line_error(path, line_no, "bad time '" + whole + "'");
    }
    return v;
}

// "2025/08/28" "17:30:39.749" on the GPS or UTC time scale -> utime.
int64_t calendar_utime(const std::string &date, const std::string &time, bool utc, const std::string &path,
                       int line_no) {
    const std::string whole = date + " " + time;
    if (date.size() != 10 || date[4] != '/' || date[7] != '/' || time.size() < 8 || time[2] != ':' || time[5] != ':') {
        throw line_error(path, line_no, "bad time '" + whole + "': expected yyyy/mm/dd hh:mm:ss.sss");
    }
    try {
        return calendar_to_utime(
            integer(date.substr(0, 4), whole, path, line_no), integer(date.substr(5, 2), whole, path, line_no),
            integer(date.substr(8, 2), whole, path, line_no), integer(time.substr(0, 2), whole, path, line_no),
            integer(time.substr(3, 2), whole, path, line_no), parse_number(time.substr(6), path, line_no), utc);
    } catch (const std::runtime_error &e) {
        const std::string what = e.what();
        if (what.rfind(path + ":", 0) == 0) {
            throw;
        }
        throw line_error(path, line_no, "bad time '" + whole + "': " + what);
    }
}

// The '%' line that names the columns (of a latitude/longitude, ECEF or ENU solution).
bool is_column_header(const std::string &line) {
    return line.find("latitude(") != std::string::npos || line.find("x-ecef(") != std::string::npos ||
           line.find("e-baseline(") != std::string::npos;
}

// The covariance element RTKLIB writes as sign(c) sqrt(|c|).
double signed_square(double s) { return s < 0.0 ? -s * s : s * s; }

struct Columns {
    bool ecef = false;
    bool utc = false;
    std::map<std::string, std::size_t> at; // column key -> token index in a data line
    std::size_t count = 0;                 // tokens in a data line
};

Columns parse_column_header(const std::string &line, const std::string &path, int line_no) {
    std::vector<std::string> names = tokens_of(line.substr(1));
    Columns c;
    if (names.empty() || (names[0] != "GPST" && names[0] != "UTC")) {
        throw line_error(path, line_no,
                         "the time column is '" + (names.empty() ? std::string() : names[0]) +
                             "': geotraj reads GPST or UTC (RTKLIB option out-timesys)");
    }
    c.utc = names[0] == "UTC";
    if (line.find("latitude(d'") != std::string::npos) {
        throw line_error(path, line_no,
                         "latitude and longitude in degrees, minutes, seconds: write them in decimal degrees "
                         "(RTKLIB option out-solformat llh, out-degformat deg)");
    }
    for (std::size_t i = 1; i < names.size(); ++i) {
        c.at[column_key(names[i])] = i + 1; // the time takes two tokens in the data lines
    }
    c.count = names.size() + 1;
    c.ecef = c.at.count("x-ecef") > 0;
    if (!c.ecef && c.at.count("latitude") == 0) {
        throw line_error(path, line_no,
                         "neither latitude/longitude/height nor x/y/z-ecef columns (an ENU baseline has no "
                         "absolute position)");
    }
    for (const char *need : {"q", c.ecef ? "sdx" : "sdn", c.ecef ? "sdy" : "sde", c.ecef ? "sdz" : "sdu"}) {
        if (c.at.count(need) == 0) {
            throw line_error(path, line_no, std::string("no column ") + need);
        }
    }
    return c;
}

int fix_type_of(int q) {
    switch (q) {
    case 1:
        return kFixFixed;
    case 2:
    case 6:
        return kFixFloat;
    case 3:
    case 4:
        return kFixDgps;
    case 5:
        return kFixSingle;
    default:
        return 0;
    }
}

} // namespace

bool looks_like_rtklib_pos(const std::string &path) {
    std::ifstream in(path);
    std::string line;
    for (int n = 0; n < 200 && std::getline(in, line); ++n) {
        if (line.empty()) {
            continue;
        }
        if (line[0] != '%') {
            return false;
        }
        if (is_column_header(line)) {
            return true;
        }
    }
    return false;
}

std::vector<nav::DgpsFix> read_rtklib_pos(const std::string &path, GnssHeights heights, RtklibReport *report) {
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
    }
    RtklibReport r;
    std::optional<Columns> columns;
    std::string header;
    bool header_done = false;
    std::optional<MapFrame> geoid; // made when the heights are above the geoid
    std::vector<nav::DgpsFix> fixes;
    std::vector<std::string> previous_tokens;
    int previous_line = 0;
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') {
            line.pop_back();
        }
        if (line.empty()) {
            continue;
        }
        if (line[0] == '%') {
            header += lower(line) + "\n";
            if (is_column_header(line)) {
                columns = parse_column_header(line, path, line_no);
            }
            continue;
        }
        if (!columns) {
            throw line_error(path, line_no, "data before the column header ('%  GPST  latitude(deg) ...')");
        }
        if (!header_done) { // the first data line: which heights?
            header_done = true;
            r.heights_above_geoid = heights == GnssHeights::Egm96 || (heights == GnssHeights::FromHeader &&
                                                                      header.find("geodetic") != std::string::npos);
            r.time_system = columns->utc ? "UTC" : "GPST";
            if (r.heights_above_geoid) {
                geoid.emplace(MapFrameSpec{"", "egm96"});
            }
        }
        const std::vector<std::string> t = tokens_of(line);
        if (t.size() != columns->count) {
            throw line_error(path, line_no,
                             "expected " + std::to_string(columns->count) + " fields (the column header's), found " +
                                 std::to_string(t.size()));
        }
        ++r.series.rows;
        const auto col = [&](const char *key) { return parse_number(t[columns->at.at(key)], path, line_no); };
        const int q = static_cast<int>(col("q"));
        if (q < 1 || q > 6) {
            ++r.per_q[0];
            continue;
        }
        nav::DgpsFix f;
        if (t[0].find('/') != std::string::npos) {
            f.utime = calendar_utime(t[0], t[1], columns->utc, path, line_no);
        } else if (columns->utc) {
            throw line_error(path, line_no, "GPS week and time of week with UTC: write GPST or a UTC calendar time");
        } else {
            f.utime = file_utime(path, line_no, integer(t[0], t[0] + " " + t[1], path, line_no),
                                 parse_number(t[1], path, line_no));
        }
        if (!fixes.empty() && f.utime <= fixes.back().utime) {
            if (f.utime == fixes.back().utime && t == previous_tokens) {
                ++r.series.duplicates_dropped;
                continue;
            }
            throw line_error(path, line_no,
                             "time " + t[0] + " " + t[1] +
                                 (f.utime == fixes.back().utime
                                      ? " repeats line " + std::to_string(previous_line) + " with other values"
                                      : " goes back from line " + std::to_string(previous_line)));
        }
        if (columns->ecef) {
            const Eigen::Vector3d x_e(col("x-ecef"), col("y-ecef"), col("z-ecef"));
            f.pos = nav::ecef_to_geodetic(x_e);
            Eigen::Matrix3d P_e;
            const double sxy = columns->at.count("sdxy") ? signed_square(col("sdxy")) : 0.0;
            const double syz = columns->at.count("sdyz") ? signed_square(col("sdyz")) : 0.0;
            const double szx = columns->at.count("sdzx") ? signed_square(col("sdzx")) : 0.0;
            P_e << signed_square(col("sdx")), sxy, szx, //
                sxy, signed_square(col("sdy")), syz,    //
                szx, syz, signed_square(col("sdz"));
            const Eigen::Matrix3d C_en = nav::C_ne(f.pos.lat_rad, f.pos.lon_rad).transpose(); // e -> n
            f.std_ned_m = (C_en * P_e * C_en.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
        } else {
            const double lat = col("latitude"), lon = col("longitude");
            if (std::abs(lat) > 90.0 || std::abs(lon) > 360.0) {
                throw line_error(path, line_no,
                                 "latitude " + format_number(lat) + ", longitude " + format_number(lon) +
                                     " deg are not a position");
            }
            f.pos = {lat * kDeg, lon * kDeg, col("height")};
            f.std_ned_m = {col("sdn"), col("sde"), col("sdu")};
        }
        for (int k = 0; k < 3; ++k) {
            if (!(f.std_ned_m[k] > 0.0)) {
                throw line_error(path, line_no,
                                 std::string("position std ") + "NED"[k] + " is " + format_number(f.std_ned_m[k]) +
                                     " m, not positive");
            }
        }
        if (geoid) { // h = H + N, N = h - H of the geoid at the point
            const double N = -geoid->to_map(nav::Geodetic{f.pos.lat_rad, f.pos.lon_rad, 0.0}).height_m;
            f.pos.h_m += N;
        }
        if (columns->at.count("vn") && columns->at.count("ve") && columns->at.count("vu") &&
            columns->at.count("sdvn") && columns->at.count("sdve") && columns->at.count("sdvu")) {
            f.vel_n = {col("vn"), col("ve"), -col("vu")};
            f.std_vel_ned_mps = {col("sdvn"), col("sdve"), col("sdvu")};
            f.has_velocity = f.std_vel_ned_mps.minCoeff() > 0.0;
        }
        f.fix_type = fix_type_of(q);
        ++r.per_q[static_cast<std::size_t>(q)];
        fixes.push_back(f);
        previous_tokens = t;
        previous_line = line_no;
    }
    if (in.bad()) {
        throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
    }
    if (!columns) {
        throw std::runtime_error(path + ": no RTKLIB column header ('%  GPST  latitude(deg) ...')");
    }
    if (fixes.empty()) {
        throw std::runtime_error(path + ": no solution epochs");
    }
    if (report != nullptr) {
        *report = r;
    }
    return fixes;
}

std::string describe_rtklib(const std::string &path, const RtklibReport &r) {
    static const char *kNames[] = {"none", "fix", "float", "sbas", "dgps", "single", "ppp"};
    std::string s = path + ": RTKLIB .pos, " + r.time_system + ", " + std::to_string(r.series.rows) + " epochs (";
    bool first = true;
    for (std::size_t q = 1; q < r.per_q.size(); ++q) {
        if (r.per_q[q] > 0) {
            s += (first ? "" : ", ") + std::string("Q") + std::to_string(q) + " " + kNames[q] + " " +
                 std::to_string(r.per_q[q]);
            first = false;
        }
    }
    s += ")";
    if (r.per_q[0] > 0) {
        s += "; " + std::to_string(r.per_q[0]) + " without a solution dropped";
    }
    if (r.series.duplicates_dropped > 0) {
        s += "; " + std::to_string(r.series.duplicates_dropped) + " exact duplicates dropped";
    }
    s += r.heights_above_geoid ? "; heights above the geoid made ellipsoidal with EGM96" : "; ellipsoidal heights";
    return s;
}

} // namespace geotraj::client
