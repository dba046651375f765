// Solutions: stored whole in one transaction, or in parts as a draft, read back by parts.
#pragma once

#include "storage/cursor.hpp"
#include "storage/solution.hpp"
#include "storage/time_range.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace geotraj::storage {

class Database;

using EpochCursor = Cursor<TrajectoryEpochRow>;

// Where a solution's trajectory lies within a time range: its first and last epoch and how
// many there are.
struct EpochSpan {
    int64_t first_utime = 0;
    int64_t last_utime = 0;
    int64_t count = 0;

    bool operator==(const EpochSpan &) const = default;
};

// Produces the trajectory epochs one at a time: fills `epoch` and returns true, or returns
// false after the last one. Lets the worker store a long trajectory without a second copy.
using EpochSource = std::function<bool(TrajectoryEpochRow &epoch)>;

class SolutionRepo {
public:
    explicit SolutionRepo(Database &db) : db_(db) {}

    // Stores the summary, all epochs (in increasing utime, one per utime), the residuals and
    // the sensor errors in ONE transaction and returns the new solution id. summary.id and
    // summary.created_utime are ignored (assigned here); summary.trajectory_epochs is set to
    // the number of epochs stored. All or nothing: if anything fails — SQLite, or an
    // exception thrown by `epochs`, which is rethrown unchanged — nothing of the solution
    // remains. Inside an enclosing Transaction it becomes part of that one.
    int64_t store(const SolutionRow &summary, const EpochSource &epochs, std::span<const DgpsResidualRow> residuals,
                  std::span<const SensorErrorRow> sensor_errors);
    int64_t store(const SolutionRow &summary, std::span<const TrajectoryEpochRow> epochs,
                  std::span<const DgpsResidualRow> residuals, std::span<const SensorErrorRow> sensor_errors);

    // A solution stored in parts, for a trajectory too long to hold: begin_draft, then
    // append_epochs any number of times (in increasing utime; each call its own transaction
    // unless inside one, so other writers get the file between batches), then finish_draft
    // with the summary (summary.id and created_utime ignored, trajectory_epochs counted), the
    // residuals and the sensor errors, in one transaction (an Error when the summary's mission
    // or job is not the draft's). discard_draft deletes it if it is still a draft, its epochs
    // batch_epochs a transaction (false when it is not a draft: finished, or never begun).
    // Until finished a draft is not a solution: find, list, the missions' latest solution and
    // the epoch queries leave it out. discard_drafts removes every draft in one transaction
    // (those a crash left, at the start of the only geotrajd on the file) and returns how many.
    int64_t begin_draft(int64_t mission_id, std::optional<int64_t> job_id);
    void append_epochs(int64_t draft_id, std::span<const TrajectoryEpochRow> epochs);
    int64_t finish_draft(int64_t draft_id, const SolutionRow &summary, std::span<const DgpsResidualRow> residuals,
                         std::span<const SensorErrorRow> sensor_errors); // returns the epochs stored
    bool discard_draft(int64_t draft_id, std::size_t batch_epochs = 4096);
    int64_t discard_drafts();

    std::optional<SolutionRow> find(int64_t solution_id);
    std::vector<SolutionRow> list(int64_t mission_id); // oldest first

    EpochCursor epochs_cursor(int64_t solution_id, TimeRange range = TimeRange::all());
    void for_each_epoch(int64_t solution_id, TimeRange range,
                        const std::function<void(const TrajectoryEpochRow &)> &fn);
    std::vector<TrajectoryEpochRow> epochs(int64_t solution_id, TimeRange range = TimeRange::all());
    // The epochs in range without reading them (the index on solution_id, utime); nullopt
    // when there are none.
    std::optional<EpochSpan> epoch_span(int64_t solution_id, TimeRange range = TimeRange::all());

    std::vector<DgpsResidualRow> residuals(int64_t solution_id, TimeRange range = TimeRange::all());
    std::vector<SensorErrorRow> sensor_errors(int64_t solution_id); // in the order stored

private:
    int64_t insert_summary(const SolutionRow &summary);                    // the new id
    int64_t insert_epochs(int64_t solution_id, const EpochSource &epochs); // the number inserted
    void insert_details(int64_t solution_id, std::span<const DgpsResidualRow> residuals,
                        std::span<const SensorErrorRow> sensor_errors);
    void set_epoch_count(int64_t solution_id, int64_t count);
    int64_t draft_epochs(int64_t draft_id); // throws Error when it is not a draft

    Database &db_;
};

} // namespace geotraj::storage
