// A stored solution as the geotraj.solution_t summary.
#pragma once

#include "storage/solution.hpp"

#include <geotraj/solution_t.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace geotraj::worker {

geotraj::solution_t solution_message(const std::string &mission, int64_t solution_id, const storage::SolutionRow &row,
                                     const std::vector<storage::SensorErrorRow> &errors, int32_t chunk_count,
                                     int64_t utime);

} // namespace geotraj::worker
