#include "service/recorder/series_check.hpp"

namespace geotraj::recorder {

Order SeriesCheck::check(int64_t utime, int64_t seq, int64_t &missing) {
    missing = 0;
    if (last_utime_) {
        if (utime == *last_utime_) {
            return Order::Duplicate;
        }
        if (utime < *last_utime_) {
            return Order::OutOfOrder;
        }
        if (seq > last_seq_ + 1) {
            missing = seq - last_seq_ - 1;
        }
    }
    last_utime_ = utime;
    last_seq_ = seq;
    return Order::Accept;
}

void SeriesCheck::prime(int64_t utime, int64_t seq) {
    last_utime_ = utime;
    last_seq_ = seq;
}

void SeriesCheck::reset() { last_utime_.reset(); }

} // namespace geotraj::recorder
