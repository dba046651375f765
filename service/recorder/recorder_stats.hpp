// The recorder's counters: atomics written by its two threads, read as a plain snapshot.
// Every message received ends stored, acted on (mission_t) or rejected for exactly one
// reason, counted per kind of message.
#pragma once

#include "service/recorder/inbound_message.hpp"

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace geotraj::recorder {

// Why a message was dropped (see geotraj.status_t for their meaning).
enum class Reason : size_t {
    Undecodable,
    Invalid,
    Duplicate,
    Conflicting,
    OutOfOrder,
    ImplausibleTime,
    NoMission,
    QueueFull,
    SourceNotAllowed,
    ControlNotAllowed,
};
inline constexpr size_t kReasons = 10;

// The reason as the log says it ("implausible time").
const char *to_string(Reason reason);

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
    // By reason, all kinds of message together.
    int64_t rejected_undecodable = 0;
    int64_t rejected_invalid = 0;
    int64_t rejected_duplicate = 0;
    int64_t rejected_conflicting = 0;
    int64_t rejected_out_of_order = 0;
    int64_t rejected_implausible_time = 0;
    int64_t rejected_no_mission = 0;
    int64_t rejected_queue_full = 0;
    int64_t rejected_source_not_allowed = 0;
    int64_t rejected_control_not_allowed = 0;
    // By kind, all reasons together: once the recorder has stopped, imu_received equals
    // imu_stored + imu_rejected (and so for DGPS).
    int64_t imu_rejected = 0;
    int64_t dgps_rejected = 0;
    int64_t mission_rejected = 0;
    int64_t missing_by_seq = 0;
    int64_t imu_time_gaps = 0;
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
    std::atomic<int64_t> missing_by_seq{0};
    std::atomic<int64_t> imu_time_gaps{0};
    std::atomic<int64_t> missions_opened{0};
    std::atomic<int64_t> missions_closed{0};
    std::atomic<int64_t> missions_aborted{0};
    std::atomic<int64_t> jobs_queued{0};

    void reject(Kind kind, Reason reason, int64_t n = 1) {
        rejected_[static_cast<size_t>(kind)][static_cast<size_t>(reason)] += n;
    }

    // The counters (open missions and queue depth are filled in by the Recorder).
    RecorderStats snapshot() const;

private:
    std::array<std::array<std::atomic<int64_t>, kReasons>, kKinds> rejected_{};
};

} // namespace geotraj::recorder
