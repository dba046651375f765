// Recording samples: batching, duplicates after a restart, reading back in time order.
#include "storage_test_util.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "storage/sample_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace geotraj::storage {
namespace {

using test::dgps_fix;
using test::imu_sample;
using test::kImuPeriodUs;
using test::kT0;
using test::raw_int;
using test::StorageTest;

class SamplesTest : public StorageTest {
protected:
    int64_t create_mission(Database &db, const std::string &name = "flight1", const std::string &source = "D-GEOT") {
        return MissionRepo(db).create(name, source, kT0).id;
    }
    int64_t imu_rows() { return raw_int(db_path_, "SELECT count(*) FROM imu_samples"); }
    int64_t dgps_rows() { return raw_int(db_path_, "SELECT count(*) FROM dgps_fixes"); }
};

TEST_F(SamplesTest, ImuRoundTrip) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    const ImuRow row{m, kT0 + 123, 77, 0.0049999, {1.25e-5, -3.5e-6, 9.87654321e-7}, {0.0123, -0.00045, -0.049033}};
    SampleWriter w(db);
    w.add(row);
    EXPECT_EQ(w.flush(), (WriteCounts{1, 0, 0, 0}));
    const auto back = SampleReader(db).read_imu(m);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0], row); // bit-exact: SQLite stores IEEE doubles
}

TEST_F(SamplesTest, DgpsRoundTripWithAndWithoutVelocity) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    const DgpsRow with = dgps_fix(m, 0, true);
    DgpsRow without = dgps_fix(m, 1, false);
    without.vel_ned_mps = {NAN, NAN, NAN}; // a receiver without velocity may send NaN
    without.std_vel_ned_mps = {NAN, NAN, NAN};
    without.fix_type = 2;
    without.num_sats = 0;
    SampleWriter w(db);
    w.add(with);
    w.add(without);
    EXPECT_EQ(w.flush(), (WriteCounts{0, 0, 2, 0}));
    const auto back = SampleReader(db).read_dgps(m);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0], with);
    EXPECT_FALSE(back[1].has_velocity);
    EXPECT_TRUE(std::isnan(back[1].vel_ned_mps[0]) && std::isnan(back[1].std_vel_ned_mps[2]));
    DgpsRow cmp = back[1];
    cmp.vel_ned_mps = without.vel_ned_mps = {};
    cmp.std_vel_ned_mps = without.std_vel_ned_mps = {};
    EXPECT_EQ(cmp, without);
}

TEST_F(SamplesTest, RowsAreCommittedOnFlushOrWhenTheBatchIsFull) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    SampleWriter w(db, SampleWriterOptions{100});
    for (int64_t i = 0; i < 99; ++i) {
        w.add(imu_sample(m, i));
    }
    EXPECT_EQ(w.buffered(), 99u);
    EXPECT_EQ(imu_rows(), 0) << "nothing is committed before flush or a full batch";
    w.add(dgps_fix(m, 0)); // the 100th row of either kind fills the batch
    EXPECT_EQ(w.buffered(), 0u);
    EXPECT_EQ(imu_rows(), 99);
    EXPECT_EQ(dgps_rows(), 1);
    for (int64_t i = 99; i < 250; ++i) {
        w.add(imu_sample(m, i));
    }
    EXPECT_EQ(imu_rows(), 199);
    EXPECT_EQ(w.buffered(), 51u);
    // flush() reports everything committed since the previous flush(), automatic batches included.
    EXPECT_EQ(w.flush(), (WriteCounts{250, 0, 1, 0}));
    EXPECT_EQ(imu_rows(), 250);
    EXPECT_EQ(w.flush(), WriteCounts{});
    EXPECT_EQ(w.totals(), (WriteCounts{250, 0, 1, 0}));
}

