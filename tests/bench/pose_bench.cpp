// `geotraj pose` and `events` on a one-hour trajectory at 200 Hz (720,000 epochs) in a real
// SQLite file: opening the stored trajectory (first and last epoch by index look-ups), one
// pose read around T (client/trajectory/trajectory_reader.hpp), one exterior orientation, and, for
// comparison, reading the whole trajectory as a command that loaded it would.
#include "client/trajectory/exterior_orientation.hpp"
#include "client/trajectory/trajectory_reader.hpp"
#include "service/nav/time.hpp"
#include "storage/database.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

namespace {

using namespace geotraj;

constexpr int64_t kT0 = (2400 * nav::kSecondsPerWeek + 300'000) * nav::kMicrosPerSecond;
constexpr int64_t kEpochs = 720'000;
constexpr int64_t kStep = 5'000; // µs, 200 Hz

// One database with a one-hour solution, made once and removed at exit.
struct BenchDb {
    BenchDb() {
        std::string tmpl = (std::filesystem::temp_directory_path() / "geotraj_pose_bench_XXXXXX").string();
        if (mkdtemp(tmpl.data()) == nullptr) {
            std::abort();
        }
        dir = tmpl;
        db = std::make_unique<storage::Database>(dir / "bench.sqlite");
        solution.mission_id = storage::MissionRepo(*db).create("bench", "D-GEOT", kT0).id;
        int64_t i = 0;
        solution.id =
            storage::SolutionRepo(*db).store(solution,
                                             [&i](storage::TrajectoryEpochRow &e) {
                                                 if (i == kEpochs) {
                                                     return false;
                                                 }
                                                 const double t = static_cast<double>(i) * 5e-3;
                                                 e.utime = kT0 + i * kStep;
                                                 e.lat_rad = 0.85 + 1e-6 * t;
                                                 e.lon_rad = 0.16 + 1e-6 * std::sin(0.01 * t);
                                                 e.h_m = 1500.0;
                                                 e.vel_ned_mps = {60.0, 10.0, 0.0};
                                                 e.rpy_rad = {0.01, 0.02, std::remainder(0.01 * t, 2.0 * M_PI)};
                                                 e.std_pos_ned_m = {0.02, 0.02, 0.03};
                                                 e.std_rpy_rad = {1e-5, 1e-5, 3e-5};
                                                 ++i;
                                                 return true;
                                             },
                                             {}, {});
    }
    ~BenchDb() {
        db.reset();
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    std::filesystem::path dir;
    std::unique_ptr<storage::Database> db;
    storage::SolutionRow solution;
};

BenchDb &bench_db() {
    static BenchDb b;
    return b;
}

void BM_OpenTrajectory(benchmark::State &state) {
    BenchDb &b = bench_db();
    for (auto _ : state) {
        client::TrajectoryReader traj(*b.db, b.solution, "bench");
        benchmark::DoNotOptimize(traj.last_utime());
    }
}
BENCHMARK(BM_OpenTrajectory)->Unit(benchmark::kMicrosecond);

void BM_PoseAtRandomTimes(benchmark::State &state) {
    BenchDb &b = bench_db();
    client::TrajectoryReader traj(*b.db, b.solution, "bench");
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<int64_t> at(kT0, kT0 + (kEpochs - 1) * kStep);
    for (auto _ : state) {
        const std::optional<client::InterpolatedPose> p = traj.pose_at(at(rng));
        benchmark::DoNotOptimize(p);
    }
    state.counters["poses_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PoseAtRandomTimes)->Unit(benchmark::kMicrosecond);

void BM_ExteriorOrientation(benchmark::State &state) {
    const nav::Geodetic pos{0.85, 0.16, 1500.0};
    const Eigen::Quaterniond q = nav::euler_to_quat({0.01, 0.02, 1.0});
    client::SensorMount mount;
    mount.lever_arm_b_m = {0.3, -0.2, 1.1};
    mount.boresight = {0.01, -0.01, 0.02};
    for (auto _ : state) {
        benchmark::DoNotOptimize(client::exterior_orientation(pos, q, mount));
    }
}
BENCHMARK(BM_ExteriorOrientation);

void BM_ReadWholeTrajectory(benchmark::State &state) {
    BenchDb &b = bench_db();
    for (auto _ : state) {
        const std::vector<storage::TrajectoryEpochRow> all = storage::SolutionRepo(*b.db).epochs(b.solution.id);
        benchmark::DoNotOptimize(all.size());
    }
    state.counters["epochs_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations() * kEpochs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReadWholeTrajectory)->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace

BENCHMARK_MAIN();
