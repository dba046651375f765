#include "service/recorder/status_message.hpp"

namespace geotraj::recorder {

geotraj::status_t to_status(const RecorderStats &stats, const storage::JobCounts &jobs, double uptime_s,
                            int64_t utime) {
    geotraj::status_t s;
    s.utime = utime;
    s.uptime_s = uptime_s;
    s.num_open = static_cast<int32_t>(stats.open.size());
    for (const OpenMissionInfo &m : stats.open) {
        s.open_missions.push_back(m.mission);
        s.open_sources.push_back(m.source);
    }
    s.imu_received = stats.imu_received;
    s.dgps_received = stats.dgps_received;
    s.imu_stored = stats.imu_stored;
    s.dgps_stored = stats.dgps_stored;
    s.rejected_undecodable = stats.rejected_undecodable;
    s.rejected_invalid = stats.rejected_invalid;
    s.rejected_duplicate = stats.rejected_duplicate;
    s.rejected_out_of_order = stats.rejected_out_of_order;
    s.rejected_no_mission = stats.rejected_no_mission;
    s.rejected_queue_full = stats.rejected_queue_full;
    s.rejected_conflicting = stats.rejected_conflicting;
    s.rejected_implausible_time = stats.rejected_implausible_time;
    s.rejected_source_not_allowed = stats.rejected_source_not_allowed;
    s.rejected_control_not_allowed = stats.rejected_control_not_allowed;
    s.missing_by_seq = stats.missing_by_seq;
    s.imu_time_gaps = stats.imu_time_gaps;
    s.queue_depth = static_cast<int32_t>(stats.queue_depth);
    s.jobs_queued = static_cast<int32_t>(jobs.queued);
    s.jobs_running = static_cast<int32_t>(jobs.running);
    s.jobs_done = jobs.done;
    s.jobs_failed = jobs.failed;
    return s;
}

} // namespace geotraj::recorder
