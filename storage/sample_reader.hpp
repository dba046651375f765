// Reads the recorded samples of a mission in time order, optionally within a TimeRange.
// The cursors and for_each stream rows straight from SQLite: reading an hour at 200 Hz
// (720,000 IMU samples) holds one row at a time.
#pragma once

#include "storage/cursor.hpp"
#include "storage/samples.hpp"
#include "storage/time_range.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace geotraj::storage {

class Database;

using ImuCursor = Cursor<ImuRow>;
using DgpsCursor = Cursor<DgpsRow>;

class SampleReader {
public:
    explicit SampleReader(Database &db) : db_(db) {}

    ImuCursor imu(int64_t mission_id, TimeRange range = TimeRange::all());
    DgpsCursor dgps(int64_t mission_id, TimeRange range = TimeRange::all());

    void for_each_imu(int64_t mission_id, TimeRange range, const std::function<void(const ImuRow &)> &fn);
    void for_each_dgps(int64_t mission_id, TimeRange range, const std::function<void(const DgpsRow &)> &fn);

    // The rows copied into a vector (for DGPS, or short IMU ranges).
    std::vector<ImuRow> read_imu(int64_t mission_id, TimeRange range = TimeRange::all());
    std::vector<DgpsRow> read_dgps(int64_t mission_id, TimeRange range = TimeRange::all());

    int64_t count_imu(int64_t mission_id, TimeRange range = TimeRange::all());
    int64_t count_dgps(int64_t mission_id, TimeRange range = TimeRange::all());

    // The last committed sample of a mission (a restarted recorder resumes after it).
    std::optional<ImuRow> last_imu(int64_t mission_id);
    std::optional<DgpsRow> last_dgps(int64_t mission_id);

    // The last `n` committed samples of a mission, in time order (fewer when it holds fewer).
    std::vector<ImuRow> last_imu(int64_t mission_id, size_t n);
    std::vector<DgpsRow> last_dgps(int64_t mission_id, size_t n);

    // The sample stored at exactly `utime`, if any.
    std::optional<ImuRow> imu_at(int64_t mission_id, int64_t utime);
    std::optional<DgpsRow> dgps_at(int64_t mission_id, int64_t utime);

private:
    Database &db_;
};

} // namespace geotraj::storage
