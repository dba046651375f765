#include "service/sim/sim_random.hpp"

#include <cmath>
#include <numbers>

namespace geotraj::sim {

namespace {

std::mt19937_64 seeded_engine(uint64_t seed, uint32_t stream) {
    std::seed_seq seq{static_cast<uint32_t>(seed & 0xffffffffu), static_cast<uint32_t>(seed >> 32), stream};
    return std::mt19937_64(seq);
}

} // namespace

SimRng::SimRng(uint64_t seed, uint32_t stream) : engine_(seeded_engine(seed, stream)) {}

double SimRng::uniform() {
    // the top 53 bits of the 64-bit output scaled by 2^-53
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double SimRng::normal() {
    if (has_spare_) {
        has_spare_ = false;
        return spare_;
    }
    const double u1 = 1.0 - uniform(); // in (0, 1], so the logarithm is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
}

Eigen::Vector3d SimRng::normal3() {
    const double x = normal();
    const double y = normal();
    const double z = normal();
    return {x, y, z};
}

} // namespace geotraj::sim
