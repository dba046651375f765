// A crash or kill -9 loses at most the uncommitted batch, and never corrupts the file.
#include "storage_test_util.hpp"

#include "storage/database.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "storage/sample_writer.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

namespace geotraj::storage {
namespace {

using test::imu_sample;
using test::raw_int;
using test::StorageTest;

constexpr int64_t kFlushed = 25'000;

class CrashTest : public StorageTest {
protected:
    // Records kFlushed samples in batches of 10,000 plus a final flush, then closes the file.
    int64_t record_flushed() {
        Database db(db_path_);
        const int64_t m = MissionRepo(db).create("flight1", "D-GEOT", test::kT0).id;
        SampleWriter w(db, SampleWriterOptions{10'000});
        for (int64_t i = 0; i < kFlushed; ++i) {
            w.add(imu_sample(m, i));
        }
        EXPECT_EQ(w.buffered(), 5'000u);
        EXPECT_EQ(w.flush().imu_inserted, kFlushed);
        return m;
    }

    // Runs child() in a forked process that must end by SIGKILL; returns when it has.
    template <class F> void run_killed_child(F child) {
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            try {
                child();
            } catch (...) {
                _exit(3);
            }
            _exit(4); // the child was supposed to die before getting here
        }
        int status = 0;
        ASSERT_EQ(waitpid(pid, &status, 0), pid);
        ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
        ASSERT_EQ(WTERMSIG(status), SIGKILL);
    }

    // After the crash: exactly the flushed rows, consistent counters, an intact file, and
    // the lost samples can be recorded again.
    void expect_recovered(int64_t m, int64_t lost) {
        EXPECT_EQ(raw_int(db_path_, "SELECT count(*) FROM imu_samples"), kFlushed);
        Database db(db_path_);
        const IntegrityReport check = db.quick_check();
        EXPECT_TRUE(check.ok) << check.message;
        EXPECT_EQ(MissionRepo(db).summary(m)->imu_count, kFlushed);
        EXPECT_EQ(SampleReader(db).last_imu(m), imu_sample(m, kFlushed - 1));
        SampleWriter w(db);
        for (int64_t i = 0; i < kFlushed + lost; ++i) {
            w.add(imu_sample(m, i));
        }
        EXPECT_EQ(w.flush(), (WriteCounts{lost, kFlushed, 0, 0}));
        EXPECT_EQ(MissionRepo(db).summary(m)->imu_count, kFlushed + lost);
    }
};

TEST_F(CrashTest, KillMinus9WithUnflushedSamplesLosesOnlyThoseSamples) {
    const int64_t m = record_flushed();
    constexpr int64_t kLost = 7'000;
    run_killed_child([&] {
        Database db(db_path_);
        SampleWriter w(db, SampleWriterOptions{100'000});
        for (int64_t i = kFlushed; i < kFlushed + kLost; ++i) {
            w.add(imu_sample(m, i));
        }
        kill(getpid(), SIGKILL);
    });
    expect_recovered(m, kLost);
}

TEST_F(CrashTest, KillMinus9InTheMiddleOfACommitLeavesTheBatchOut) {
    const int64_t m = record_flushed();
    constexpr int64_t kLost = 200'000;
    run_killed_child([&] {
        // A small page cache makes SQLite spill the uncommitted batch into the WAL file
        // before the commit; the process then dies inside flush(), between two inserts.
        OpenOptions options;
        options.cache_size_kib = 256;
        Database db(db_path_, OpenMode::ReadWrite, options);
        SampleWriter w(db, SampleWriterOptions{1'000'000});
        for (int64_t i = kFlushed; i < kFlushed + kLost; ++i) {
            w.add(imu_sample(m, i));
        }
        static int calls = 0;
        sqlite3_progress_handler(
            db.handle(), 1000,
            [](void *) -> int {
                if (++calls == 5'000) { // a few million VM steps: well inside the 200,000 inserts
                    kill(getpid(), SIGKILL);
                }
                return 0;
            },
            nullptr);
        w.flush();
    });
    const auto wal = std::filesystem::path(db_path_.string() + "-wal");
    ASSERT_TRUE(std::filesystem::exists(wal));
    EXPECT_GT(std::filesystem::file_size(wal), 1'000'000u) << "the dead transaction had reached the WAL";
    expect_recovered(m, kLost);
}

} // namespace
} // namespace geotraj::storage
