// The noise model of the smoother: the IMU noise densities by group (error_dynamics.hpp) and
// factors on the DGPS variances by group, with their std when estimated
// (noise_estimation.hpp).
#pragma once

#include "service/adjust/error_dynamics.hpp"

#include <array>
#include <cstdint>

namespace geotraj::adjust {

// The DGPS variance groups: horizontal position (N, E), vertical position, velocity.
enum DgpsGroup { kHorizontal = 0, kVertical = 1, kVelocity = 2 };
inline constexpr int kDgpsGroups = 3;
// Factors on the DGPS variances by group (1 = as the fixes' std say).
using DgpsFactors = std::array<double, kDgpsGroups>;

struct NoiseModel {
    NoiseDensities q{}; // IMU noise densities by NoiseGroup
    DgpsFactors r{1.0, 1.0, 1.0};
};

struct NoiseModelStd {
    std::array<double, kNoiseGroups> q{};
    std::array<double, kDgpsGroups> r{};
    std::array<int64_t, kDgpsGroups> r_count{}; // DGPS components per group (0: group not observed)
};

} // namespace geotraj::adjust
