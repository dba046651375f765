#include "service/recorder/ingest.hpp"

#include "service/recorder/plausibility.hpp"
#include "service/recorder/sample_conversion.hpp"
#include "service/recorder/series_sample.hpp"
#include "storage/error.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

namespace geotraj::recorder {
namespace {

template <class... F> struct Overload : F... { using F::operator()...; };

const char *sample_name(Kind kind) { return kind == Kind::Imu ? "IMU sample" : "DGPS fix"; }

std::string describe(Kind kind, const std::string &source, int64_t utime, int64_t seq) {
    return std::string(sample_name(kind)) + " of '" + source + "' at utime " + std::to_string(utime) + " seq " +
           std::to_string(seq);
}

std::string seconds(int64_t us) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.6g s", static_cast<double>(us) * 1e-6);
    return buf;
}

std::optional<storage::ImuRow> stored_at(storage::SampleReader &reader, const storage::ImuRow &row) {
    return reader.imu_at(row.mission_id, row.utime);
}
std::optional<storage::DgpsRow> stored_at(storage::SampleReader &reader, const storage::DgpsRow &row) {
    return reader.dgps_at(row.mission_id, row.utime);
}
bool remove(storage::SampleWriter &writer, const storage::ImuRow &row) {
    return writer.remove_imu(row.mission_id, row.utime);
}
bool remove(storage::SampleWriter &writer, const storage::DgpsRow &row) {
    return writer.remove_dgps(row.mission_id, row.utime);
}

} // namespace

Ingest::Ingest(storage::Database &db, const RecorderConfig &config, RecorderCounters &counters)
    : config_(config), counters_(counters), writer_(db), reader_(db), book_(db), log_(config.log_interval),
      last_flush_(std::chrono::steady_clock::now()) {}

void Ingest::process(const InboundMessage &message) {
    const SteadyTime received = message.received;
    try {
        std::visit(Overload{[&](const geotraj::imu_t &m) { on_imu(m, received); },
                            [&](const geotraj::dgps_t &m) { on_dgps(m, received); },
                            [&](const geotraj::mission_t &m) { on_mission(m, received); }},
                   message.message);
    } catch (const std::exception &e) {
        spdlog::error("message not handled: {}", e.what());
    }
}

void Ingest::reject(Kind kind, Reason reason, const std::string &detail) {
    counters_.reject(kind, reason);
    log_.warn(to_string(reason), detail);
}

template <class Row> Reason Ingest::earlier(const Row &row) {
    std::optional<Row> stored = stored_at(reader_, row);
    if (!stored && writer_.buffered() > 0) { // it may be among the rows not yet committed
        flush();
        stored = stored_at(reader_, row);
    }
    if (!stored) {
        return Reason::OutOfOrder;
    }
    return same_measurement(row, *stored) ? Reason::Duplicate : Reason::Conflicting;
}

template <class Row>
void Ingest::take(Kind kind, OpenMission &mission, SeriesCheck<Row> &series, const Row &row, SteadyTime received) {
    const SeriesOutcome<Row> outcome = series.check(row, received);
    const auto what = [&] { return describe(kind, mission.source, row.utime, row.seq); };
    switch (outcome.verdict) {
    case Verdict::Duplicate:
        reject(kind, Reason::Duplicate, what() + ": the same as the one received before");
        return;
    case Verdict::Conflicting:
        reject(kind, Reason::Conflicting, what() + ": the same time as the one received before, other values");
        return;
    case Verdict::Earlier: {
        const Reason reason = earlier(row);
        if (reason == Reason::Duplicate) {
            reject(kind, reason, what() + ": already stored");
        } else if (reason == Reason::Conflicting) {
            reject(kind, reason, what() + ": another sample with other values is stored at its time");
        } else {
            reject(kind, reason,
                   what() + ": earlier than the latest, at utime " + std::to_string(series.reference()->utime));
        }
        return;
    }
    case Verdict::Accepted:
    case Verdict::Held:
        break;
    }
    mission.last_activity = received;
    apply(kind, mission, outcome);
}

