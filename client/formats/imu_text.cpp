#include "client/formats/imu_text.hpp"

#include "client/formats/file_time.hpp"
#include "client/formats/numeric_text.hpp"
#include "service/nav/time.hpp"

#include <algorithm>
#include <cstdio>

namespace geotraj::client {

namespace {

// Median of the intervals between the samples, µs (the lower one of an even count: gaps only
// lengthen intervals; nth_element, O(n)).
int64_t median_interval_us(const std::vector<nav::ImuSample> &imu) {
    std::vector<int64_t> d;
    d.reserve(imu.size());
    for (std::size_t i = 1; i < imu.size(); ++i) {
        d.push_back(imu[i].utime - imu[i - 1].utime);
    }
    const auto mid = d.begin() + static_cast<std::ptrdiff_t>((d.size() - 1) / 2);
    std::nth_element(d.begin(), mid, d.end());
    return *mid;
}

} // namespace

std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week,
                                          TextSeriesReport *report) {
    const std::vector<TextRow> rows = read_numeric_rows(path, {7});
    FileClock clock(path, gps_week);
    TextSeriesReport r;
    r.rows = rows.size();
    std::vector<nav::ImuSample> imu;
    imu.reserve(rows.size());
    const TextRow *previous = nullptr;
    for (const TextRow &row : rows) {
        const std::vector<double> &v = row.values;
        nav::ImuSample s;
        s.utime = clock.utime(v[0], row.line_no);
        if (previous != nullptr && !follows_in_time(path, row, s.utime, *previous, imu.back().utime)) {
            ++r.duplicates_dropped; // a record written twice
            continue;
        }
        s.dtheta_b = {v[1], v[2], v[3]};
        s.dvel_b = {v[4], v[5], v[6]};
        imu.push_back(s);
        previous = &row;
    }
    if (imu.size() < 2) {
        throw std::runtime_error(path + ": only one IMU row; the sample interval needs at least two");
    }
    const int64_t nominal_us = median_interval_us(imu);
    const double nominal_s = nav::utime_to_s(nominal_us);
    r.nominal_interval_s = nominal_s;
    imu.front().dt_s = nominal_s;
    for (std::size_t i = 1; i < imu.size(); ++i) {
        const int64_t interval_us = imu[i].utime - imu[i - 1].utime;
        if (2 * interval_us > 3 * nominal_us) { // a gap: the increment is the nominal interval's
            imu[i].dt_s = nominal_s;
            const double gap_s = nav::utime_to_s(interval_us - nominal_us);
            ++r.gaps;
            r.longest_gap_s = std::max(r.longest_gap_s, gap_s);
            r.total_gap_s += gap_s;
        } else {
            imu[i].dt_s = nav::utime_to_s(interval_us);
            if (2 * interval_us < nominal_us) {
                ++r.short_intervals;
            }
        }
    }
    r.week_rollovers = clock.rollovers();
    if (report != nullptr) {
        *report = r;
    }
    return imu;
}

bool series_notable(const TextSeriesReport &r) {
    return r.duplicates_dropped > 0 || r.gaps > 0 || r.short_intervals > 0 || r.week_rollovers > 0;
}

std::string describe_series(const std::string &path, const TextSeriesReport &r) {
    char buf[512];
    int n = std::snprintf(buf, sizeof buf, "%s: %zu rows", path.c_str(), r.rows);
    const auto add = [&](const char *fmt, auto... args) {
        if (n >= 0 && n < static_cast<int>(sizeof buf)) {
            n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), fmt, args...);
        }
    };
    if (r.nominal_interval_s > 0.0) {
        add(", nominal interval %.6f s", r.nominal_interval_s);
    }
    if (r.duplicates_dropped > 0) {
        add("; %zu exact duplicates dropped", r.duplicates_dropped);
    }
    if (r.gaps > 0) {
        add("; %zu gaps (longest %.3f s, %.3f s in all) left to the adjustment to bridge", r.gaps, r.longest_gap_s,
            r.total_gap_s);
    }
    if (r.short_intervals > 0) {
        add("; %zu intervals under half the nominal (overlapping samples)", r.short_intervals);
    }
    if (r.week_rollovers > 0) {
        add("; seconds of week wrapped to 0 %d times (week rollover)", r.week_rollovers);
    }
    return buf;
}

} // namespace geotraj::client
