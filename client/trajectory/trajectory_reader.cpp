#include "client/trajectory/trajectory_reader.hpp"

#include "client/cli/gps_time_text.hpp"
#include "service/nav/time.hpp"

#include <limits>
#include <stdexcept>

namespace geotraj::client {

namespace {
constexpr int64_t kInt64Max = std::numeric_limits<int64_t>::max();
} // namespace

TrajectoryReader::TrajectoryReader(storage::Database &db, const storage::SolutionRow &solution,
                                   const std::string &mission_name)
    : repo_(db), solution_id_(solution.id) {
    const std::optional<storage::TrajectoryEpochRow> first = first_at_or_after(std::numeric_limits<int64_t>::min());
    if (!first) {
        throw std::runtime_error("solution " + std::to_string(solution.id) + " of mission '" + mission_name +
                                 "' has no trajectory");
    }
    first_ = *first;
    // The last epoch without reading the trajectory: grow a step until no epoch lies at or
    // after lo + step, then bisect [lo, hi) with one-row index look-ups (about 40 of them).
    int64_t lo = first_.utime; // an epoch lies at or after lo
    int64_t step = nav::kMicrosPerSecond;
    int64_t hi = 0; // no epoch at or after hi
    for (;;) {
        const int64_t probe = lo > kInt64Max - step ? kInt64Max : lo + step;
        const std::optional<storage::TrajectoryEpochRow> e = first_at_or_after(probe);
        if (!e) {
            hi = probe;
            break;
        }
        lo = e->utime;
        step = step > kInt64Max / 2 ? kInt64Max : 2 * step;
    }
    while (hi - lo > nav::kMicrosPerSecond) {
        const int64_t mid = lo + (hi - lo) / 2;
        const std::optional<storage::TrajectoryEpochRow> e = first_at_or_after(mid);
        if (e) {
            lo = e->utime;
        } else {
            hi = mid;
        }
    }
    const std::vector<storage::TrajectoryEpochRow> tail =
        repo_.epochs(solution_id_, storage::TimeRange::between(lo, hi));
    last_ = tail.back(); // not empty: the epoch at lo is in it
}

std::optional<storage::TrajectoryEpochRow> TrajectoryReader::first_at_or_after(int64_t utime) {
    storage::EpochCursor cursor = repo_.epochs_cursor(solution_id_, storage::TimeRange::between(utime, kInt64Max));
    storage::TrajectoryEpochRow row;
    if (!cursor.next(row)) {
        return std::nullopt;
    }
    cursor.close();
    return row;
}

std::optional<storage::TrajectoryEpochRow> TrajectoryReader::last_before(int64_t utime) {
    // Windows [utime - w, utime) of doubling width until one holds an epoch: reads about the
    // epochs of the last window only (a few at IMU rate; more only across a gap).
    for (int64_t w = 50'000;; w *= 2) {
        const int64_t from = utime - w < first_.utime ? first_.utime : utime - w;
        const std::vector<storage::TrajectoryEpochRow> rows =
            repo_.epochs(solution_id_, storage::TimeRange::between(from, utime));
        if (!rows.empty()) {
            return rows.back();
        }
        if (from == first_.utime) {
            return std::nullopt;
        }
    }
}

std::optional<InterpolatedPose> TrajectoryReader::pose_at(int64_t utime) {
    if (utime < first_.utime || utime > last_.utime) {
        return std::nullopt;
    }
    const std::optional<storage::TrajectoryEpochRow> after = first_at_or_after(utime);
    if (!after) {
        return std::nullopt; // not reached: last_ is at or after utime
    }
    if (after->utime == utime) {
        return pose_of(*after);
    }
    const std::optional<storage::TrajectoryEpochRow> before = last_before(utime);
    if (!before) {
        return std::nullopt; // not reached: first_ is before utime
    }
    return interpolate_between(*before, *after, utime);
}

InterpolatedPose TrajectoryReader::pose_or_throw(int64_t utime, const std::string &time_text, bool as_gps_sow) {
    std::optional<InterpolatedPose> pose = pose_at(utime);
    if (!pose) {
        throw std::runtime_error("time " + time_text + " is outside the solution (" +
                                 format_time_range(first_.utime, last_.utime, as_gps_sow) + ")");
    }
    return *pose;
}

} // namespace geotraj::client
