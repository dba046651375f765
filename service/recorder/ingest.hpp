// The writer thread's work: validates each decoded message, routes samples to their
// source's open mission, checks each series' time and sequence (SeriesCheck), batches the
// samples into the database (SampleWriter), acts on mission_t and closes idle missions.
// Counts every rejection by kind and reason.
#pragma once

#include "service/recorder/inbound_message.hpp"
#include "service/recorder/mission_book.hpp"
#include "service/recorder/rate_limited_log.hpp"
#include "service/recorder/recorder_config.hpp"
#include "service/recorder/recorder_stats.hpp"
#include "service/recorder/series_check.hpp"
#include "storage/sample_reader.hpp"
#include "storage/sample_writer.hpp"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace geotraj::storage {
class Database;
}

namespace geotraj::recorder {

class Ingest {
public:
    Ingest(storage::Database &db, const RecorderConfig &config, RecorderCounters &counters);

    size_t resume(SteadyTime now) { return book_.resume(now); }

    // Never throws: a message that cannot be handled is logged and dropped.
    void process(const InboundMessage &message);

    // Commits when the flush interval has passed; closes missions idle for auto_close_after.
    void tick(SteadyTime now);

    // Commits everything buffered (a failed commit is logged; the rows stay buffered).
    void flush();

    // The end of this run: the samples the series hold are decided (SeriesCheck::finish) and
    // everything is committed; the missions stay recording for the next run.
    void stop();

    std::vector<OpenMissionInfo> open_missions() const { return book_.list(); }

private:
    void on_imu(const geotraj::imu_t &msg, SteadyTime received);
    void on_dgps(const geotraj::dgps_t &msg, SteadyTime received);
    void on_mission(const geotraj::mission_t &msg, SteadyTime received);
    void close(const std::string &source, storage::MissionState state, std::optional<int64_t> utime);
    // The series check of one sample and what follows from it.
    template <class Row>
    void take(Kind kind, OpenMission &mission, SeriesCheck<Row> &series, const Row &row, SteadyTime received);
    template <class Row> void apply(Kind kind, OpenMission &mission, const SeriesOutcome<Row> &outcome);
    // A sample earlier than its series' reference, against what is stored at its time.
    template <class Row> Reason earlier(const Row &row);
    void finish(OpenMission &mission);
    void reject(Kind kind, Reason reason, const std::string &detail);
    void store_missing_counts();

    const RecorderConfig &config_;
    RecorderCounters &counters_;
    storage::SampleWriter writer_;
    storage::SampleReader reader_;
    MissionBook book_;
    RateLimitedLog log_;
    SteadyTime last_flush_{};
    // Samples missing by sequence number per mission id (IMU, DGPS), not yet in the database.
    std::map<int64_t, std::array<int64_t, 2>> missing_pending_;
};

} // namespace geotraj::recorder
