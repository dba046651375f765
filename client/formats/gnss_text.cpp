#include "client/formats/gnss_text.hpp"

#include "client/formats/file_time.hpp"
#include "client/formats/numeric_text.hpp"

#include <cmath>
#include <optional>

namespace geotraj::client {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kFixedAmbiguities = 4; // geotraj::dgps_t::FIX_*

void require_positive_std(const Eigen::Vector3d &std, const std::string &path, int line_no, const char *what) {
    for (int i = 0; i < 3; ++i) {
        if (!(std[i] > 0.0)) {
            throw line_error(path, line_no,
                             std::string(what) + " std must be positive, found " + format_number(std[i]));
        }
    }
}

} // namespace

std::vector<nav::DgpsFix> read_gnss_text(const std::string &path, std::optional<int> gps_week,
                                         TextSeriesReport *report) {
    const TextRows rows = read_numeric_rows(path, {7, 13});
    FileClock clock(path, gps_week);
    TextSeriesReport r;
    r.rows = rows.size();
    std::vector<nav::DgpsFix> fixes;
    fixes.reserve(rows.size());
    std::optional<TextRow> previous;
    for (const TextRow row : rows) {
        const std::span<const double> v = row.values;
        const int line_no = row.line_no;
        nav::DgpsFix f;
        f.utime = clock.utime(v[0], line_no);
        if (previous && !follows_in_time(path, row, f.utime, *previous, fixes.back().utime)) {
            ++r.duplicates_dropped; // a record written twice
            continue;
        }
        previous = row;
        if (std::abs(v[1]) > 90.0) {
            throw line_error(path, line_no, "latitude " + format_number(v[1]) + " deg is outside [-90, 90]");
        }
        f.pos = {v[1] * kDeg, v[2] * kDeg, v[3]};
        f.std_ned_m = {v[4], v[5], v[6]};
        require_positive_std(f.std_ned_m, path, line_no, "position");
        if (v.size() == 13) {
            f.has_velocity = true;
            f.vel_n = {v[7], v[8], v[9]};
            f.std_vel_ned_mps = {v[10], v[11], v[12]};
            require_positive_std(f.std_vel_ned_mps, path, line_no, "velocity");
        }
        f.fix_type = kFixedAmbiguities;
        fixes.push_back(f);
    }
    r.week_rollovers = clock.rollovers();
    if (report != nullptr) {
        *report = r;
    }
    return fixes;
}

} // namespace geotraj::client
