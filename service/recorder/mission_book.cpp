#include "service/recorder/mission_book.hpp"

#include "storage/database.hpp"
#include "storage/sample_reader.hpp"

#include <spdlog/spdlog.h>

namespace geotraj::recorder {

namespace {
// Stored samples a resumed series starts from: enough steps for the nominal interval.
constexpr size_t kResumeTail = IntervalEstimate::kSteps + 2;
} // namespace

MissionBook::MissionBook(storage::Database &db) : db_(db), missions_(db), jobs_(db) {}

size_t MissionBook::resume(SteadyTime now) {
    storage::SampleReader reader(db_);
    size_t n = 0;
    for (const storage::MissionRow &row : missions_.recording()) {
        OpenMission m;
        m.id = row.id;
        m.name = row.name;
        m.source = row.source;
        m.last_activity = now;
        m.imu.anchor(row.opened_utime, now);
        m.dgps.anchor(row.opened_utime, now);
        m.imu.resume(reader.last_imu(row.id, kResumeTail), now);
        m.dgps.resume(reader.last_dgps(row.id, kResumeTail), now);
        spdlog::info("resuming mission '{}' of source '{}' (id {})", m.name, m.source, m.id);
        by_source_[row.source] = std::move(m);
        ++n;
    }
    return n;
}

OpenMission *MissionBook::find(const std::string &source) {
    auto it = by_source_.find(source);
    return it == by_source_.end() ? nullptr : &it->second;
}

OpenMission &MissionBook::open(const std::string &name, const std::string &source, int64_t utime,
                               const storage::Settings &settings, SteadyTime now) {
    const storage::MissionRow row = missions_.create(name, source, utime, settings);
    OpenMission m;
    m.id = row.id;
    m.name = row.name;
    m.source = row.source;
    m.last_activity = now;
    m.imu.anchor(utime, now);
    m.dgps.anchor(utime, now);
    spdlog::info("mission '{}' of source '{}' opened (id {})", m.name, m.source, m.id);
    return by_source_[source] = std::move(m);
}

std::optional<storage::JobRow> MissionBook::close(const std::string &source, storage::MissionState state,
                                                  std::optional<int64_t> closed_utime) {
    auto it = by_source_.find(source);
    if (it == by_source_.end()) {
        return std::nullopt;
    }
    const OpenMission m = std::move(it->second);
    by_source_.erase(it);
    const int64_t when = closed_utime ? *closed_utime : missions_.last_activity_utime(m.id).value_or(0);
    if (!missions_.close(m.id, when, state)) {
        spdlog::warn("mission '{}' was no longer recording", m.name);
        return std::nullopt;
    }
    if (state != storage::MissionState::Closed) {
        spdlog::info("mission '{}' {}", m.name, storage::to_string(state));
        return std::nullopt;
    }
    storage::JobRow job = jobs_.enqueue(m.id);
    spdlog::info("mission '{}' closed, job {} queued", m.name, job.id);
    return job;
}

std::vector<std::string> MissionBook::idle_sources(SteadyTime now, std::chrono::milliseconds idle) const {
    std::vector<std::string> out;
    for (const auto &[source, m] : by_source_) {
        if (now - m.last_activity >= idle) {
            out.push_back(source);
        }
    }
    return out;
}

std::vector<OpenMissionInfo> MissionBook::list() const {
    std::vector<OpenMissionInfo> out;
    for (const auto &[source, m] : by_source_) {
        out.push_back({m.name, source});
    }
    return out;
}

std::vector<OpenMission *> MissionBook::open_missions() {
    std::vector<OpenMission *> out;
    for (auto &entry : by_source_) {
        out.push_back(&entry.second);
    }
    return out;
}

} // namespace geotraj::recorder
