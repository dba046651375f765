// Accuracy figures of a solution: statistics over the trajectory of the standard deviations
// of position, velocity and attitude (what a user quotes as the solution's accuracy).
#pragma once

#include "storage/solution.hpp"

#include <array>
#include <cstdint>
#include <string>

namespace geotraj::client {

// One std component over all epochs.
struct StdStatistic {
    double mean = 0.0;
    double rms = 0.0;
    double min = 0.0;
    double max = 0.0;
    int64_t max_utime = 0; // the epoch of the maximum
};

struct TrajectoryStdStatistics {
    int64_t epochs = 0;
    std::array<StdStatistic, 3> pos_ned_m{};
    StdStatistic pos_horizontal_m; // sqrt(std_N^2 + std_E^2)
    std::array<StdStatistic, 3> vel_ned_mps{};
    std::array<StdStatistic, 3> rpy_rad{};
};

// Accumulates the statistics epoch by epoch, so a long trajectory is streamed, not held.
class StdStatisticsAccumulator {
public:
    void add(const storage::TrajectoryEpochRow &epoch);
    TrajectoryStdStatistics result() const;

private:
    struct Sums {
        double sum = 0.0;
        double sum_sq = 0.0;
        double min = 0.0;
        double max = 0.0;
        int64_t max_utime = 0;
        void add(double x, int64_t utime, bool first);
        StdStatistic statistic(int64_t n) const;
    };
    int64_t n_ = 0;
    std::array<Sums, 3> pos_{}, vel_{}, rpy_{};
    Sums horizontal_;
};

} // namespace geotraj::client
