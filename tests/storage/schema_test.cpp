// Opening, creating and migrating a database file; refusing files this build must not touch.
#include "storage_test_util.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_writer.hpp"
#include "storage/schema.hpp"
#include "storage/solution_repo.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

namespace geotraj::storage {
namespace {

using test::raw_exec;
using test::raw_int;
using test::StorageTest;

std::string message_of(const std::function<void()> &fn) {
    try {
        fn();
    } catch (const Error &e) {
        return e.what();
    }
    return "(no storage::Error thrown)";
}

TEST_F(StorageTest, NewFileIsCreatedAtTheCurrentVersionInWalMode) {
    {
        Database db(db_path_);
        EXPECT_EQ(db.schema_version(), kSchemaVersion);
        EXPECT_FALSE(db.read_only());
    }
    ASSERT_TRUE(std::filesystem::exists(db_path_));
    EXPECT_EQ(raw_int(db_path_, "PRAGMA user_version"), kSchemaVersion);
    EXPECT_EQ(raw_int(db_path_, "PRAGMA application_id"), kApplicationId);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM pragma_journal_mode WHERE journal_mode = 'wal'"), 1);
    for (const char *table : {"missions", "mission_settings", "imu_samples", "dgps_fixes", "jobs", "job_settings",
                              "solutions", "trajectory_epochs", "dgps_residuals", "sensor_errors"}) {
        EXPECT_EQ(
            raw_int(db_path_,
                    std::string("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = '") + table + "'"),
            1)
            << table;
    }
}

TEST_F(StorageTest, EmptyFileIsMigratedFromVersionZero) {
    std::ofstream(db_path_).close(); // a 0-byte file is a valid, empty SQLite database at version 0
    ASSERT_EQ(std::filesystem::file_size(db_path_), 0u);
    Database db(db_path_);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    EXPECT_TRUE(db.quick_check().ok);
}

TEST_F(StorageTest, ReopeningDoesNotMigrateAgainAndKeepsData) {
    {
        Database db(db_path_);
        MissionRepo(db).create("m1", "D-GEOT", test::kT0);
    }
    Database db(db_path_);
    EXPECT_EQ(migrate(db, schema_migrations()), 0);
    EXPECT_TRUE(MissionRepo(db).find_by_name("m1").has_value());
}

TEST_F(StorageTest, ConnectionsOpeningANewFileAtOnceAllSucceed) {
    // geotrajd's threads open their connections together at the first start.
    for (int round = 0; round < 5; ++round) {
        const auto path = dir_.path() / ("race" + std::to_string(round) + ".sqlite");
        std::vector<std::thread> threads;
        std::atomic<int> ok{0};
        for (int t = 0; t < 4; ++t) {
            threads.emplace_back([&] {
                try {
                    Database db(path);
                    MissionRepo(db).list();
                    ++ok;
                } catch (const Error &e) {
                    ADD_FAILURE() << e.what();
                }
            });
        }
        for (auto &t : threads) {
            t.join();
        }
        EXPECT_EQ(ok, 4);
        EXPECT_EQ(raw_int(path, "PRAGMA user_version"), kSchemaVersion);
    }
}

TEST_F(StorageTest, NewerSchemaVersionIsRefusedWithoutTouchingTheFile) {
    { Database db(db_path_); }
    raw_exec(db_path_, "PRAGMA user_version = 7");
    const std::string expected = "database " + db_path_.string() +
                                 " has schema version 7 but this geotraj understands up to " +
                                 std::to_string(kSchemaVersion) + "; upgrade geotraj";
    EXPECT_EQ(message_of([&] { Database db(db_path_); }), expected);
    EXPECT_EQ(message_of([&] { Database db(db_path_, OpenMode::ReadOnly); }), expected);
    EXPECT_EQ(raw_int(db_path_, "PRAGMA user_version"), 7);
}

TEST_F(StorageTest, OlderVersionIsMigratedStepByStepAndAFailedStepRollsBack) {
    {
        Database db(db_path_);
        MissionRepo(db).create("m1", "D-GEOT", test::kT0);
    }
    // A hypothetical next version: the current steps plus one more, and a broken one after it.
    std::vector<Migration> steps(schema_migrations().begin(), schema_migrations().end());
    steps.push_back({"add missions.note", "ALTER TABLE missions ADD COLUMN note TEXT NOT NULL DEFAULT '';"});
    steps.push_back(
        {"broken step", "CREATE TABLE half_done (a INTEGER) STRICT; INSERT INTO no_such_table VALUES (1);"});
    const int next = kSchemaVersion + 1;
    Database db(db_path_);
    EXPECT_EQ(migrate(db, std::span(steps).first(static_cast<size_t>(next))), 1);
    EXPECT_EQ(db.schema_version(), next);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM missions WHERE name = 'm1' AND note = ''"), 1);

    const std::string msg = message_of([&] { migrate(db, steps); });
    const std::string step = "migrate schema version " + std::to_string(next) + " -> " + std::to_string(next + 1);
    EXPECT_NE(msg.find(step + " (broken step)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no such table: no_such_table"), std::string::npos) << msg;
    EXPECT_NE(msg.find(db_path_.string()), std::string::npos) << msg;
    EXPECT_EQ(db.schema_version(), next);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM sqlite_schema WHERE name = 'half_done'"), 0);
}

// A file written by the first release (version 1): opening it migrates it to the current
// version, keeping its missions, whose missing-sample counts start at 0.
TEST_F(StorageTest, VersionOneFileIsMigratedKeepingItsMissions) {
    raw_exec(db_path_, std::string(schema_migrations()[0].sql) +
                           "PRAGMA user_version = 1;"
                           "INSERT INTO missions (name, source, state, opened_utime, closed_utime, imu_count, "
                           "created_utime, updated_utime) VALUES ('old', 'D-GEOT', 'closed', 100, 200, 0, 1, 2);");
    ASSERT_EQ(raw_int(db_path_, "PRAGMA user_version"), 1);
    ASSERT_EQ(raw_int(db_path_, "SELECT count(*) FROM pragma_table_info('missions') WHERE name = 'imu_missing_by_seq'"),
              0);
    {
        Database db(db_path_);
        EXPECT_EQ(db.schema_version(), kSchemaVersion);
        MissionRepo missions(db);
        const auto m = missions.find_by_name("old");
        ASSERT_TRUE(m);
        EXPECT_EQ(m->state, MissionState::Closed);
        EXPECT_EQ(m->closed_utime, 200);
        EXPECT_EQ(m->imu_missing_by_seq, 0);
        EXPECT_EQ(m->dgps_missing_by_seq, 0);
        missions.add_missing_by_seq(m->id, 7, 2);
        EXPECT_EQ(missions.get(m->id).imu_missing_by_seq, 7);
        EXPECT_EQ(missions.get(m->id).dgps_missing_by_seq, 2);
        EXPECT_TRUE(db.quick_check().ok);
        EXPECT_THROW(missions.add_missing_by_seq(9999, 1, 0), Error);
    }
    EXPECT_EQ(raw_int(db_path_, "PRAGMA user_version"), kSchemaVersion);
    // Read-only clients refuse a version-1 file (they never migrate).
    raw_exec(db_path_, "PRAGMA user_version = 1");
    EXPECT_THROW(Database(db_path_, OpenMode::ReadOnly), Error);
}

// A version-2 file with a solution: after the migration the solution is still there and says
// that its input figures were not counted (nullopt), while a new one stores them.
TEST_F(StorageTest, VersionTwoSolutionsHaveNoInputFigures) {
    raw_exec(db_path_, std::string(schema_migrations()[0].sql) + std::string(schema_migrations()[1].sql) +
                           "PRAGMA user_version = 2;"
                           "INSERT INTO missions (id, name, source, state, opened_utime, closed_utime, imu_count, "
                           "created_utime, updated_utime) VALUES (1, 'old', 'D-GEOT', 'processed', 100, 200, 0, 1, 2);"
                           "INSERT INTO solutions (mission_id, status, created_utime, imu_samples, imu_missing, "
                           "dgps_epochs, dgps_rejected, trajectory_epochs, iterations, converged) "
                           "VALUES (1, 'ok', 3, 1000, 0, 10, 0, 0, 4, 1);");
    Database db(db_path_);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    SolutionRepo solutions(db);
    const auto old = solutions.list(1);
    ASSERT_EQ(old.size(), 1u);
    EXPECT_EQ(old[0].imu_samples, 1000);
    EXPECT_FALSE(old[0].input.has_value());

    SolutionRow fresh = old[0];
    fresh.input = SolutionInputRow{1, 0, 0.05, 0.05, 0.0, false, 9, 1, 0, 0, 2, 0};
    const int64_t id = solutions.store(fresh, std::vector<TrajectoryEpochRow>{}, {}, {});
    EXPECT_EQ(solutions.find(id)->input, fresh.input);
}

TEST_F(StorageTest, ForeignSqliteFileIsNotTouched) {
    raw_exec(db_path_, "CREATE TABLE photos (id INTEGER PRIMARY KEY)");
    const std::string msg = message_of([&] { Database db(db_path_); });
    EXPECT_EQ(msg, "database " + db_path_.string() +
                       " has schema version 0 but already holds tables: it is not a geotraj database");
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM sqlite_schema WHERE name = 'missions'"), 0);

    const auto other = dir_.path() / "other.sqlite";
    raw_exec(other, "PRAGMA user_version = 1");
    EXPECT_NE(message_of([&] { Database db(other); }).find("is not a geotraj database (application_id 0"),
              std::string::npos);
}

TEST_F(StorageTest, FileThatIsNotADatabaseIsReportedWithItsName) {
    std::ofstream(db_path_) << std::string(8192, 'x');
    const std::string msg = message_of([&] { Database db(db_path_); });
    EXPECT_NE(msg.find("file is not a database"), std::string::npos) << msg;
    EXPECT_NE(msg.find(db_path_.string()), std::string::npos) << msg;
}

TEST_F(StorageTest, ReadOnlyOpenDoesNotCreateAMissingFile) {
    const std::string msg = message_of([&] { Database db(db_path_, OpenMode::ReadOnly); });
    EXPECT_EQ(msg.rfind("no such database: " + db_path_.string(), 0), 0u) << msg;
    EXPECT_FALSE(std::filesystem::exists(db_path_));
}

TEST_F(StorageTest, ReadOnlyOpenReadsButCannotWrite) {
    {
        Database db(db_path_);
        MissionRepo(db).create("m1", "D-GEOT", test::kT0);
    }
    auto db = Database::open_readonly(db_path_);
    EXPECT_TRUE(db.read_only());
    MissionRepo missions(db);
    ASSERT_TRUE(missions.find_by_name("m1").has_value());

    const std::string msg = message_of([&] { missions.create("m2", "D-OTHR", test::kT0); });
    EXPECT_NE(msg.find("attempt to write a readonly database"), std::string::npos) << msg;
    EXPECT_NE(msg.find(db_path_.string()), std::string::npos) << msg;

    SampleWriter writer(db);
    writer.add(test::imu_sample(missions.find_by_name("m1")->id, 0));
    EXPECT_NE(message_of([&] { writer.flush(); }).find("readonly"), std::string::npos);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM missions"), 1);
    EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM imu_samples"), 0);
}

TEST_F(StorageTest, ReadOnlyOpenRefusesAnUnmigratedFile) {
    std::ofstream(db_path_).close();
    const std::string msg = message_of([&] { Database db(db_path_, OpenMode::ReadOnly); });
    EXPECT_NE(msg.find("has schema version 0 but this geotraj needs " + std::to_string(kSchemaVersion)),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("does not migrate"), std::string::npos) << msg;
    EXPECT_EQ(std::filesystem::file_size(db_path_), 0u);
}

TEST_F(StorageTest, QuickCheckReportsOkAndFindsDamage) {
    {
        Database db(db_path_);
        const auto m = MissionRepo(db).create("m1", "D-GEOT", test::kT0);
        SampleWriter w(db);
        for (int64_t i = 0; i < 20'000; ++i) {
            w.add(test::imu_sample(m.id, i));
        }
        w.flush();
        const IntegrityReport report = db.quick_check();
        EXPECT_TRUE(report.ok);
        EXPECT_EQ(report.message, "ok");
    }
    // Move everything into the main file, then overwrite a page in the middle of the sample table.
    raw_exec(db_path_, "PRAGMA wal_checkpoint(TRUNCATE)");
    const auto size = std::filesystem::file_size(db_path_);
    ASSERT_GT(size, 100u * 4096u);
    {
        std::fstream f(db_path_, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>((size / 4096 / 2) * 4096));
        const std::string garbage(4096, '\x5a');
        f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
    }
    Database db(db_path_);
    const IntegrityReport report = db.quick_check();
    EXPECT_FALSE(report.ok);
    EXPECT_NE(report.message, "ok");
    EXPECT_FALSE(report.message.empty());
}

} // namespace
} // namespace geotraj::storage
