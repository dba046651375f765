// The recorder's counters: atomics written by its two threads, read as a plain snapshot.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace geotraj::recorder {

struct OpenMissionInfo {
    std::string mission;
    std::string source;
};

// Counts since the recorder started (see geotraj.status_t for their meaning).
struct RecorderStats {
    int64_t imu_received = 0; // packets on the IMU channel, decodable or not
    int64_t dgps_received = 0;
    int64_t mission_received = 0;
    int64_t imu_stored = 0; // committed to the database
    int64_t dgps_stored = 0;
    int64_t rejected_undecodable = 0;
    int64_t rejected_invalid = 0;
    int64_t rejected_duplicate = 0;
    int64_t rejected_out_of_order = 0;
    int64_t rejected_no_mission = 0;
    int64_t rejected_queue_full = 0;
    int64_t missing_by_seq = 0;
    int64_t missions_opened = 0;
    int64_t missions_closed = 0; // closed by CLOSE or by the idle timeout (job queued)
    int64_t missions_aborted = 0;
    int64_t jobs_queued = 0; // jobs this recorder queued (closes and reprocess requests)
    int64_t queue_depth = 0;
    std::vector<OpenMissionInfo> open;
};

class RecorderCounters {
public:
    std::atomic<int64_t> imu_received{0};
    std::atomic<int64_t> dgps_received{0};
    std::atomic<int64_t> mission_received{0};
    std::atomic<int64_t> imu_stored{0};
    std::atomic<int64_t> dgps_stored{0};
    std::atomic<int64_t> rejected_undecodable{0};
    std::atomic<int64_t> rejected_invalid{0};
    std::atomic<int64_t> rejected_duplicate{0};
    std::atomic<int64_t> rejected_out_of_order{0};
    std::atomic<int64_t> rejected_no_mission{0};
    std::atomic<int64_t> rejected_queue_full{0};
    std::atomic<int64_t> missing_by_seq{0};
    std::atomic<int64_t> missions_opened{0};
    std::atomic<int64_t> missions_closed{0};
    std::atomic<int64_t> missions_aborted{0};
    std::atomic<int64_t> jobs_queued{0};

    // The counters (open missions and queue depth are filled in by the Recorder).
    RecorderStats snapshot() const {
        RecorderStats s;
        s.imu_received = imu_received.load();
        s.dgps_received = dgps_received.load();
        s.mission_received = mission_received.load();
        s.imu_stored = imu_stored.load();
        s.dgps_stored = dgps_stored.load();
        s.rejected_undecodable = rejected_undecodable.load();
        s.rejected_invalid = rejected_invalid.load();
        s.rejected_duplicate = rejected_duplicate.load();
        s.rejected_out_of_order = rejected_out_of_order.load();
        s.rejected_no_mission = rejected_no_mission.load();
        s.rejected_queue_full = rejected_queue_full.load();
        s.missing_by_seq = missing_by_seq.load();
        s.missions_opened = missions_opened.load();
        s.missions_closed = missions_closed.load();
        s.missions_aborted = missions_aborted.load();
        s.jobs_queued = jobs_queued.load();
        return s;
    }
};

} // namespace geotraj::recorder
