// Storage throughput on a real SQLite file in $TMPDIR (WAL, synchronous=NORMAL):
//  * recording IMU samples in batches of 10,000 (one transaction each) — target
//    >= 200,000 samples/s, 1000x the 200 Hz of one IMU, so the recorder keeps up with
//    several platforms and a replay faster than real time;
//  * reading back one hour at 200 Hz (720,000 samples) of one mission, streamed;
//  * storing and reading a one-hour trajectory (720,000 epochs) as one solution, whole in one
//    transaction or as the worker does, in batches under a draft (with the longest batch: the
//    longest the recorder waits for the file);
//  * the file's bytes per stored IMU sample and per trajectory epoch (SQLite's dbstat), the
//    figures that scale a mission's storage with its length.
// Throughputs are printed as samples_per_s / rows_per_s / epochs_per_s.
#include "service/worker/worker_config.hpp"
#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "storage/sample_writer.hpp"
#include "storage/solution_repo.hpp"
#include "storage/statement.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace geotraj::storage;

constexpr int64_t kT0 = 1'400'000'000'000'000;
constexpr int64_t kHourAt200Hz = 720'000;
constexpr int64_t kBatch = 10'000;

// A fresh database file in its own temporary directory, removed afterwards.
class BenchDb {
public:
    BenchDb() {
        std::string tmpl = (std::filesystem::temp_directory_path() / "geotraj_storage_bench_XXXXXX").string();
        if (mkdtemp(tmpl.data()) == nullptr) {
            std::abort();
        }
        dir_ = tmpl;
        db_ = std::make_unique<Database>(dir_ / "bench.sqlite");
        mission_ = MissionRepo(*db_).create("bench", "D-GEOT", kT0).id;
    }
    ~BenchDb() {
        db_.reset();
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    BenchDb(const BenchDb &) = delete;
    BenchDb &operator=(const BenchDb &) = delete;

    Database &db() { return *db_; }
    int64_t mission() const { return mission_; }

private:
    std::filesystem::path dir_;
    std::unique_ptr<Database> db_;
    int64_t mission_ = 0;
};

ImuRow sample(int64_t mission_id, int64_t i) {
    const double x = static_cast<double>(i % 1000);
    return ImuRow{mission_id, kT0 + i * 5'000, i, 0.005, {1e-6 * x, -2e-6, 3e-7}, {1e-3, -4e-4 * x, -0.049}};
}

TrajectoryEpochRow epoch(int64_t i) {
    const double x = static_cast<double>(i);
    return TrajectoryEpochRow{kT0 + i * 5'000,
                              0.83 + 1e-9 * x,
                              0.17,
                              1500.0,
                              {60.0, 0.5, -0.1},
                              {0.01, -0.02, 1.57},
                              {0.02, 0.02, 0.05},
                              {0.003, 0.003, 0.004},
                              {1e-4, 1e-4, 5e-4}};
}

// One hour at 200 Hz stored as one solution of the bench's mission; its id.
int64_t store_hour(BenchDb &b, SolutionRepo &solutions) {
    SolutionRow summary;
    summary.mission_id = b.mission();
    int64_t i = 0;
    return solutions.store(summary,
                           [&](TrajectoryEpochRow &e) {
                               if (i == kHourAt200Hz) {
                                   return false;
                               }
                               e = epoch(i++);
                               return true;
                           },
                           {}, {});
}

void record(BenchDb &b, int64_t n) {
    SampleWriter w(b.db(), SampleWriterOptions{static_cast<size_t>(kBatch)});
    for (int64_t i = 0; i < n; ++i) {
        w.add(sample(b.mission(), i));
    }
    w.flush();
}

void BM_ImuInsertBatches(benchmark::State &state) {
    BenchDb b;
    SampleWriter w(b.db(), SampleWriterOptions{static_cast<size_t>(kBatch)});
    int64_t i = 0;
    for (auto _ : state) {
        for (int64_t k = 0; k < kBatch; ++k) {
            w.add(sample(b.mission(), i++));
        }
        const WriteCounts c = w.flush();
        if (c.imu_inserted != kBatch) {
            state.SkipWithError("not every sample was inserted");
        }
    }
    state.SetItemsProcessed(i);
    state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(i), benchmark::Counter::kIsRate);
    state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(b.db().path()) +
                                                    std::filesystem::file_size(b.db().path() + "-wal")) /
                                1e6;
}
BENCHMARK(BM_ImuInsertBatches)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_ImuReadHour(benchmark::State &state) {
    BenchDb b;
    record(b, kHourAt200Hz);
    SampleReader reader(b.db());
    int64_t rows = 0;
    for (auto _ : state) {
        double sum = 0.0;
        int64_t n = 0;
        ImuCursor cursor = reader.imu(b.mission());
        ImuRow r;
        while (cursor.next(r)) {
            sum += r.dvel_mps[2];
            ++n;
        }
        benchmark::DoNotOptimize(sum);
        if (n != kHourAt200Hz) {
            state.SkipWithError("wrong number of rows read");
        }
        rows += n;
    }
    state.SetItemsProcessed(rows);
    state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ImuReadHour)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_ImuReadHourIntoVector(benchmark::State &state) {
    BenchDb b;
    record(b, kHourAt200Hz);
    SampleReader reader(b.db());
    int64_t rows = 0;
    for (auto _ : state) {
        const std::vector<ImuRow> all = reader.read_imu(b.mission());
        benchmark::DoNotOptimize(all.data());
        rows += static_cast<int64_t>(all.size());
    }
    state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ImuReadHourIntoVector)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_SolutionStoreHour(benchmark::State &state) {
    BenchDb b;
    SolutionRepo solutions(b.db());
    int64_t epochs = 0;
    for (auto _ : state) {
        epochs += solutions.find(store_hour(b, solutions))->trajectory_epochs;
    }
    state.counters["epochs_per_s"] = benchmark::Counter(static_cast<double>(epochs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SolutionStoreHour)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_SolutionStoreHourInBatches(benchmark::State &state) {
    BenchDb b;
    SolutionRepo solutions(b.db());
    SolutionRow summary;
    summary.mission_id = b.mission();
    const auto batch = static_cast<size_t>(state.range(0));
    std::vector<TrajectoryEpochRow> rows;
    rows.reserve(batch);
    int64_t epochs = 0;
    double longest_s = 0.0;
    for (auto _ : state) {
        const int64_t id = solutions.begin_draft(b.mission(), std::nullopt);
        auto store = [&] {
            const auto t0 = std::chrono::steady_clock::now();
            solutions.append_epochs(id, rows);
            longest_s =
                std::max(longest_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            rows.clear();
        };
        for (int64_t i = 0; i < kHourAt200Hz; ++i) {
            rows.push_back(epoch(i));
            if (rows.size() == batch) {
                store();
            }
        }
        store();
        epochs += solutions.finish_draft(id, summary, {}, {});
    }
    state.counters["epochs_per_s"] = benchmark::Counter(static_cast<double>(epochs), benchmark::Counter::kIsRate);
    state.counters["longest_batch_ms"] = 1e3 * longest_s;
}
BENCHMARK(BM_SolutionStoreHourInBatches)
    ->Arg(static_cast<int64_t>(geotraj::worker::WorkerConfig{}.store_batch_epochs))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// Bytes of the file's pages that hold a table (its B-tree; WITHOUT ROWID tables have no other).
double table_bytes(Database &db, const std::string &table) {
    Statement st = db.prepare("SELECT sum(pgsize) FROM dbstat WHERE name = ?1", "read dbstat");
    st.bind(1, table);
    if (!st.step() || st.is_null(0)) {
        throw Error("dbstat has no pages of " + table);
    }
    return static_cast<double>(st.int64(0));
}

void BM_BytesPerRow(benchmark::State &state) {
    BenchDb b;
    record(b, kHourAt200Hz);
    SolutionRepo solutions(b.db());
    store_hour(b, solutions);
    b.db().exec("PRAGMA wal_checkpoint(TRUNCATE)", "checkpoint");
    for (auto _ : state) {
        try {
            state.counters["imu_B_per_sample"] = table_bytes(b.db(), "imu_samples") / kHourAt200Hz;
            state.counters["epoch_B_per_epoch"] = table_bytes(b.db(), "trajectory_epochs") / kHourAt200Hz;
        } catch (const Error &e) {
            state.SkipWithError(e.what());
            break;
        }
    }
    state.counters["file_B_per_sample"] =
        static_cast<double>(std::filesystem::file_size(b.db().path())) / static_cast<double>(kHourAt200Hz);
}
BENCHMARK(BM_BytesPerRow)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SolutionReadHour(benchmark::State &state) {
    BenchDb b;
    SolutionRepo solutions(b.db());
    const int64_t id = store_hour(b, solutions);
    int64_t epochs = 0;
    for (auto _ : state) {
        double sum = 0.0;
        solutions.for_each_epoch(id, TimeRange::all(), [&](const TrajectoryEpochRow &e) {
            sum += e.h_m;
            ++epochs;
        });
        benchmark::DoNotOptimize(sum);
    }
    state.counters["epochs_per_s"] = benchmark::Counter(static_cast<double>(epochs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SolutionReadHour)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

} // namespace

BENCHMARK_MAIN();
