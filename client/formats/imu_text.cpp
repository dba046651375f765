#include "client/formats/imu_text.hpp"

#include "client/formats/file_time.hpp"
#include "client/formats/imu_rates.hpp"
#include "client/formats/numeric_text.hpp"
#include "client/formats/polled_samples.hpp"
#include "client/formats/rtklib_tag.hpp"
#include "service/nav/time.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace geotraj::client {

namespace {

// Median of the intervals between the samples, µs (the lower one of an even count: gaps only
// lengthen intervals; nth_element, O(n)).
int64_t median_interval_us(const std::vector<PolledRow> &samples) {
    std::vector<int64_t> d;
    d.reserve(samples.size());
    for (std::size_t i = 1; i < samples.size(); ++i) {
        d.push_back(samples[i].utime - samples[i - 1].utime);
    }
    const auto mid = d.begin() + static_cast<std::ptrdiff_t>((d.size() - 1) / 2);
    std::nth_element(d.begin(), mid, d.end());
    return *mid;
}

// The tick clock of a file whose time column is a logger's millisecond ticks.
TickClock tick_clock_of(const std::string &path, std::optional<int> gps_week, const ImuTextFormat &format,
                        const TextRows &rows) {
    std::error_code ec;
    if (!std::filesystem::exists(format.tag_path, ec)) {
        throw std::runtime_error(path + ": the tick_ms column is placed in time by an RTKLIB time tag, and " +
                                 format.tag_path + " does not exist (give the tag file with --imu-tag)");
    }
    const RtklibTimeTag tag = read_rtklib_tag(format.tag_path);
    const int64_t tag_week = nav::gps_week_of(tag.start_utime);
    if (gps_week && *gps_week != tag_week) {
        throw std::runtime_error(format.tag_path + ": the time tag starts in GPS week " + std::to_string(tag_week) +
                                 ", not in the given GPS week " + std::to_string(*gps_week));
    }
    const std::size_t col = format.columns.time;
    return TickClock(tag, format.tag_path, path, rows.front().values[col], rows.back().values[col]);
}

// The rows as samples in time order: times from the seconds of week or the ticks, records
// written twice dropped (counted in r), sensor values as gyro x y z, accel x y z.
std::vector<PolledRow> timed_samples(const std::string &path, std::optional<int> gps_week, const ImuTextFormat &format,
                                     const TextRows &rows, TextSeriesReport &r) {
    const ImuColumns &c = format.columns;
    std::optional<FileClock> sow_clock;
    std::optional<TickClock> tick_clock;
    if (c.tick_ms) {
        tick_clock.emplace(tick_clock_of(path, gps_week, format, rows));
        r.tick_clock_ppm = tick_clock->rate_offset() * 1e6;
    } else {
        sow_clock.emplace(path, gps_week);
    }
    const double first_tick = rows.front().values[c.time], last_tick = rows.back().values[c.time];
    std::vector<PolledRow> samples;
    samples.reserve(rows.size());
    std::optional<TextRow> previous;
    for (const TextRow row : rows) {
        const double t = row.values[c.time];
        PolledRow s;
        if (tick_clock) {
            if (!(t >= first_tick && t <= last_tick)) { // bounded before any arithmetic on it
                throw line_error(path, row.line_no,
                                 "tick " + format_number(t) + " ms lies outside the first and last rows' ticks (" +
                                     format_number(first_tick) + " to " + format_number(last_tick) + " ms)");
            }
            s.utime = tick_clock->utime(t);
        } else {
            s.utime = sow_clock->utime(t, row.line_no);
        }
        if (previous && !follows_in_time(path, row, s.utime, *previous, samples.back().utime, c.time)) {
            ++r.duplicates_dropped; // a record written twice
            continue;
        }
        for (std::size_t k = 0; k < 3; ++k) {
            s.values[k] = row.values[c.gyro[k]];
            s.values[3 + k] = row.values[c.accel[k]];
        }
        samples.push_back(s);
        previous = row;
    }
    r.week_rollovers = sow_clock ? sow_clock->rollovers() : 0;
    return samples;
}

// Stale reads dropped and, when the times are poll times (or asked), the times fitted.
void drop_stale_and_fit(std::vector<PolledRow> &samples, TimeFit time_fit, TextSeriesReport &r) {
    const StaleReads stale = drop_stale_reads(samples);
    r.stale_reads = stale.dropped;
    r.sensor_period_s = stale.dropped > 0 ? stale.sensor_period_s : 0.0;
    const bool fit = time_fit == TimeFit::Line || (time_fit == TimeFit::Auto && stale.dropped > 0);
    if (!fit || stale.sensor_period_s <= 0.0) {
        return;
    }
    const TimeFitReport f = fit_sample_times(samples, stale.sensor_period_s);
    r.times_fitted = f.fitted;
    r.time_fit_lines = f.stretches;
    r.times_kept_as_read = f.kept_as_read;
    r.time_fit_period_s = f.period_s;
    r.time_fit_rms_s = f.residual_rms_s;
    r.time_fit_max_s = f.residual_max_s;
}

// Each sample's interval: to the sample before, or the nominal one (the median) after a gap
// (an interval over 1.5 nominal: samples were lost, not stretched); the first has the nominal.
struct Intervals {
    std::vector<double> dt_s;
    std::vector<bool> after_gap;
};

Intervals intervals_of(const std::vector<PolledRow> &samples, TextSeriesReport &r) {
    const int64_t nominal_us = median_interval_us(samples);
    const double nominal_s = nav::utime_to_s(nominal_us);
    r.nominal_interval_s = nominal_s;
    Intervals out{std::vector<double>(samples.size(), nominal_s), std::vector<bool>(samples.size(), false)};
    for (std::size_t i = 1; i < samples.size(); ++i) {
        const int64_t interval_us = samples[i].utime - samples[i - 1].utime;
        if (2 * interval_us > 3 * nominal_us) { // a gap: the increment is the nominal interval's
            out.after_gap[i] = true;
            const double gap_s = nav::utime_to_s(interval_us - nominal_us);
            ++r.gaps;
            r.longest_gap_s = std::max(r.longest_gap_s, gap_s);
            r.total_gap_s += gap_s;
        } else {
            out.dt_s[i] = nav::utime_to_s(interval_us);
            if (2 * interval_us < nominal_us) {
                ++r.short_intervals;
            }
        }
    }
    return out;
}

Eigen::Vector3d vector_of(const PolledRow &row, std::size_t first) {
    return {row.values[first], row.values[first + 1], row.values[first + 2]};
}

} // namespace

