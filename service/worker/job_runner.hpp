// Runs one queued job: claims it, reads the mission's samples, runs the adjustment with the
// service settings, the mission's settings and the job's overrides (in that order), stores
// the solution with its trajectory, residuals and sensor errors in one transaction and
// publishes the trajectory chunks and then the solution_t. A job the engine cannot run
// (adjust::AdjustError, a bad setting) is stored failed with its reason and published as a
// failed solution_t.
#pragma once

#include "service/worker/worker_config.hpp"

#include <geotraj/solution_t.hpp>
#include <geotraj/trajectory_t.hpp>

#include <cstdint>
#include <functional>
#include <optional>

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
    int64_t solution_id = 0;
    bool ok = false;
};

class JobRunner {
public:
    JobRunner(storage::Database &db, WorkerConfig config, Publisher publisher);

    // Runs the oldest queued job; nullopt when none is queued.
    std::optional<JobOutcome> run_next();

private:
    storage::Database &db_;
    WorkerConfig config_;
    Publisher publisher_;
};

} // namespace geotraj::worker
