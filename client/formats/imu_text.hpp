// The KF-GINS IMU text file: GPS seconds of week, dtheta x y z (rad), dvel x y z (m/s), body
// front-right-down; each row is the increment over the interval ending at its time.
//
// What real loggers write, and what the reader makes of it:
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
};

// The samples of an IMU file. Throws std::runtime_error naming the file and line of a bad row.
std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week,
                                          TextSeriesReport *report = nullptr);

// One line for the user, e.g. "imu.txt: 50021 rows, nominal interval 0.010000 s; 20 exact
// duplicates dropped; 2 gaps (longest 0.500 s, 0.550 s in all) left to the adjustment to bridge".
std::string describe_series(const std::string &path, const TextSeriesReport &report);

// Whether the reader found anything a user should hear of: duplicates, gaps, overlapping
// samples, week rollovers.
bool series_notable(const TextSeriesReport &report);

} // namespace geotraj::client
