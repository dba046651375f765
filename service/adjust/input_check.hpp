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
// The same, the input's IMU samples moved into the prepared input (prepared where they are
// unless a gap is bridged): the caller's input is left without them.
PreparedInput prepare_input(AdjustInput &&input, const AdjustConfig &config);

// The figures of the summary: gaps, clock and DGPS counts.
InputFigures input_figures(const PreparedInput &input);

// What the preparation did, as sentences for the summary's notes ("" when nothing).
std::string describe_input(const PreparedInput &input);

} // namespace geotraj::adjust
