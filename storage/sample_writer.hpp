// The recorder's batching writer of IMU samples and DGPS fixes.
//
// add() buffers a row in memory; flush() commits everything buffered in ONE transaction
// (one fsync-free WAL commit, synchronous=NORMAL), and add() flushes by itself when the
// buffer reaches SampleWriterOptions::batch_rows. The recorder's writer thread calls flush()
// at its configured flush interval; what is committed survives a crash or kill -9, what is
// only buffered does not.
//
// A row whose (mission_id, utime) is already stored (a sample re-sent after a restart) is
// ignored and counted as such; the stored row is kept even if the values differ.
// The destructor does NOT flush: call flush() before destroying the writer.
#pragma once

#include "storage/samples.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace geotraj::storage {

class Database;

struct SampleWriterOptions {
    size_t batch_rows = 10'000; // add() flushes when this many rows (IMU + DGPS) are buffered
};

struct WriteCounts {
    int64_t imu_inserted = 0;
    int64_t imu_ignored = 0; // duplicates of stored samples
    int64_t dgps_inserted = 0;
    int64_t dgps_ignored = 0;

    WriteCounts &operator+=(const WriteCounts &o);
    bool operator==(const WriteCounts &) const = default;
};

class SampleWriter {
public:
    explicit SampleWriter(Database &db, SampleWriterOptions options = {});
    SampleWriter(const SampleWriter &) = delete;
    SampleWriter &operator=(const SampleWriter &) = delete;

    // Buffers a row; throws Error, without buffering it, for a value the schema cannot hold
    // (a non-finite number, a fix_type outside 0..4, negative num_sats). When the buffer is
    // full, flushes (and may throw as flush() does; the row is buffered by then).
    void add(const ImuRow &row);
    void add(const DgpsRow &row);

    // Commits the buffered rows in one transaction. Returns the rows stored and ignored since
    // the previous flush() call, including batches add() committed by itself. On error the
    // transaction rolls back, nothing of the batch is stored, the rows stay buffered (so a
    // transient error can be retried with flush(); discard() drops them) and Error is thrown.
    WriteCounts flush();

    // Drops the buffered rows without storing them; returns how many there were.
    size_t discard();

    // Deletes a committed sample (one the recorder found to be implausible after it was
    // stored) and updates the mission's count, in one transaction. Returns whether there was
    // such a row. Buffered rows are not looked at.
    bool remove_imu(int64_t mission_id, int64_t utime);
    bool remove_dgps(int64_t mission_id, int64_t utime);

    size_t buffered() const { return imu_.size() + dgps_.size(); }
    // Everything committed by this writer.
    const WriteCounts &totals() const { return totals_; }

private:
    void commit_buffer();
    bool remove_row(std::string_view delete_sql, std::string_view count_sql, std::string_view what, int64_t mission_id,
                    int64_t utime);

    Database &db_;
    SampleWriterOptions options_;
    std::vector<ImuRow> imu_;
    std::vector<DgpsRow> dgps_;
    WriteCounts since_flush_; // committed by add() since the last flush()
    WriteCounts totals_;
};

} // namespace geotraj::storage
