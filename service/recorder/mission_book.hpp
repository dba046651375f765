// The missions being recorded, one per source, as the writer thread sees them: which
// mission a source's samples go to, the time/sequence checks of its series, and when it
// last received something. Opening and closing go through MissionRepo; a close queues a job.
#pragma once

#include "service/recorder/inbound_message.hpp"
#include "service/recorder/recorder_stats.hpp"
#include "service/recorder/series_check.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission.hpp"
#include "storage/mission_repo.hpp"
#include "storage/samples.hpp"
#include "storage/settings.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace geotraj::storage {
class Database;
}

namespace geotraj::recorder {

struct OpenMission {
    int64_t id = 0;
    std::string name;
    std::string source;
    SteadyTime last_activity{};
    SeriesCheck<storage::ImuRow> imu;
    SeriesCheck<storage::DgpsRow> dgps;
};

class MissionBook {
public:
    explicit MissionBook(storage::Database &db);

    // Takes over the missions left recording in the database, their series continuing after
    // the last stored samples (SeriesCheck::resume). Returns how many.
    size_t resume(SteadyTime now);

    OpenMission *find(const std::string &source);

    // Creates the mission (throws storage::Error when the name exists or the source records);
    // `utime` (the OPEN's) is the reference of its first samples.
    OpenMission &open(const std::string &name, const std::string &source, int64_t utime,
                      const storage::Settings &settings, SteadyTime now);

    // Ends the source's recording as `state` (Closed: a job is queued and returned; Aborted:
    // none). closed_utime defaults to the mission's last activity in the database.
    std::optional<storage::JobRow> close(const std::string &source, storage::MissionState state,
                                         std::optional<int64_t> closed_utime);

    // Sources whose mission received nothing for `idle` or longer.
    std::vector<std::string> idle_sources(SteadyTime now, std::chrono::milliseconds idle) const;

    std::vector<OpenMissionInfo> list() const;
    std::vector<OpenMission *> open_missions();

    storage::MissionRepo &repo() { return missions_; }
    storage::JobQueue &jobs() { return jobs_; }

private:
    storage::Database &db_;
    storage::MissionRepo missions_;
    storage::JobQueue jobs_;
    std::map<std::string, OpenMission> by_source_;
};

} // namespace geotraj::recorder