TEST_F(SamplesTest, SamplesResentAfterARestartAreIgnoredAndCounted) {
    int64_t m = 0;
    {
        Database db(db_path_);
        m = create_mission(db);
        SampleWriter w(db);
        for (int64_t i = 0; i < 3000; ++i) {
            w.add(imu_sample(m, i));
        }
        for (int64_t i = 0; i < 15; ++i) {
            w.add(dgps_fix(m, i));
        }
        EXPECT_EQ(w.flush(), (WriteCounts{3000, 0, 15, 0}));
    }
    // The service restarts; the logger re-sends the last 1000 samples and 5 fixes, then new ones.
    Database db(db_path_);
    SampleWriter w(db, SampleWriterOptions{700}); // duplicates straddle batches
    for (int64_t i = 2000; i < 4000; ++i) {
        ImuRow r = imu_sample(m, i);
        r.seq += 1'000'000; // a re-sent sample is a duplicate by (mission, utime), whatever its values
        w.add(r);
    }
    for (int64_t i = 10; i < 20; ++i) {
        w.add(dgps_fix(m, i));
    }
    w.add(imu_sample(m, 3999)); // and twice within one batch
    EXPECT_EQ(w.flush(), (WriteCounts{1000, 1001, 5, 5}));
    EXPECT_EQ(imu_rows(), 4000);
    EXPECT_EQ(dgps_rows(), 20);
    const auto summary = MissionRepo(db).summary(m);
    EXPECT_EQ(summary->imu_count, 4000);
    EXPECT_EQ(summary->dgps_count, 20);
    EXPECT_EQ(SampleReader(db)
                  .read_imu(m, TimeRange::between(kT0 + 2000 * kImuPeriodUs, kT0 + 2001 * kImuPeriodUs))
                  .at(0)
                  .seq,
              2000)
        << "the stored sample is kept";
}

TEST_F(SamplesTest, TimeRangeQueriesReturnExactlyTheRowsInRange) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    const int64_t other = create_mission(db, "other", "D-OTHR");
    SampleWriter w(db);
    for (int64_t i = 0; i < 10'000; ++i) {
        w.add(imu_sample(m, i));
        w.add(imu_sample(other, i)); // same times, another mission
    }
    for (int64_t i = 0; i < 50; ++i) {
        w.add(dgps_fix(m, i));
    }
    w.flush();
    SampleReader r(db);
    // [from, to): a sample at `from` is in, one at `to` is out.
    const TimeRange range = TimeRange::between(kT0 + 1234 * kImuPeriodUs, kT0 + 5678 * kImuPeriodUs);
    const auto rows = r.read_imu(m, range);
    ASSERT_EQ(rows.size(), 5678u - 1234u);
    for (size_t k = 0; k < rows.size(); ++k) {
        ASSERT_EQ(rows[k], imu_sample(m, 1234 + static_cast<int64_t>(k)));
    }
    EXPECT_EQ(r.count_imu(m, range), 5678 - 1234);
    // Between sample times.
    EXPECT_EQ(r.count_imu(m, TimeRange::between(kT0 + 1, kT0 + 2 * kImuPeriodUs + 1)), 2);
    EXPECT_EQ(r.count_imu(m, TimeRange::between(kT0 + 10, kT0 + 10)), 0);
    EXPECT_EQ(r.count_imu(m), 10'000);
    EXPECT_EQ(r.count_imu(m + 100), 0);

    const auto fixes = r.read_dgps(m, TimeRange::between(kT0 + 10'000'000, kT0 + 20'000'000));
    ASSERT_EQ(fixes.size(), 10u);
    EXPECT_EQ(fixes.front().utime, kT0 + 10'000'000);
    EXPECT_EQ(fixes.back().utime, kT0 + 19'000'000);
    EXPECT_EQ(r.count_dgps(m, TimeRange{kT0 + 45'000'000}), 5);
}

TEST_F(SamplesTest, ReadingStreamsInTimeOrder) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    SampleWriter w(db);
    for (int64_t i = 999; i >= 0; --i) { // arriving in reverse
        w.add(imu_sample(m, i));
    }
    w.flush();
    SampleReader r(db);
    int64_t expected = 0;
    r.for_each_imu(m, TimeRange::all(), [&](const ImuRow &row) { ASSERT_EQ(row, imu_sample(m, expected++)); });
    EXPECT_EQ(expected, 1000);

    ImuCursor c = r.imu(m, TimeRange{kT0 + 500 * kImuPeriodUs});
    ImuRow row;
    ASSERT_TRUE(c.next(row));
    EXPECT_EQ(row.seq, 500);
    c.close();
    EXPECT_FALSE(c.next(row));
}

