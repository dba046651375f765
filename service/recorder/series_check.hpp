// The time and sequence check of one series (one kind of sample of one source): each
// accepted sample must be later than the previous one; a jump in seq counts missing samples.
#pragma once

#include <cstdint>
#include <optional>

namespace geotraj::recorder {

enum class Order { Accept, Duplicate, OutOfOrder };

class SeriesCheck {
public:
    // Accept updates the series; `missing` is set to the samples skipped by seq (0 if none).
    Order check(int64_t utime, int64_t seq, int64_t &missing);

    // Continues after a stored sample (a restart resumes a mission).
    void prime(int64_t utime, int64_t seq);
    void reset();

private:
    std::optional<int64_t> last_utime_;
    int64_t last_seq_ = 0;
};

} // namespace geotraj::recorder
