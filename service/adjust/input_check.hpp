// Checks the input of an adjustment and bridges short IMU gaps. Every failure is an
// AdjustError that says what is wrong and at which time.
#pragma once

#include "service/adjust/adjust_config.hpp"
#include "service/adjust/problem.hpp"
#include "service/adjust/result.hpp"

#include <string>
#include <vector>

namespace geotraj::adjust {

PreparedInput prepare_input(const AdjustInput &input, const AdjustConfig &config);

// The figures of the summary: gaps, clock and DGPS counts.
InputFigures input_figures(const PreparedInput &input);

// What the preparation did, as sentences for the summary's notes ("" when nothing).
std::string describe_input(const PreparedInput &input);

} // namespace geotraj::adjust
