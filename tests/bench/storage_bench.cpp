// Storage throughput on a real SQLite file in $TMPDIR (WAL, synchronous=NORMAL):
//  * recording IMU samples in batches of 10,000 (one transaction each) — target
//    >= 200,000 samples/s, 1000x the 200 Hz of one IMU, so the recorder keeps up with
//    several platforms and a replay faster than real time;
//  * reading back one hour at 200 Hz (720,000 samples) of one mission, streamed;
//  * storing and reading a one-hour trajectory (720,000 epochs) as one solution.
// Throughputs are printed as samples_per_s / rows_per_s / epochs_per_s.
#include "storage/database.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "storage/sample_writer.hpp"
#include "storage/solution_repo.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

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
    SolutionRow summary;
    summary.mission_id = b.mission();
    int64_t epochs = 0;
    for (auto _ : state) {
        int64_t i = 0;
        solutions.store(summary,
                        [&](TrajectoryEpochRow &e) {
                            if (i == kHourAt200Hz) {
                                return false;
                            }
                            e = epoch(i++);
                            return true;
                        },
                        {}, {});
        epochs += i;
    }
    state.counters["epochs_per_s"] = benchmark::Counter(static_cast<double>(epochs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SolutionStoreHour)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_SolutionReadHour(benchmark::State &state) {
    BenchDb b;
    SolutionRepo solutions(b.db());
    SolutionRow summary;
    summary.mission_id = b.mission();
    int64_t i = 0;
    const int64_t id = solutions.store(summary,
                                       [&](TrajectoryEpochRow &e) {
                                           if (i == kHourAt200Hz) {
                                               return false;
                                           }
                                           e = epoch(i++);
                                           return true;
                                       },
                                       {}, {});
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
