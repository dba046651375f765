// The nominal sampling interval of a series: the median of its last steps (robust to the odd
// gap or late sample, and following a change of rate within a few samples).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace geotraj::recorder {

class IntervalEstimate {
public:
    static constexpr size_t kSteps = 15;

    // A step between two accepted samples, µs (> 0).
    void add(int64_t step_us);
    bool known() const { return count_ > 0; }
    // The median of the last kSteps steps (the lower middle of an even count); 0 when unknown.
    int64_t us() const { return median_us_; }

private:
    std::array<int64_t, kSteps> steps_{};
    size_t count_ = 0;
    size_t next_ = 0;
    int64_t median_us_ = 0;
};

} // namespace geotraj::recorder
