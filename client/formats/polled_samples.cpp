#include "client/formats/polled_samples.hpp"

#include "service/nav/time.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace geotraj::client {

namespace {

constexpr std::size_t kMinFreshIntervals = 30; // fewer: too little to tell a stale read from a sample
constexpr double kStillFactor = 3.0;           // fresh intervals over this many row intervals: values stood still
constexpr double kStaleFraction = 0.95;        // of the period: a repeat sooner is a stale read

// The sensor's sample period from the rows' times and which rows are fresh, s; 0 when there
// are too few fresh intervals to tell.
double sensor_period_s(const std::vector<PolledRow> &rows, const std::vector<bool> &fresh) {
    std::vector<int64_t> row_intervals;
    row_intervals.reserve(rows.size());
    for (std::size_t i = 1; i < rows.size(); ++i) {
        row_intervals.push_back(rows[i].utime - rows[i - 1].utime);
    }
    if (row_intervals.empty()) {
        return 0.0;
    }
    const auto mid = row_intervals.begin() + static_cast<std::ptrdiff_t>(row_intervals.size() / 2);
    std::nth_element(row_intervals.begin(), mid, row_intervals.end());
    const double still_us = kStillFactor * static_cast<double>(*mid);
    int64_t sum_us = 0;
    std::size_t count = 0;
    std::optional<int64_t> last_fresh;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (!fresh[i]) {
            continue;
        }
        if (last_fresh && static_cast<double>(rows[i].utime - *last_fresh) <= still_us) {
            sum_us += rows[i].utime - *last_fresh;
            ++count;
        }
        last_fresh = rows[i].utime;
    }
    return count < kMinFreshIntervals ? 0.0 : nav::utime_to_s(sum_us) / static_cast<double>(count);
}

struct Line {
    double t0_us = 0.0;     // at k = 0, relative to the stretch's first time as read
    double period_us = 0.0; // per sample
};

// Least-squares line through (k, t_k - t_first), k = 0..n-1 (Koch 1999 §3.2).
Line fit_line(const std::vector<PolledRow> &rows, std::size_t begin, std::size_t end) {
    const double n = static_cast<double>(end - begin);
    const int64_t t_first = rows[begin].utime;
    double sk = 0.0, st = 0.0, skk = 0.0, skt = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
        const double k = static_cast<double>(i - begin);
        const double t = static_cast<double>(rows[i].utime - t_first);
        sk += k;
        st += t;
        skk += k * k;
        skt += k * t;
    }
    Line l;
    l.period_us = (n * skt - sk * st) / (n * skk - sk * sk);
    l.t0_us = (st - l.period_us * sk) / n;
    return l;
}

} // namespace

StaleReads drop_stale_reads(std::vector<PolledRow> &rows) {
    std::vector<bool> fresh(rows.size(), true);
    std::size_t repeats = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        fresh[i] = rows[i].values != rows[i - 1].values;
        repeats += fresh[i] ? 0 : 1;
    }
    StaleReads r;
    r.sensor_period_s = sensor_period_s(rows, fresh);
    if (r.sensor_period_s <= 0.0 || repeats == 0) {
        return r;
    }
    const auto stale_within_us = static_cast<int64_t>(kStaleFraction * r.sensor_period_s * 1e6);
    std::vector<PolledRow> kept;
    kept.reserve(rows.size() - repeats);
    int64_t first_seen = 0; // when the values of kept.back() first appeared
    for (const PolledRow &row : rows) {
        if (!kept.empty() && row.values == kept.back().values && row.utime - first_seen < stale_within_us) {
            ++r.dropped; // the same sample read again before the sensor made the next
            continue;
        }
        kept.push_back(row);
        first_seen = row.utime;
    }
    rows = std::move(kept);
    return r;
}

TimeFitReport fit_sample_times(std::vector<PolledRow> &rows, double sensor_period_s) {
    TimeFitReport r;
    const double period_us = sensor_period_s * 1e6;
    double sum_sq = 0.0;
    std::size_t longest = 0;
    std::size_t begin = 0;
    while (begin < rows.size()) {
        std::size_t end = begin + 1;
        while (end < rows.size() && static_cast<double>(rows[end].utime - rows[end - 1].utime) <= 2.0 * period_us) {
            ++end;
        }
        if (end - begin >= 3) {
            const Line line = fit_line(rows, begin, end);
            const int64_t t_first = rows[begin].utime;
            double max_abs = 0.0, stretch_sq = 0.0;
            for (std::size_t i = begin; i < end; ++i) {
                const double fitted = line.t0_us + line.period_us * static_cast<double>(i - begin);
                const double v = static_cast<double>(rows[i].utime - t_first) - fitted;
                max_abs = std::max(max_abs, std::abs(v));
                stretch_sq += v * v;
            }
            if (max_abs <= period_us) {
                for (std::size_t i = begin; i < end; ++i) {
                    rows[i].utime =
                        t_first + std::llround(line.t0_us + line.period_us * static_cast<double>(i - begin));
                }
                r.fitted += end - begin;
                ++r.stretches;
                sum_sq += stretch_sq;
                r.residual_max_s = std::max(r.residual_max_s, max_abs * 1e-6);
                if (end - begin > longest) {
                    longest = end - begin;
                    r.period_s = line.period_us * 1e-6;
                }
            } else {
                r.kept_as_read += end - begin;
            }
        }
        begin = end;
    }
    r.residual_rms_s = r.fitted > 0 ? std::sqrt(sum_sq / static_cast<double>(r.fitted)) * 1e-6 : 0.0;
    return r;
}

} // namespace geotraj::client