template <class Row> void Ingest::apply(Kind kind, OpenMission &mission, const SeriesOutcome<Row> &outcome) {
    for (const Row &row : outcome.store) {
        writer_.add(row);
    }
    if (outcome.missing_by_seq > 0 && !outcome.store.empty()) {
        counters_.missing_by_seq += outcome.missing_by_seq;
        missing_pending_[mission.id][kind == Kind::Imu ? 0 : 1] += outcome.missing_by_seq;
        const Row &first = outcome.store.front();
        log_.warn("sequence gap", std::to_string(outcome.missing_by_seq) + " missing before " +
                                      describe(kind, mission.source, first.utime, first.seq));
    }
    if (kind == Kind::Imu) {
        for (const int64_t gap_us : outcome.gaps_us) {
            ++counters_.imu_time_gaps;
            log_.warn("IMU time gap", seconds(gap_us) + " without a sample of '" + mission.source + "' (mission '" +
                                          mission.name + "')");
        }
    }
    for (const RejectedSample<Row> &r : outcome.implausible) {
        std::string detail = describe(kind, mission.source, r.row.utime, r.row.seq) + ": " + seconds(r.step_us) +
                             " after the sample before it, and the samples that followed did not continue it";
        if (r.stored && remove(writer_, r.row)) {
            detail += " (stored before the restart: removed from the mission)";
        }
        reject(kind, Reason::ImplausibleTime, detail);
    }
}

void Ingest::finish(OpenMission &mission) {
    apply(Kind::Imu, mission, mission.imu.finish());
    apply(Kind::Dgps, mission, mission.dgps.finish());
}

void Ingest::on_imu(const geotraj::imu_t &msg, SteadyTime received) {
    if (const std::string why = implausible(msg); !why.empty()) {
        reject(Kind::Imu, Reason::Invalid, describe(Kind::Imu, msg.source, msg.utime, msg.seq) + ": " + why);
        return;
    }
    OpenMission *mission = book_.find(msg.source);
    if (mission == nullptr) {
        reject(Kind::Imu, Reason::NoMission, describe(Kind::Imu, msg.source, msg.utime, msg.seq));
        return;
    }
    take(Kind::Imu, *mission, mission->imu, to_row(msg, mission->id), received);
}

void Ingest::on_dgps(const geotraj::dgps_t &msg, SteadyTime received) {
    if (const std::string why = implausible(msg); !why.empty()) {
        reject(Kind::Dgps, Reason::Invalid, describe(Kind::Dgps, msg.source, msg.utime, msg.seq) + ": " + why);
        return;
    }
    OpenMission *mission = book_.find(msg.source);
    if (mission == nullptr) {
        reject(Kind::Dgps, Reason::NoMission, describe(Kind::Dgps, msg.source, msg.utime, msg.seq));
        return;
    }
    take(Kind::Dgps, *mission, mission->dgps, to_row(msg, mission->id), received);
}

void Ingest::close(const std::string &source, storage::MissionState state, std::optional<int64_t> utime) {
    if (OpenMission *mission = book_.find(source)) {
        finish(*mission); // the samples it still holds are decided before the close
    }
    flush(); // the job must see every sample received before the close
    const auto job = book_.close(source, state, utime);
    if (state == storage::MissionState::Aborted) {
        ++counters_.missions_aborted;
    } else {
        ++counters_.missions_closed;
    }
    if (job) {
        ++counters_.jobs_queued;
    }
}

