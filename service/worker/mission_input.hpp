// A mission's recorded samples as the input of the adjustment.
#pragma once

#include "service/adjust/problem.hpp"

#include <cstdint>

namespace geotraj::storage {
class Database;
struct MissionRow;
} // namespace geotraj::storage

namespace geotraj::worker {

adjust::AdjustInput load_mission_input(storage::Database &db, const storage::MissionRow &mission);

} // namespace geotraj::worker
