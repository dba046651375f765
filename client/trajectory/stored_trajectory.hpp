// A stored trajectory epoch (storage, radians, arrays) as the engine's value type, so the
// client's writers and comparisons serve `geotraj adjust` and stored solutions alike.
#pragma once

#include "service/adjust/result.hpp"
#include "storage/solution.hpp"

#include <vector>

namespace geotraj::client {

adjust::TrajectoryEpoch to_trajectory_epoch(const storage::TrajectoryEpochRow &row);

std::vector<adjust::TrajectoryEpoch> to_trajectory(const std::vector<storage::TrajectoryEpochRow> &rows);

} // namespace geotraj::client
