// What the adjustment found in its input and did with it (IMU gaps bridged or breaking the
// data, the IMU clock against its time stamps, the DGPS fixes by type and those not used), as
// `geotraj adjust`, `geotraj show` and `geotraj report` print it, from the engine's summary or
// from a stored solution.
#pragma once

#include "service/adjust/result.hpp"
#include "storage/solution.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace geotraj::client {

adjust::InputFigures input_figures(const storage::SolutionInputRow &row);

// Short lines, "IMU gaps: ..." and "DGPS fixes used: ...", without a line end.
std::vector<std::string> input_figure_lines(const adjust::InputFigures &f);

// {"imu_gaps": {...}, "imu_clock": {...}, "dgps_fixes": {...}}
nlohmann::ordered_json input_figures_json(const adjust::InputFigures &f);

} // namespace geotraj::client
