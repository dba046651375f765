// What the recorder listens to and how it buffers, flushes and closes idle missions.
#pragma once

#include <geotraj/channels.hpp>

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace geotraj::recorder {

struct RecorderConfig {
    std::string imu_channel = channels::kImu;
    std::string dgps_channel = channels::kDgps;
    std::string mission_channel = channels::kMission;

    // The service's own queue between the LCM thread and the database writer, messages.
    size_t queue_capacity = 200'000;
    // LCM's per-subscription queue (1.3.1 default: 30, silently dropping when full).
    int lcm_queue_capacity = 100'000;
    // The writer commits what it has buffered at least this often.
    std::chrono::milliseconds flush_interval{100};
    // A recording mission with no message for this long (wall time) closes by itself.
    std::chrono::milliseconds auto_close_after{30'000};
    // Per rejection reason, at most one log line per this interval (the rest are summed up).
    std::chrono::milliseconds log_interval{1'000};

    // Who may speak (service/recorder/source_filter.hpp); empty: every name.
    // The platforms whose samples (imu_t, dgps_t source) and missions are recorded.
    std::vector<std::string> sources;
    // The names that may send mission_t (its source: the platform for OPEN, CLOSE and ABORT, the
    // requester for REPROCESS).
    std::vector<std::string> control_sources;
};

} // namespace geotraj::recorder
