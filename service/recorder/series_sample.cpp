#include "service/recorder/series_sample.hpp"

#include <cmath>

namespace geotraj::recorder {

namespace {

template <class Row> bool equal_but_seq(const Row &a, Row b) {
    b.seq = a.seq;
    return a == b;
}

} // namespace

bool same_measurement(const storage::ImuRow &a, const storage::ImuRow &b) { return equal_but_seq(a, b); }

bool same_measurement(const storage::DgpsRow &a, const storage::DgpsRow &b) { return equal_but_seq(a, b); }

int64_t stated_interval_us(const storage::ImuRow &row) { return std::llround(row.dt_s * 1e6); }

int64_t stated_interval_us(const storage::DgpsRow &) { return 0; }

} // namespace geotraj::recorder
