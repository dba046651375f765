#include "service/worker/job_runner.hpp"

#include "service/adjust/adjust_config.hpp"
#include "service/adjust/adjust_error.hpp"
#include "service/adjust/adjustment.hpp"
#include "service/worker/mission_input.hpp"
#include "service/worker/solution_message.hpp"
#include "service/worker/solution_rows.hpp"
#include "service/worker/trajectory_chunks.hpp"
#include "service/worker/trajectory_draft.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "storage/transaction.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace geotraj::worker {
namespace {

adjust::AdjustConfig job_settings(const WorkerConfig &config, const storage::Settings &mission,
                                  const storage::Settings &overrides) {
    adjust::AdjustConfig c;
    for (const auto *settings : {&config.engine, &mission, &overrides}) {
        adjust::apply_settings(c, *settings);
    }
    adjust::validate(c);
    return c;
}

} // namespace

JobRunner::JobRunner(storage::Database &db, WorkerConfig config, Publisher publisher, StopRequested stop_requested)
    : db_(db), config_(std::move(config)), publisher_(std::move(publisher)),
      stop_requested_(std::move(stop_requested)) {}

std::optional<JobOutcome> JobRunner::run_next() {
    const std::optional<storage::JobRow> job = storage::JobQueue(db_).claim_next();
    if (!job) {
        return std::nullopt;
    }
    try {
        return run(*job);
    } catch (const std::exception &e) {
        // Not the input's fault: SQLite (disk full, I/O error, a lock held too long), memory.
        const std::string reason = std::string("internal error: ") + e.what();
        spdlog::error("job {}: {}", job->id, reason);
        try {
            const auto mission = storage::MissionRepo(db_).find(job->mission_id);
            return fail(*job, job->mission_id, mission ? mission->name : std::string(), reason, 0.0);
        } catch (const std::exception &e2) {
            spdlog::error("job {}: could not be marked failed ({}); it stays running and is queued again on the next "
                          "start",
                          job->id, e2.what());
            throw;
        }
    }
}

JobOutcome JobRunner::fail(const storage::JobRow &job, int64_t mission_id, const std::string &mission_name,
                           const std::string &reason, double seconds) {
    JobOutcome outcome;
    outcome.job_id = job.id;
    const storage::SolutionRow row = failed_row(mission_id, job.id, reason, seconds);
    storage::Transaction tx(db_);
    outcome.solution_id = storage::SolutionRepo(db_).store(row, std::vector<storage::TrajectoryEpochRow>{}, {}, {});
    storage::JobQueue(db_).mark_failed(job.id, reason, outcome.solution_id);
    storage::MissionRepo(db_).set_state(mission_id, storage::MissionState::Failed);
    tx.commit();
    spdlog::warn("job {}: mission '{}' failed: {}", job.id, mission_name, reason);
    if (publisher_.solution) {
        publisher_.solution(solution_message(mission_name, outcome.solution_id, row, {}, 0, db_.now_utime()));
    }
    return outcome;
}

