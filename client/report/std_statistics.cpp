#include "client/report/std_statistics.hpp"

#include <cmath>

namespace geotraj::client {

void StdStatisticsAccumulator::Sums::add(double x, int64_t utime, bool first) {
    sum += x;
    sum_sq += x * x;
    if (first || x < min) {
        min = x;
    }
    if (first || x > max) {
        max = x;
        max_utime = utime;
    }
}

StdStatistic StdStatisticsAccumulator::Sums::statistic(int64_t n) const {
    if (n == 0) {
        return {};
    }
    const double dn = static_cast<double>(n);
    return {sum / dn, std::sqrt(sum_sq / dn), min, max, max_utime};
}

void StdStatisticsAccumulator::add(const storage::TrajectoryEpochRow &e) {
    const bool first = n_ == 0;
    for (int k = 0; k < 3; ++k) {
        pos_[k].add(e.std_pos_ned_m[k], e.utime, first);
        vel_[k].add(e.std_vel_ned_mps[k], e.utime, first);
        rpy_[k].add(e.std_rpy_rad[k], e.utime, first);
    }
    horizontal_.add(std::hypot(e.std_pos_ned_m[0], e.std_pos_ned_m[1]), e.utime, first);
    ++n_;
}

TrajectoryStdStatistics StdStatisticsAccumulator::result() const {
    TrajectoryStdStatistics s;
    s.epochs = n_;
    for (int k = 0; k < 3; ++k) {
        s.pos_ned_m[k] = pos_[k].statistic(n_);
        s.vel_ned_mps[k] = vel_[k].statistic(n_);
        s.rpy_rad[k] = rpy_[k].statistic(n_);
    }
    s.pos_horizontal_m = horizontal_.statistic(n_);
    return s;
}

} // namespace geotraj::client
