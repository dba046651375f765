// The engine on a 1-hour flight at 200 Hz (720,000 IMU samples, 3,600 DGPS fixes),
// bias+scale unknowns, the default arcs. Targets: <= 10 s wall time on the 2-core CI machine,
// <= 1 GiB peak memory. Prints the time per iteration, the split between the passes over the
// IMU data (mechanization of the lockstep copies) and forming/solving the normal equations.
#include "service/adjust/adjustment.hpp"
#include "service/sim/dgps_simulator.hpp"
#include "service/sim/imu_simulator.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cmath>

namespace {

using namespace geotraj;

struct Data {
    adjust::AdjustInput input;
};

const Data &one_hour_flight() {
    static const Data d = [] {
        sim::FlightPlan plan;
        plan.lines = 6;
        plan.duration_s = 3600.0;
        plan.line_length_m = (3600.0 - 5 * 70.0) / 6 * plan.speed_mps;
        const sim::ReferenceTrajectory traj(plan);
        sim::ImuSimConfig imu = sim::imu_preset("navigation");
        sim::DgpsSimConfig dgps;
        Data out;
        out.input.imu = sim::simulate_imu(traj, imu).samples;
        out.input.dgps = sim::simulate_dgps(traj, dgps).fixes;
        return out;
    }();
    return d;
}

void BM_AdjustOneHour200Hz(benchmark::State &state) {
    const Data &d = one_hour_flight();
    adjust::AdjustConfig cfg;
    cfg.sensor_errors = nav::ImuErrorSet::BiasScale;
    adjust::AdjustSummary s;
    for (auto _ : state) {
        const adjust::AdjustResult r = adjust::run_adjustment(d.input, cfg);
        s = r.summary;
        benchmark::DoNotOptimize(r.trajectory.data());
    }
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    state.counters["imu_samples"] = static_cast<double>(d.input.imu.size());
    state.counters["dgps_fixes"] = static_cast<double>(d.input.dgps.size());
    state.counters["iterations"] = s.iterations;
    state.counters["wall_s"] = s.processing_time_s;
    state.counters["s_per_iteration"] = s.mechanization_time_s / (s.iterations + 2); // + first pass, output pass
    state.counters["mechanization_share"] = s.mechanization_time_s / s.processing_time_s;
    state.counters["solve_share"] = s.solve_time_s / s.processing_time_s;
    state.counters["peak_rss_MiB"] = static_cast<double>(ru.ru_maxrss) / 1024.0;
    state.counters["smoother_s"] = s.smoother_time_s;
    state.counters["smoother_runs"] = s.smoother_runs;
    state.counters["noise_steps"] = s.noise_iterations;
}
BENCHMARK(BM_AdjustOneHour200Hz)->Unit(benchmark::kSecond)->Iterations(1);

} // namespace

BENCHMARK_MAIN();
