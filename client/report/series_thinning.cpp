#include "client/report/series_thinning.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace geotraj::client {

SeriesThinner::SeriesThinner(int64_t total_samples, int columns)
    : total_(std::max<int64_t>(1, total_samples)), columns_(std::max(1, columns)) {}

void SeriesThinner::add(double x, double y) {
    const int64_t i = index_++;
    const int column = static_cast<int>(std::min<int64_t>(columns_ - 1, i * columns_ / total_));
    if (column != column_) {
        close_group();
        column_ = column;
    }
    if (!std::isfinite(x) || !std::isfinite(y)) {
        return;
    }
    Group &g = group_;
    const PlotPoint p{x, y};
    if (g.first_index < 0) {
        g.first_index = g.min_index = g.max_index = i;
        g.first = g.min = g.max = p;
    }
    if (y < g.min.y) {
        g.min_index = i;
        g.min = p;
    }
    if (y > g.max.y) {
        g.max_index = i;
        g.max = p;
    }
    g.last_index = i;
    g.last = p;
}

void SeriesThinner::close_group() {
    Group &g = group_;
    if (g.first_index < 0) {
        return;
    }
    std::array<std::pair<int64_t, PlotPoint>, 4> kept{{
        {g.first_index, g.first},
        {g.min_index, g.min},
        {g.max_index, g.max},
        {g.last_index, g.last},
    }};
    std::sort(kept.begin(), kept.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
    int64_t previous = -1;
    for (const auto &[index, p] : kept) {
        if (index != previous) {
            out_.push_back(p);
            previous = index;
        }
    }
    g = Group{};
}

std::vector<PlotPoint> SeriesThinner::points() const {
    SeriesThinner copy = *this;
    copy.close_group();
    return copy.out_;
}

} // namespace geotraj::client
