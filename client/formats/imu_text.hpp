// IMU text files. By default the KF-GINS IMU file: GPS seconds of week, dtheta x y z (rad),
// dvel x y z (m/s); each row is the increment over the interval ending at its time. Other
// layouts (rates in other units, other column orders, a logger's millisecond ticks placed by an
// RTKLIB time tag) are described by an ImuTextFormat (client/formats/imu_text_format.hpp). The
// axes are the sensor's: the engine turns them into the body frame (engine settings imu_axes,
// imu_mounting_deg).
//
// What real loggers write, and what the reader makes of it:
//   - a file with a tick_ms column was captured from a stream: its first line and an
//     unterminated last line are partial, skipped and counted (client/formats/numeric_text.hpp);
//   - stale reads (a logger polling faster than the sensor writes) are dropped and counted, and
//     then (or when asked) the samples' times are fitted by lines
//     (client/formats/polled_samples.hpp);
//   - rates are integrated to increments (client/formats/imu_rates.hpp);
//   - the nominal interval is the median of the intervals between rows (robust to gaps and
//     jitter); a row's increment covers its interval to the previous row, or the nominal one
//     after a gap (an interval over 1.5 nominal: samples were lost, not stretched), so the
//     engine bridges the gap (service/adjust/input_check.hpp) instead of integrating one
//     increment over it;
//   - a row repeating the previous one exactly (time and values) is dropped and counted; the
//     same time with other values, or a time going back, is an error naming both lines;
//   - intervals under half the nominal (overlapping samples) are counted;
//   - seconds of week wrap to 0 at the week's end (client/formats/file_time.hpp).
#pragma once

#include "client/formats/imu_text_format.hpp"
#include "service/nav/imu_sample.hpp"

#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

// What reading a time series from a text file found and did.
struct TextSeriesReport {
    std::size_t rows = 0;               // data rows read
    std::size_t duplicates_dropped = 0; // rows repeating the previous one exactly
    double nominal_interval_s = 0.0;    // median interval (IMU)
    std::size_t gaps = 0;               // intervals over 1.5 nominal (IMU)
    double longest_gap_s = 0.0;         // the longest of them, minus one nominal interval
    double total_gap_s = 0.0;           // the time missing in all of them
    std::size_t short_intervals = 0;    // intervals under half the nominal (IMU)
    int week_rollovers = 0;             // seconds of week that wrapped to 0
    std::size_t partial_lines = 0;      // first / unterminated last lines of a captured stream, not read
    double tick_clock_ppm = 0.0;        // the logger's tick rate against its time tag's clock, minus 1, ppm
    std::size_t stale_reads = 0;        // rows repeating the row before sooner than the sensor period (IMU)
    double sensor_period_s = 0.0;       // the period stale reads were told by
    std::size_t times_fitted = 0;       // samples whose times were put on least-squares lines (IMU)
    std::size_t time_fit_lines = 0;     // the lines (stretches between lost samples)
    std::size_t times_kept_as_read = 0; // samples of stretches whose fit was refused
    double time_fit_period_s = 0.0;     // the sample period of the longest stretch
    double time_fit_rms_s = 0.0;        // times as read minus the lines
    double time_fit_max_s = 0.0;
    std::string rates_units; // rates integrated to increments, in these units; empty: increments
    std::size_t samples = 0; // IMU samples (increments) delivered
};

// The samples of an IMU file, in the sensor's axes. Throws std::runtime_error naming the file
// and line of a bad row. `gps_week` places seconds of week; with a time tag, the tag's week
// must be the same when one is given.
std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week,
                                          const ImuTextFormat &format, TextSeriesReport *report = nullptr);

// The KF-GINS IMU file (the default ImuTextFormat).
std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week,
                                          TextSeriesReport *report = nullptr);

// One line for the user, e.g. "imu.txt: 50021 rows, nominal interval 0.010000 s; 20 exact
// duplicates dropped; 2 gaps (longest 0.500 s, 0.550 s in all) left to the adjustment to bridge".
std::string describe_series(const std::string &path, const TextSeriesReport &report);

// Whether the reader found anything a user should hear of: duplicates, gaps, overlapping
// samples, week rollovers, partial lines, stale reads, fitted times, rates converted.
bool series_notable(const TextSeriesReport &report);

} // namespace geotraj::client
