// Runs one queued job: claims it, reads the mission's samples, runs the adjustment with the
// service settings, the mission's settings and the job's overrides (in that order), stores
// the trajectory as the engine produces it, in batches under a draft solution (TrajectoryDraft),
// then completes the solution with its summary, residuals and sensor errors and marks the job
// done in one transaction, and publishes the trajectory chunks (read back from the file) and
// then the solution_t. A job the engine cannot run
// (adjust::AdjustError, a bad setting) is stored failed with its reason and published as a
// failed solution_t.
//
// A stop request (the service shutting down) cancels the adjustment between two arcs of a
// pass; the job is then given back to the queue (queued, nothing kept) and runs again on
// the next start. An unexpected error after the claim (storage::Error from SQLite, ...) ends
// the job failed with the reason instead of leaving it running; should even that write fail,
// the job stays running and the next start queues it again (JobQueue::requeue_running).
#pragma once

#include "service/worker/worker_config.hpp"
#include "storage/job.hpp"

#include <geotraj/solution_t.hpp>
#include <geotraj/trajectory_t.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace geotraj::storage {
class Database;
}

namespace geotraj::worker {

// Where the runner publishes (an lcm::LCM in the service, a recorder of messages in tests).
struct Publisher {
    std::function<void(const geotraj::trajectory_t &)> trajectory;
    std::function<void(const geotraj::solution_t &)> solution;
};

struct JobOutcome {
    int64_t job_id = 0;
    int64_t solution_id = 0; // 0 when none was stored
    bool ok = false;
    bool cancelled = false; // stopped by the stop request; the job is queued again
};

// Whether the worker is asked to stop; polled from the adjustment's threads.
using StopRequested = std::function<bool()>;

class JobRunner {
public:
    JobRunner(storage::Database &db, WorkerConfig config, Publisher publisher, StopRequested stop_requested = {});

    // Runs the oldest queued job; nullopt when none is queued.
    std::optional<JobOutcome> run_next();

private:
    JobOutcome run(const storage::JobRow &job);
    JobOutcome fail(const storage::JobRow &job, int64_t mission_id, const std::string &mission_name,
                    const std::string &reason, double seconds);
    void publish_trajectory(const std::string &mission, int64_t solution_id, int per_chunk, int chunks);

    storage::Database &db_;
    WorkerConfig config_;
    Publisher publisher_;
    StopRequested stop_requested_;
};

} // namespace geotraj::worker
