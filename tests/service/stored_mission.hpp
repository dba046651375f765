// What the database holds of a mission, by name: for tests that count rows after a recording.
#pragma once

#include "storage/database.hpp"
#include "storage/mission.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace geotraj::service_test {

struct StoredMission {
    storage::MissionState state = storage::MissionState::Recording;
    int64_t imu = 0;
    int64_t dgps = 0;
};

inline std::optional<StoredMission> stored_mission(storage::Database &db, const std::string &name) {
    const auto m = storage::MissionRepo(db).find_by_name(name);
    if (!m) {
        return std::nullopt;
    }
    storage::SampleReader reader(db);
    return StoredMission{m->state, reader.count_imu(m->id), reader.count_dgps(m->id)};
}

} // namespace geotraj::service_test
