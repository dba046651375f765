// The noise model of the smoother: the IMU noise densities by group (error_dynamics.hpp) and
// factors on the DGPS variances by group, with their std when estimated
// (noise_estimation.hpp).
#pragma once

#include "service/adjust/error_dynamics.hpp"

#include <array>
#include <cstdint>

namespace geotraj::adjust {

// The DGPS variance groups: horizontal position (N, E), vertical position, velocity, and the
// positions of fixes without fixed ambiguities (float, code-differential, single) apart. Those
// are held at 1, never estimated: their std are the receiver's guesses times the user's
// dgps_std_scale_float/_dgps/_single, and their errors are offsets that last the float period
// more than scatter, so a factor fitted to their scatter would undo the user's distrust (and
// shared with the fixed fixes, it lets the correlated DGPS error take over the white one). The
// zero-velocity updates of the static periods (static_periods.hpp) are a group of their own,
// held at 1 too: their std is the setting zupt_std_mps (and, for the zero angular-rate
// updates that go with them, the rates' own scatter).
enum DgpsGroup {
    kHorizontal = 0,
    kVertical = 1,
    kVelocity = 2,
    kHorizontalNotFixed = 3,
    kVerticalNotFixed = 4,
    kZeroVelocity = 5
};
inline constexpr int kDgpsGroups = 6;
// Factors on the DGPS variances by group (1 = as the fixes' std say).
using DgpsFactors = std::array<double, kDgpsGroups>;

struct NoiseModel {
    NoiseDensities q{}; // IMU noise densities by NoiseGroup
    DgpsFactors r{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

struct NoiseModelStd {
    std::array<double, kNoiseGroups> q{};
    std::array<double, kDgpsGroups> r{};
    std::array<int64_t, kDgpsGroups> r_count{}; // DGPS components per group (0: group not observed)
};

} // namespace geotraj::adjust
