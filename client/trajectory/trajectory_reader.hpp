// A stored solution's trajectory read around the instants asked for, not loaded whole: each
// pose reads the epoch at or after the instant and the one before it through indexed range
// queries of SolutionRepo (storage/time_range.hpp), then interpolates
// (client/trajectory/trajectory_interpolation.hpp).
#pragma once

#include "client/trajectory/trajectory_interpolation.hpp"
#include "storage/database.hpp"
#include "storage/solution.hpp"
#include "storage/solution_repo.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace geotraj::client {

class TrajectoryReader {
public:
    // Finds the first and last epoch of the solution. Throws std::runtime_error("solution N of
    // mission 'X' has no trajectory") when it has none.
    TrajectoryReader(storage::Database &db, const storage::SolutionRow &solution, const std::string &mission_name);

    int64_t first_utime() const { return first_.utime; }
    int64_t last_utime() const { return last_.utime; }
    int64_t solution_id() const { return solution_id_; }

    // The pose at utime, nullopt before the first or after the last epoch.
    std::optional<InterpolatedPose> pose_at(int64_t utime);

    // Like pose_at, but throws std::runtime_error("time T is outside the solution (FROM to TO)"),
    // T being `time_text` as the user wrote it and the range written as GPS seconds of week
    // (as_gps_sow) or UTC.
    InterpolatedPose pose_or_throw(int64_t utime, const std::string &time_text, bool as_gps_sow);

private:
    std::optional<storage::TrajectoryEpochRow> first_at_or_after(int64_t utime);
    std::optional<storage::TrajectoryEpochRow> last_before(int64_t utime);

    storage::SolutionRepo repo_;
    int64_t solution_id_ = 0;
    storage::TrajectoryEpochRow first_;
    storage::TrajectoryEpochRow last_;
};

} // namespace geotraj::client
