// Long flights at 400 Hz through the whole chain (prints figures; no pass/fail), each case a
// simulated navigation-grade survey of 6 lines an hour (geotraj simulate):
//  (a) `geotraj adjust` of the flight's KF-GINS text files, the trajectory written as CSV:
//      wall and CPU time, peak RSS of the process, and bytes of peak RSS per IMU sample; the
//      engine's own split of its time (the summary's processing-time line);
//  (b) geotrajd: the flight's LCM log replayed by lcm-logplayer at --speed (default 50: 20,000
//      messages/s at 400 Hz, within the lossless ingest rate) into a geotrajd with its worker,
//      the job started by the CLOSE: the IMU samples stored, the job's time (solution_t), the
//      latency from the end of the replay to the published solution, geotrajd's peak RSS and
//      the database's bytes per stored IMU sample.
// Linear cost shows as constant time and bytes per sample across the cases.
//
// (b) uses multicast and must run in its own network namespace, like the LCM tests:
//     tests/service/in_netns.sh build/tests/bench/long_flight_bench [--hours 1,2,4] [--speed 50] [--skip-daemon]
// --hours 8 runs the 8-hour case (about 7 GB of text files in the temporary folder).
#include "../service/replay_util.hpp"
#include "../support/temp_dir.hpp"
#include "bench_process.hpp"
#include "bench_service.hpp"

#include <geotraj/solution_t.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace geotraj::service_test;
using namespace geotraj::bench;

constexpr int kImuRateHz = 400;

struct Options {
    std::vector<double> hours{1.0, 2.0, 4.0};
    double speed = 50.0;
    bool daemon = true;
};

void adjust_case(const std::filesystem::path &dir, double hours) {
    const std::string exe = GEOTRAJ_EXE;
    const std::filesystem::path files = dir / "kfgins";
    const double duration_s = hours * 3600.0;
    const Measured sim =
        run_measured({exe, "simulate", "--preset", "navigation", "--duration", std::to_string(duration_s), "--lines",
                      std::to_string(std::lround(6 * hours)), "--imu-rate", std::to_string(kImuRateHz), "--seed", "1",
                      "--out", (dir / "flight.lcm").string(), "--kfgins", files.string()},
                     (dir / "simulate.txt").string());
    if (sim.exit_code != 0) {
        throw std::runtime_error("geotraj simulate failed (" + (dir / "simulate.txt").string() + ")");
    }
    std::filesystem::remove(dir / "flight.lcm");
    std::filesystem::remove(files / "truth.nav");
    const std::string out = (dir / "adjust.txt").string();
    const Measured m = run_measured({exe, "adjust", "--imu", (files / "imu.txt").string(), "--gnss",
                                     (files / "gnss.txt").string(), "--out", (dir / "trajectory.csv").string()},
                                    out);
    const double samples = duration_s * kImuRateHz;
    std::printf("    %5.1f h %10.0f %8s %9.1f %9.1f %9.0f %10.0f   %s\n", hours, samples,
                m.exit_code == 0 ? "ok" : "FAILED", m.wall_s, m.cpu_s, m.peak_rss_mib,
                m.peak_rss_mib * 1024.0 * 1024.0 / samples, line_starting(out, "processing time").c_str());
    std::fflush(stdout);
    std::filesystem::remove_all(files);
    std::filesystem::remove(dir / "trajectory.csv");
}

void daemon_case(const std::filesystem::path &dir, double hours, double speed) {
    FlightOptions fo;
    fo.mission = "long-" + std::to_string(std::lround(hours * 10));
    fo.source = "D-LONG";
    fo.duration_s = hours * 3600.0;
    fo.lines = static_cast<int>(std::lround(6 * hours));
    fo.imu_rate_hz = kImuRateHz;
    const SimulatedFlight flight = simulate_flight(GEOTRAJ_EXE, dir, fo);
    std::filesystem::remove(flight.truth_path);
    Service service(dir, fo.mission, true);
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    const auto t0 = Clock::now();
    auto player = start_logplayer(LCM_LOGPLAYER_PATH, flight.log_path, speed, kLcmUrl, (dir / "player.log").string());
    const int code = player->wait();
    const double replay_s = seconds_since(t0);
    const auto t_close = Clock::now(); // the CLOSE is the log's last message
    const bool solved = wait_until([&] { return solutions.size() == 1; }, std::chrono::hours(2));
    const double latency_s = seconds_since(t_close);
    const geotraj::status_t st = service.status();
    const double rss = peak_rss_mib(std::to_string(service.pid()));
    const double db_bytes = static_cast<double>(std::filesystem::file_size(service.db()));
    const double samples = static_cast<double>(flight.counts.imu);
    if (!solved) {
        std::printf("    %5.1f h: no solution_t within 2 h of the CLOSE\n", hours);
        return;
    }
    const geotraj::solution_t s = solutions.messages()[0];
    std::printf("    %5.1f h %10.0f %10lld %7.1f (exit %d) %9.1f %10.1f %9.0f %9.0f %8.0f  %s\n", hours, samples,
                static_cast<long long>(st.imu_stored), replay_s, code, s.processing_time_s, latency_s, rss,
                rss * 1024.0 * 1024.0 / samples, db_bytes / samples,
                s.status == geotraj::solution_t::STATUS_OK ? "ok" : s.message.c_str());
    std::fflush(stdout);
    std::filesystem::remove(flight.log_path);
}

std::vector<double> parse_hours(const std::string &list) {
    std::vector<double> out;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
        out.push_back(std::atof(item.c_str()));
    }
    return out;
}

} // namespace

int main(int argc, char **argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string key = argv[i];
        if (key == "--hours" && i + 1 < argc) {
            o.hours = parse_hours(argv[++i]);
        } else if (key == "--speed" && i + 1 < argc) {
            o.speed = std::atof(argv[++i]);
        } else if (key == "--skip-daemon") {
            o.daemon = false;
        } else {
            std::fprintf(stderr, "usage: long_flight_bench [--hours 1,2,4] [--speed 50] [--skip-daemon]\n");
            return 2;
        }
    }
    try {
        std::printf("(a) geotraj adjust, %d Hz, KF-GINS text files in, CSV out (%u hardware threads):\n", kImuRateHz,
                    std::thread::hardware_concurrency());
        std::printf("    %7s %10s %8s %9s %9s %9s %10s   %s\n", "flight", "samples", "result", "wall_s", "cpu_s",
                    "peak_MiB", "B/sample", "engine");
        for (double h : o.hours) {
            const TempDir dir;
            adjust_case(dir.path(), h);
        }
        if (o.daemon) {
            std::printf("\n(b) geotrajd: lcm-logplayer -s %.0f into the recorder, then the job:\n", o.speed);
            std::printf("    %7s %10s %10s %16s %9s %10s %9s %9s %8s\n", "flight", "samples", "stored", "replay_s",
                        "job_s", "latency_s", "peak_MiB", "B/sample", "db_B/s");
            for (double h : o.hours) {
                const TempDir dir;
                daemon_case(dir.path(), h, o.speed);
            }
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "long_flight_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
