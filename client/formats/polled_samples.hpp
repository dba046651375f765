// Samples of a sensor read by a logger that polls faster than the sensor writes: each poll
// writes a row with the poll's time and whatever the sensor's output registers hold, so a
// sample is written once or more (the real walk: a ~100.5 Hz IMU polled every 6-9 ms, 34 % of
// the rows repeat the row before at a new time), and its time is the first poll after it was
// made (late by up to one poll interval).
//
// Stale reads: a row repeating all six values of the row before, less than 0.95 of the
// sensor's sample period after those values first appeared, is the same sample read again,
// not a new one: dropped and counted. The period is the mean interval between fresh rows (rows
// whose values differ from the row before), leaving out intervals over three median row
// intervals (where the values stood still, or samples were lost): the mean, because single
// fresh intervals are one or two polls (6-9 or 12-15 ms in the walk, whose median is neither).
// A noise-free simulated file, whose values may repeat from one regular sample to the next,
// keeps its repeats: they come one full period apart. With fewer than 30 fresh intervals
// nothing is called stale (too little to tell).
//
// Time fit: the sensor samples at a steady rate on its own clock, so the times of its samples
// lie on a line t_k = t_0 + k T; the poll times scatter about it by the poll interval. A
// least-squares line through (k, t_k) (Koch 1999, §3.2, the straight-line fit) replaces them,
// stretch by stretch: a stretch ends where an interval exceeds two sample periods (samples
// lost). A stretch whose residuals exceed one sample period (a lost sample the jitter hid,
// which would shift the sample numbers) keeps its times as read, and is counted. The mean
// poll delay (about half a poll interval) stays in the fitted times, as it stays in times as
// read; a known delay goes in the engine setting gnss_time_offset_ms.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace geotraj::client {

struct PolledRow {
    int64_t utime = 0;
    std::array<double, 6> values{}; // gyro x y z, accel x y z, as read
};

struct StaleReads {
    std::size_t dropped = 0;
    double sensor_period_s = 0.0; // 0 when there were too few rows to tell
};

// Drops the stale reads from `rows` (in time order).
StaleReads drop_stale_reads(std::vector<PolledRow> &rows);

struct TimeFitReport {
    std::size_t fitted = 0;       // samples whose time was put on a fitted line
    std::size_t stretches = 0;    // lines fitted
    std::size_t kept_as_read = 0; // samples of stretches whose fit was refused
    double period_s = 0.0;        // the fitted sample period of the longest stretch
    double residual_rms_s = 0.0;  // times as read minus the lines, over the fitted samples
    double residual_max_s = 0.0;  // the largest |residual|
};

// Puts the times of `rows` on least-squares lines, stretch by stretch. `sensor_period_s` > 0.
TimeFitReport fit_sample_times(std::vector<PolledRow> &rows, double sensor_period_s);

} // namespace geotraj::client
