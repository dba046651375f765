// Thinning a long time series for plotting without changing the picture: the samples are
// split into `columns` consecutive groups of equal count (one per pixel column of the plot:
// at IMU rate time is close to uniform in the sample index) and of each group only the
// first, the lowest, the highest and the last sample are kept, in time order ("M4"
// aggregation, Jugel et al., "M4: a visualization-oriented time series data aggregation",
// VLDB 2014). A line through the kept points covers the same pixels as one through all.
// At most 4 x columns points whatever the length: an hour at 200 Hz (720,000 samples) and
// 900 columns gives at most 3,600 points per curve.
#pragma once

#include "client/report/svg_plot.hpp"

#include <cstdint>
#include <vector>

namespace geotraj::client {

class SeriesThinner {
public:
    // `total_samples`: how many samples add() will be given (a larger count only makes the
    // last group longer); `columns` >= 1.
    SeriesThinner(int64_t total_samples, int columns);

    // The next sample in time order. Samples with a NaN value are skipped.
    void add(double x, double y);

    // The kept points in time order.
    std::vector<PlotPoint> points() const;

private:
    struct Group {
        int64_t first_index = -1, min_index = -1, max_index = -1, last_index = -1;
        PlotPoint first, min, max, last;
    };
    void close_group();

    int64_t total_;
    int columns_;
    int64_t index_ = 0; // of the next sample
    int column_ = 0;
    Group group_;
    std::vector<PlotPoint> out_;
};

} // namespace geotraj::client
