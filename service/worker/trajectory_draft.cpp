#include "service/worker/trajectory_draft.hpp"

#include "storage/solution_repo.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <stdexcept>

namespace geotraj::worker {

TrajectoryDraft::TrajectoryDraft(storage::Database &db, int64_t mission_id, int64_t job_id, std::size_t batch_rows)
    : db_(db), mission_id_(mission_id), job_id_(job_id), batch_rows_(batch_rows) {
    if (batch_rows_ == 0) {
        throw std::invalid_argument("a trajectory batch must hold at least one epoch");
    }
    batch_.reserve(batch_rows_);
}

TrajectoryDraft::~TrajectoryDraft() {
    if (!draft_id_ || committed_) {
        return;
    }
    try {
        storage::SolutionRepo(db_).discard_draft(*draft_id_, batch_rows_);
    } catch (const std::exception &e) {
        spdlog::error("job {}: the unfinished solution {} could not be discarded ({}); the next start discards it",
                      job_id_, *draft_id_, e.what());
    }
}

void TrajectoryDraft::store_batch() {
    storage::SolutionRepo solutions(db_);
    if (!draft_id_) {
        draft_id_ = solutions.begin_draft(mission_id_, job_id_);
    }
    solutions.append_epochs(*draft_id_, batch_);
    batch_.clear();
}

void TrajectoryDraft::add(const storage::TrajectoryEpochRow &row) {
    batch_.push_back(row);
    if (batch_.size() == batch_rows_) {
        store_batch();
    }
}

int64_t TrajectoryDraft::finish(const storage::SolutionRow &summary,
                                std::span<const storage::DgpsResidualRow> residuals,
                                std::span<const storage::SensorErrorRow> sensor_errors) {
    store_batch(); // the last, partly filled batch (or an empty one: the draft exists either way)
    epochs_ = storage::SolutionRepo(db_).finish_draft(*draft_id_, summary, residuals, sensor_errors);
    return *draft_id_;
}

} // namespace geotraj::worker
