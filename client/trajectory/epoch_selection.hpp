// Which stored trajectory epochs an export writes: thinning to a rate (--rate HZ) and to a
// point count for quick-look map files (GeoJSON, KML). Both work on a stream of epochs.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace geotraj::client {

// --rate HZ: for every multiple of 1/HZ of GPS time (k / HZ s since the GPS epoch, which for
// integer rates are the multiples within every second of week), the stored epoch nearest to
// it, provided it is within half a period (1 / (2 HZ)); each epoch at most once. No
// interpolation: every value written is a stored one.
class RateSelector {
public:
    explicit RateSelector(double rate_hz);
    // Whether epoch `t_us` is the one nearest to a multiple, given its neighbours in the stored
    // trajectory (nullopt at its ends). Epoch t owns the times closer to it than to a
    // neighbour: [(prev + t) / 2, (t + next) / 2), ties going to the later epoch.
    bool selects(int64_t t_us, std::optional<int64_t> prev_us, std::optional<int64_t> next_us) const;
    double period_us() const { return period_us_; }

private:
    long double period_us_;
};

// The ground track for a quick look: at most `max_points` + 1 points, every 2^k-th epoch
// offered for the smallest k that keeps no more than max_points, plus the last epoch. Memory
// stays within 2 * max_points points however long the flight.
template <class Point> class TrackThinner {
public:
    explicit TrackThinner(std::size_t max_points) : max_points_(max_points < 2 ? 2 : max_points) {}

    void add(const Point &p) {
        if (offered_ % stride_ == 0) {
            kept_.push_back(p);
            if (kept_.size() > max_points_) { // keep every other one: stride doubles
                std::size_t j = 0;
                for (std::size_t i = 0; i < kept_.size(); i += 2) {
                    kept_[j++] = kept_[i];
                }
                kept_.resize(j);
                stride_ *= 2;
            }
            last_kept_ = true;
        } else {
            last_ = p;
            last_kept_ = false;
        }
        ++offered_;
    }

    // The points kept, the last one offered at the end.
    std::vector<Point> points() const {
        std::vector<Point> out = kept_;
        if (!last_kept_ && offered_ > 0) {
            out.push_back(last_);
        }
        return out;
    }
    uint64_t stride() const { return stride_; }

private:
    std::size_t max_points_;
    std::vector<Point> kept_;
    Point last_{};
    bool last_kept_ = false;
    uint64_t offered_ = 0;
    uint64_t stride_ = 1;
};

} // namespace geotraj::client
