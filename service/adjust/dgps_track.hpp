// The DGPS fixes as a track of the antenna: its position and velocity at any time between
// fixes (the alignment and the static-period detection read the motion from it).
#pragma once

#include "service/nav/dgps_fix.hpp"
#include "service/nav/earth.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>

namespace geotraj::adjust {

// Index of the last fix at or before t (0 if t precedes all). dgps must not be empty.
std::size_t fix_before(std::span<const nav::DgpsFix> dgps, int64_t t);

// Antenna position at t, linear between the bracketing fixes (clamped at the ends).
nav::Geodetic dgps_position(std::span<const nav::DgpsFix> dgps, int64_t t);

// Antenna velocity at t, NED, m/s: the DGPS velocity where given, else the central difference
// of the positions one fix either side (first-order one-sided at the ends).
Eigen::Vector3d dgps_velocity(std::span<const nav::DgpsFix> dgps, int64_t t);

} // namespace geotraj::adjust
