#include "service/recorder/interval_estimate.hpp"

#include <algorithm>

namespace geotraj::recorder {

void IntervalEstimate::add(int64_t step_us) {
    steps_[next_] = step_us;
    next_ = (next_ + 1) % kSteps;
    count_ = std::min(count_ + 1, kSteps);
    std::array<int64_t, kSteps> sorted = steps_;
    const auto end = sorted.begin() + static_cast<std::ptrdiff_t>(count_);
    const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>((count_ - 1) / 2);
    std::nth_element(sorted.begin(), middle, end);
    median_us_ = *middle;
}

} // namespace geotraj::recorder
