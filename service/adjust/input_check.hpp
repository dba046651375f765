// Checks the input of an adjustment and bridges short IMU gaps. Every failure is an
// AdjustError that says what is wrong and at which time.
#pragma once

#include "service/adjust/adjust_config.hpp"
#include "service/adjust/problem.hpp"

namespace geotraj::adjust {

PreparedInput prepare_input(const AdjustInput &input, const AdjustConfig &config);

} // namespace geotraj::adjust
