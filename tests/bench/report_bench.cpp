// `geotraj report` on a one-hour flight at 200 Hz (720,000 trajectory epochs, 3,601 DGPS
// epochs with 1 % outliers) processed by the worker's JobRunner into a real SQLite file:
// the time to read the solution and write the HTML, and the size of the file (target:
// below 2 MB, the plots are thinned to at most 4 points per pixel column). Printed as the
// counters html_bytes and epochs. With GEOTRAJ_REPORT_BENCH_OUT=FILE the report is kept there
// (to look at).
#include "client/report/html_report.hpp"
#include "client/report/report_data.hpp"
#include "storage/database.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "tests/support/processed_mission.hpp"
#include "tests/support/temp_dir.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace {

using namespace geotraj;

// The processed one-hour mission, made once.
struct HourMission {
    test::TempDir dir;
    std::unique_ptr<storage::Database> db;
    storage::MissionSummary mission;
    storage::SolutionRow solution;

    HourMission() {
        sim::DgpsSimConfig dgps;
        dgps.outlier_fraction = 0.01;
        const test::Flight flight =
            test::simulate_flight(test::survey_plan(3600.0, 6), sim::imu_preset("bias-only"), dgps);
        db = std::make_unique<storage::Database>(dir.file("hour.sqlite"));
        const int64_t id = test::store_flight(*db, "hour", "P1", flight);
        test::run_queued_jobs(*db);
        mission = *storage::MissionRepo(*db).summary(id);
        const auto list = storage::SolutionRepo(*db).list(id);
        if (list.empty() || list.back().status != storage::SolutionStatus::Ok) {
            throw std::runtime_error("the one-hour flight was not solved");
        }
        solution = list.back();
    }
};

void BM_ReportOneHour(benchmark::State &state) {
    static HourMission m;
    std::size_t bytes = 0;
    for (auto _ : state) {
        const client::ReportData data = client::load_report_data(*m.db, m.mission, m.solution);
        const std::string html = client::render_html_report(data);
        bytes = html.size();
        benchmark::DoNotOptimize(html.data());
    }
    if (const char *out = std::getenv("GEOTRAJ_REPORT_BENCH_OUT")) {
        std::ofstream(out, std::ios::binary)
            << client::render_html_report(client::load_report_data(*m.db, m.mission, m.solution));
    }
    state.counters["html_bytes"] = static_cast<double>(bytes);
    state.counters["epochs"] = static_cast<double>(m.solution.trajectory_epochs);
    state.counters["dgps_rejected"] = static_cast<double>(m.solution.dgps_rejected);
}
BENCHMARK(BM_ReportOneHour)->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace

BENCHMARK_MAIN();