void Ingest::on_mission(const geotraj::mission_t &msg, SteadyTime received) {
    storage::Settings settings;
    const auto n = std::min(
        {static_cast<size_t>(std::max(msg.num_settings, 0)), msg.setting_keys.size(), msg.setting_values.size()});
    for (size_t i = 0; i < n; ++i) {
        settings[msg.setting_keys[i]] = msg.setting_values[i];
    }
    OpenMission *current = book_.find(msg.source);
    switch (msg.action) {
    case geotraj::mission_t::OPEN:
        if (msg.mission.empty() || msg.source.empty()) {
            spdlog::warn("OPEN without mission name or source ignored");
            return;
        }
        if (current != nullptr && current->name == msg.mission) {
            spdlog::info("mission '{}' already recording: repeated OPEN ignored", msg.mission);
            return;
        }
        if (current != nullptr) {
            spdlog::warn("OPEN of '{}' while '{}' of source '{}' records: closing '{}' first", msg.mission,
                         current->name, msg.source, current->name);
            close(msg.source, storage::MissionState::Closed, std::nullopt);
        }
        flush();
        book_.open(msg.mission, msg.source, msg.utime, settings, received);
        ++counters_.missions_opened;
        return;
    case geotraj::mission_t::CLOSE:
    case geotraj::mission_t::ABORT: {
        const bool abort = msg.action == geotraj::mission_t::ABORT;
        if (current == nullptr || (!msg.mission.empty() && current->name != msg.mission)) {
            spdlog::warn("{} of mission '{}' (source '{}') ignored: it is not recording", abort ? "ABORT" : "CLOSE",
                         msg.mission, msg.source);
            return;
        }
        close(msg.source, abort ? storage::MissionState::Aborted : storage::MissionState::Closed, msg.utime);
        return;
    }
    case geotraj::mission_t::REPROCESS: {
        const auto row = book_.repo().find_by_name(msg.mission);
        if (!row || row->state == storage::MissionState::Recording) {
            spdlog::warn("REPROCESS of mission '{}' ignored: {}", msg.mission,
                         row ? "still recording" : "no such mission");
            return;
        }
        const storage::JobRow job = book_.jobs().enqueue(row->id, settings);
        ++counters_.jobs_queued;
        spdlog::info("mission '{}': reprocessing job {} queued", msg.mission, job.id);
        return;
    }
    default:
        spdlog::warn("mission_t with unknown action {} ignored", static_cast<int>(msg.action));
    }
}

void Ingest::flush() {
    try {
        const storage::WriteCounts counts = writer_.flush();
        counters_.imu_stored += counts.imu_inserted;
        counters_.dgps_stored += counts.dgps_inserted;
        // A row whose time is already stored (the series check lets none through but after
        // a restart, where it compares with storage itself): counted as a duplicate.
        counters_.reject(Kind::Imu, Reason::Duplicate, counts.imu_ignored);
        counters_.reject(Kind::Dgps, Reason::Duplicate, counts.dgps_ignored);
    } catch (const storage::Error &e) {
        spdlog::error("commit of {} samples failed (kept for the next attempt): {}", writer_.buffered(), e.what());
        last_flush_ = std::chrono::steady_clock::now();
        return;
    }
    store_missing_counts();
    last_flush_ = std::chrono::steady_clock::now();
}

void Ingest::stop() {
    for (OpenMission *mission : book_.open_missions()) {
        try {
            finish(*mission);
        } catch (const std::exception &e) {
            spdlog::error("deciding the held samples of mission '{}' failed: {}", mission->name, e.what());
        }
    }
    flush();
}

// After the samples that followed the gaps are committed (its own short transaction: a crash
// in between under-counts the gap, it never loses a sample).
void Ingest::store_missing_counts() {
    for (auto it = missing_pending_.begin(); it != missing_pending_.end();) {
        const auto [imu, dgps] = it->second;
        if (imu == 0 && dgps == 0) {
            it = missing_pending_.erase(it);
            continue;
        }
        try {
            book_.repo().add_missing_by_seq(it->first, imu, dgps);
            it = missing_pending_.erase(it);
        } catch (const storage::Error &e) {
            spdlog::error("storing the missing-sample count of mission {} failed (kept for the next attempt): {}",
                          it->first, e.what());
            ++it;
        }
    }
}

void Ingest::tick(SteadyTime now) {
    if (now - last_flush_ >= config_.flush_interval) {
        flush();
    }
    for (const std::string &source : book_.idle_sources(now, config_.auto_close_after)) {
        spdlog::info("source '{}' idle for {} ms: closing its mission", source, config_.auto_close_after.count());
        try {
            close(source, storage::MissionState::Closed, std::nullopt);
        } catch (const std::exception &e) {
            spdlog::error("auto-close of source '{}' failed: {}", source, e.what());
        }
    }
}

} // namespace geotraj::recorder