std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week,
                                          TextSeriesReport *report) {
    return read_imu_text(path, gps_week, ImuTextFormat{}, report);
}

std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week,
                                          const ImuTextFormat &format, TextSeriesReport *report) {
    const ImuColumns &c = format.columns;
    TextSeriesReport r;
    TextRows rows = c.tick_ms ? read_captured_rows(path, static_cast<int>(c.count), &r.partial_lines)
                              : read_numeric_rows(path, {static_cast<int>(c.count)});
    r.rows = rows.size();
    std::vector<PolledRow> samples = timed_samples(path, gps_week, format, rows, r);
    rows = {}; // a long flight's text rows go before its samples are made
    drop_stale_and_fit(samples, format.time_fit, r);
    if (samples.size() < 2) {
        throw std::runtime_error(path + ": only one IMU row; the sample interval needs at least two");
    }
    const Intervals intervals = intervals_of(samples, r);

    std::vector<nav::ImuSample> imu;
    if (format.quantity == ImuQuantity::Rates) {
        std::vector<RateSample> rates(samples.size());
        for (std::size_t i = 0; i < samples.size(); ++i) {
            rates[i] = {samples[i].utime, intervals.dt_s[i], intervals.after_gap[i],
                        vector_of(samples[i], 0) * format.gyro_to_si, vector_of(samples[i], 3) * format.accel_to_si};
        }
        imu = increments_from_rates(rates);
        r.rates_units = format.units;
    } else { // the file's values are the increments themselves
        imu.resize(samples.size());
        for (std::size_t i = 0; i < samples.size(); ++i) {
            imu[i] = {samples[i].utime, intervals.dt_s[i], vector_of(samples[i], 0), vector_of(samples[i], 3)};
        }
    }
    r.samples = imu.size();
    if (report != nullptr) {
        *report = r;
    }
    return imu;
}

bool series_notable(const TextSeriesReport &r) {
    return r.duplicates_dropped > 0 || r.gaps > 0 || r.short_intervals > 0 || r.week_rollovers > 0 ||
           r.partial_lines > 0 || r.stale_reads > 0 || r.times_fitted > 0 || r.times_kept_as_read > 0 ||
           !r.rates_units.empty();
}

std::string describe_series(const std::string &path, const TextSeriesReport &r) {
    char buf[1536];
    int n = std::snprintf(buf, sizeof buf, "%s: %zu rows", path.c_str(), r.rows);
    const auto add = [&](const char *fmt, auto... args) {
        if (n >= 0 && n < static_cast<int>(sizeof buf)) {
            n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), fmt, args...);
        }
    };
    if (r.partial_lines > 0) {
        add(" (%zu partial lines where the capture started or stopped not read)", r.partial_lines);
    }
    if (r.nominal_interval_s > 0.0) {
        add(", nominal interval %.6f s", r.nominal_interval_s);
    }
    if (r.tick_clock_ppm != 0.0) {
        add("; logger ticks placed by the time tag (tick clock %+.0f ppm)", r.tick_clock_ppm);
    }
    if (r.stale_reads > 0) {
        add("; %zu stale reads dropped (values repeated within the sensor period %.3f ms)", r.stale_reads,
            r.sensor_period_s * 1e3);
    }
    if (r.times_fitted > 0) {
        add("; %zu sample times fitted by %zu line%s (period %.4f ms, residuals rms %.1f ms, max %.1f ms)",
            r.times_fitted, r.time_fit_lines, r.time_fit_lines == 1 ? "" : "s", r.time_fit_period_s * 1e3,
            r.time_fit_rms_s * 1e3, r.time_fit_max_s * 1e3);
    }
    if (r.times_kept_as_read > 0) {
        add("; %zu sample times kept as read (their line fit left residuals over one period: a lost sample?)",
            r.times_kept_as_read);
    }
    if (!r.rates_units.empty()) {
        add("; rates in %s integrated to %zu increments (trapezoid)", r.rates_units.c_str(), r.samples);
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