JobOutcome JobRunner::run(const storage::JobRow &job) {
    storage::JobQueue jobs(db_);
    storage::MissionRepo missions(db_);
    const storage::MissionRow mission = missions.get(job.mission_id);
    // Before anything is stored: a channel name too long for a datagram fails the job, not its publication.
    const int per_chunk = epochs_per_chunk(mission.name, config_.trajectory_channel, config_.max_datagram_bytes);
    spdlog::info("job {}: processing mission '{}' (attempt {})", job.id, mission.name, job.attempts);
    missions.set_state(mission.id, storage::MissionState::Processing);
    const auto started = std::chrono::steady_clock::now();
    auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };

    JobOutcome outcome;
    outcome.job_id = job.id;
    std::string failure;
    adjust::AdjustResult result;
    // The trajectory stored as the engine's output pass makes it, batch by batch. Declared
    // before every Transaction below: what is not committed in the end is discarded after it.
    TrajectoryDraft draft(db_, mission.id, job.id, config_.store_batch_epochs);
    try {
        const adjust::AdjustConfig settings = job_settings(config_, missions.settings(mission.id), job.settings);
        result = adjust::run_adjustment(
            load_mission_input(db_, mission), settings,
            [&](const std::string &line) { spdlog::debug("job {}: {}", job.id, line); }, stop_requested_,
            [&](const adjust::TrajectoryEpoch &e) { draft.add(epoch_row(e)); });
    } catch (const adjust::Cancelled &) {
        // Nothing of the job was stored: give it back as it was before the claim.
        storage::Transaction tx(db_);
        jobs.release(job.id);
        missions.set_state(mission.id, storage::MissionState::Closed);
        tx.commit();
        spdlog::info("job {}: mission '{}' cancelled after {:.1f} s by the stop request; queued again", job.id,
                     mission.name, seconds());
        outcome.cancelled = true;
        return outcome;
    } catch (const adjust::AdjustError &e) {
        failure = e.what();
    } catch (const std::invalid_argument &e) {
        failure = std::string("bad setting: ") + e.what();
    }

    if (!failure.empty()) {
        return fail(job, mission.id, mission.name, failure, seconds());
    }
    const std::vector<storage::SensorErrorRow> errors = sensor_error_rows(result);
    storage::SolutionRow row = summary_row(result, mission.id, job.id);
    row.processing_time_s = seconds();
    if (mission.imu_missing_by_seq > 0 || mission.dgps_missing_by_seq > 0) {
        row.message += "the recording lost " + std::to_string(mission.imu_missing_by_seq) + " IMU samples and " +
                       std::to_string(mission.dgps_missing_by_seq) + " DGPS fixes (sequence gaps). ";
    }
    {
        storage::Transaction tx(db_);
        outcome.solution_id = draft.finish(row, residual_rows(result), errors);
        jobs.mark_done(job.id, outcome.solution_id);
        missions.set_state(mission.id, storage::MissionState::Processed);
        tx.commit();
        draft.committed();
    }
    row.trajectory_epochs = draft.epochs();
    outcome.ok = true;
    spdlog::info("job {}: mission '{}' solved: {} epochs, sigma0 {:.3f}, {} iterations, {:.1f} s", job.id, mission.name,
                 row.trajectory_epochs, row.sigma0, row.iterations, row.processing_time_s);

    const int chunks = chunk_count(row.trajectory_epochs, per_chunk);
    if (publisher_.trajectory) {
        try {
            publish_trajectory(mission.name, outcome.solution_id, per_chunk, chunks);
        } catch (const std::exception &e) {
            // The solution is stored and the job done: a failed read back loses chunks, not the job.
            spdlog::error("job {}: publishing the trajectory of solution {} stopped: {}", job.id, outcome.solution_id,
                          e.what());
        }
    }
    if (publisher_.solution) {
        publisher_.solution(solution_message(mission.name, outcome.solution_id, row, errors, chunks, db_.now_utime()));
    }
    return outcome;
}

// Each chunk read back from the stored solution just before it is sent, by its own short query
// (no read snapshot held across the pauses between chunks).
void JobRunner::publish_trajectory(const std::string &mission, int64_t solution_id, int per_chunk, int chunks) {
    storage::SolutionRepo solutions(db_);
    std::vector<storage::TrajectoryEpochRow> rows;
    rows.reserve(static_cast<std::size_t>(per_chunk));
    storage::TimeRange rest = storage::TimeRange::all();
    for (int i = 0; i < chunks; ++i) {
        rows.clear();
        storage::EpochCursor cursor = solutions.epochs_cursor(solution_id, rest);
        storage::TrajectoryEpochRow e;
        while (rows.size() < static_cast<std::size_t>(per_chunk) && cursor.next(e)) {
            rows.push_back(e);
        }
        cursor.close();
        if (rows.empty()) {
            break; // the solution was deleted meanwhile: nothing left to publish
        }
        rest.from_utime = rows.back().utime + 1;
        publisher_.trajectory(trajectory_chunk(mission, solution_id, rows, i, chunks));
        std::this_thread::sleep_for(config_.chunk_interval);
    }
}

} // namespace geotraj::worker
