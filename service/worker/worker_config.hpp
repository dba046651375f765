// How the worker runs jobs: the service's engine settings and where it publishes.
#pragma once

#include <geotraj/channels.hpp>

#include <chrono>
#include <cstddef>
#include <map>
#include <string>

namespace geotraj::worker {

struct WorkerConfig {
    // Engine settings of the service (adjust::apply_setting keys); a mission's own settings
    // and then the job's overrides are applied on top.
    std::map<std::string, std::string> engine;
    std::string trajectory_channel = channels::kTrajectory;
    std::string solution_channel = channels::kSolution;
    // How often an idle worker looks for a queued job.
    std::chrono::milliseconds poll_interval{200};
    // Largest LCM datagram of a trajectory chunk, bytes, including LCM's header and the
    // channel name (LCM 1.3.1 loses fragmented messages whose fragments are reordered).
    int max_datagram_bytes = 65'000;
    // Pause between two chunks, so that a burst of large datagrams does not overrun the
    // receivers' socket buffers.
    std::chrono::milliseconds chunk_interval{5};
    // Trajectory epochs stored per transaction while the engine writes them: the worker holds
    // one batch, and the recorder waits for the file at most as long as one batch takes to insert.
    std::size_t store_batch_epochs = 4096;
};

} // namespace geotraj::worker
