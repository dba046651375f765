// The engine's trajectory into a draft solution as it is produced (storage::SolutionRepo's
// draft calls): rows are gathered into batches and each batch is stored in its own short
// transaction, so the worker holds one batch, not the flight, and the recorder commits its
// samples between two batches instead of waiting for the whole trajectory.
#pragma once

#include "storage/solution.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace geotraj::storage {
class Database;
}

namespace geotraj::worker {

class TrajectoryDraft {
public:
    TrajectoryDraft(storage::Database &db, int64_t mission_id, int64_t job_id, std::size_t batch_rows);
    // Discards the draft, a batch of epochs a transaction, unless committed() was called (so it
    // must outlive the caller's Transaction); a failure is logged, never thrown, and the next
    // start of geotrajd discards what is left.
    ~TrajectoryDraft();
    TrajectoryDraft(const TrajectoryDraft &) = delete;
    TrajectoryDraft &operator=(const TrajectoryDraft &) = delete;

    // Rows in increasing utime; a full batch is stored before add returns.
    void add(const storage::TrajectoryEpochRow &row);

    // Stores the last batch and completes the solution with summary, residuals and sensor
    // errors; inside the caller's Transaction (with the job and the mission) when there is
    // one. Returns the solution id; epochs() then says how many epochs it holds.
    int64_t finish(const storage::SolutionRow &summary, std::span<const storage::DgpsResidualRow> residuals,
                   std::span<const storage::SensorErrorRow> sensor_errors);

    // Says that the transaction finish() ran in was committed: the solution stays.
    void committed() { committed_ = true; }

    int64_t epochs() const { return epochs_; }

private:
    void store_batch();

    storage::Database &db_;
    int64_t mission_id_;
    int64_t job_id_;
    std::size_t batch_rows_;
    std::vector<storage::TrajectoryEpochRow> batch_;
    std::optional<int64_t> draft_id_; // begun with the first batch
    bool committed_ = false;
    int64_t epochs_ = 0;
};

} // namespace geotraj::worker
