// A mission's recorded samples as the input of the adjustment.
#pragma once

#include "service/adjust/problem.hpp"

#include <cstdint>

namespace geotraj::storage {
class Database;
}

namespace geotraj::worker {

adjust::AdjustInput load_mission_input(storage::Database &db, int64_t mission_id);

} // namespace geotraj::worker
