#include "client/trajectory/epoch_selection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geotraj::client {

RateSelector::RateSelector(double rate_hz) : period_us_(1e6L / static_cast<long double>(rate_hz)) {
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
        throw std::invalid_argument("the rate must be a positive number of Hz");
    }
}

bool RateSelector::selects(int64_t t_us, std::optional<int64_t> prev_us, std::optional<int64_t> next_us) const {
    const auto t = static_cast<long double>(t_us);
    // the times this epoch is nearest to, within half a period of it: [lo, hi)
    long double lo = t - period_us_ / 2;
    long double hi = t + period_us_ / 2;
    if (prev_us) {
        lo = std::max(lo, (static_cast<long double>(*prev_us) + t) / 2);
    }
    if (next_us) {
        hi = std::min(hi, (t + static_cast<long double>(*next_us)) / 2);
    }
    const long double k = std::ceil(lo / period_us_); // the first multiple at or after lo
    return k * period_us_ < hi;
}

} // namespace geotraj::client
