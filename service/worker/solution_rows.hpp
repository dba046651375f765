// An adjustment's result as storage rows (radians), and a failed job as a solution row.
#pragma once

#include "service/adjust/result.hpp"
#include "storage/solution.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace geotraj::worker {

storage::SolutionRow summary_row(const adjust::AdjustResult &result, int64_t mission_id, int64_t job_id);
storage::SolutionRow failed_row(int64_t mission_id, int64_t job_id, const std::string &reason, double seconds);
storage::TrajectoryEpochRow epoch_row(const adjust::TrajectoryEpoch &epoch);
std::vector<storage::DgpsResidualRow> residual_rows(const adjust::AdjustResult &result);
std::vector<storage::SensorErrorRow> sensor_error_rows(const adjust::AdjustResult &result);

} // namespace geotraj::worker