TEST_F(SamplesTest, LastCommittedSampleTellsARestartedRecorderWhereItStands) {
    int64_t m = 0;
    {
        Database db(db_path_);
        m = create_mission(db);
        SampleWriter w(db);
        for (int64_t i = 0; i < 500; ++i) {
            w.add(imu_sample(m, i));
        }
        w.add(dgps_fix(m, 2));
        w.flush();
        w.add(imu_sample(m, 500)); // never flushed
    }
    Database db(db_path_);
    SampleReader r(db);
    EXPECT_EQ(r.last_imu(m), imu_sample(m, 499));
    EXPECT_EQ(r.last_dgps(m), dgps_fix(m, 2));
    EXPECT_FALSE(r.last_imu(m + 1).has_value());
}

TEST_F(SamplesTest, InvalidValuesAreRefusedByAddWithoutSpoilingTheBatch) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    SampleWriter w(db);
    w.add(imu_sample(m, 0));
    ImuRow bad = imu_sample(m, 1);
    bad.dvel_mps[2] = INFINITY;
    try {
        w.add(bad);
        FAIL() << "a non-finite increment was accepted";
    } catch (const Error &e) {
        EXPECT_EQ(std::string(e.what()), "invalid IMU sample of mission " + std::to_string(m) + " at utime " +
                                             std::to_string(bad.utime) + ": dvel_mps is not finite");
    }
    DgpsRow fix = dgps_fix(m, 0);
    fix.fix_type = 9;
    EXPECT_THROW(w.add(fix), Error);
    fix = dgps_fix(m, 0);
    fix.lat_rad = NAN;
    EXPECT_THROW(w.add(fix), Error);
    EXPECT_EQ(w.buffered(), 1u);
    EXPECT_EQ(w.flush(), (WriteCounts{1, 0, 0, 0}));
}

TEST_F(SamplesTest, AFailedFlushStoresNothingAndKeepsTheRows) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    SampleWriter w(db);
    for (int64_t i = 0; i < 100; ++i) {
        w.add(imu_sample(m, i));
    }
    w.add(imu_sample(m + 7, 0)); // a mission that does not exist
    try {
        w.flush();
        FAIL() << "a sample of a missing mission was stored";
    } catch (const Error &e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("store IMU sample of mission " + std::to_string(m + 7)), std::string::npos) << msg;
        EXPECT_NE(msg.find("FOREIGN KEY constraint failed"), std::string::npos) << msg;
        EXPECT_NE(msg.find(db_path_.string()), std::string::npos) << msg;
    }
    EXPECT_EQ(imu_rows(), 0) << "the good rows of the failed batch are not half-stored";
    EXPECT_EQ(MissionRepo(db).summary(m)->imu_count, 0);
    EXPECT_EQ(w.buffered(), 101u);
    EXPECT_EQ(w.discard(), 101u);
    w.add(imu_sample(m, 0));
    EXPECT_EQ(w.flush(), (WriteCounts{1, 0, 0, 0}));
}

TEST_F(SamplesTest, AReaderSeesCommittedRowsOnlyAndDoesNotBlockTheWriter) {
    Database db(db_path_);
    const int64_t m = create_mission(db);
    SampleWriter w(db);
    for (int64_t i = 0; i < 1000; ++i) {
        w.add(imu_sample(m, i));
    }
    w.flush();
    auto client = Database::open_readonly(db_path_);
    SampleReader r(client);
    ImuCursor cursor = r.imu(m);
    ImuRow row;
    ASSERT_TRUE(cursor.next(row)); // the cursor now holds a snapshot
    for (int64_t i = 1000; i < 2000; ++i) {
        w.add(imu_sample(m, i));
    }
    w.flush(); // the writer is not blocked by the open reader
    int64_t n = 1;
    while (cursor.next(row)) {
        ++n;
    }
    EXPECT_EQ(n, 1000) << "a cursor reads one consistent snapshot";
    EXPECT_EQ(r.count_imu(m), 2000);
    w.add(imu_sample(m, 2000));
    EXPECT_EQ(r.count_imu(m), 2000) << "buffered rows are invisible";
}

} // namespace
} // namespace geotraj::storage
