// Ingest benchmark of geotrajd over loopback multicast (prints figures; no pass/fail):
//  (0) the ceiling of LCM itself on this machine: the same publisher into a bare subscriber
//      (one lcm::LCM handling imu_t, decoding and counting, nothing else), stepping the rate
//      up; the highest rate at which every message sent arrives.
//  (a) sustained ingest: one publisher sends imu_t at a fixed rate for --seconds (30) into a
//      running geotrajd, stepping the rate up; a step is lossless when every sample sent is
//      committed to SQLite. Reports the highest lossless rate against the target: 40,000
//      messages/s (100x a 400 Hz IMU) or the ceiling of (0), whichever is lower.
//  (b) the loss at `lcm-logplayer -s 0` (as fast as it can) of a simulated 10-minute 200 Hz
//      flight (geotraj simulate).
//  (c) the latency from the flight's CLOSE (the log's last message, replayed at -s 20) to
//      the published solution_t.
//
// It uses multicast and must run in its own network namespace, like the LCM tests:
//     tests/service/in_netns.sh build/tests/bench/ingest_bench [--seconds S] [--max-rate R]
#include "../service/daemon_process.hpp"
#include "../service/replay_util.hpp"
#include "../service/service_test_util.hpp"
#include "bench_service.hpp"
#include "service/recorder/recorder_config.hpp"

#include <geotraj/solution_t.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using namespace geotraj::service_test;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Options {
    double seconds = 30.0;
    int max_rate = 200'000;
};

struct StepResult {
    double rate_sent = 0.0; // messages/s actually achieved
    int64_t sent = 0;
    int64_t received = 0;
    int64_t stored = 0;
    int64_t missing_by_seq = 0;
    int64_t queue_full = 0;
    int64_t rejected = 0; // by validation (should stay 0)
    bool lossless() const { return sent > 0 && stored == sent; }
};

constexpr int kTargetRate = 40'000;
constexpr std::array kRates = {5'000,  10'000, 20'000,  30'000,  40'000, 50'000,
                               60'000, 80'000, 100'000, 150'000, 200'000};

// Publishes `rate` imu_t per second for `seconds` from `source` (sequence 0, 1, ...): every
// 1 ms tick sends what the rate owes by then (a steady stream, not one burst). Returns the
// number sent and the rate achieved.
std::pair<int64_t, double> publish_steady(lcm::LCM &lcm, const std::string &source, int rate, double seconds) {
    const auto total = static_cast<int64_t>(rate * seconds);
    const auto t0 = Clock::now();
    int64_t i = 0;
    while (i < total) {
        const double elapsed = seconds_since(t0);
        const auto due = std::min<int64_t>(total, static_cast<int64_t>(elapsed * rate) + 1);
        for (; i < due; ++i) {
            geotraj::imu_t m = imu_msg(source, i);
            m.dtheta[0] = 1e-6 * static_cast<double>(i % 1000); // a plausible rate however long the step
            lcm.publish("GEOTRAJ_IMU", &m);
        }
        std::this_thread::sleep_until(t0 + std::chrono::microseconds(static_cast<int64_t>(elapsed * 1e6) + 1000));
    }
    return {total, static_cast<double>(total) / seconds_since(t0)};
}

// One rate step into a bare subscriber with geotrajd's queue capacity: how many arrive.
StepResult bare_step(int rate, double seconds) {
    lcm::LCM sub(kLcmUrl);
    std::atomic<int64_t> received{0};
    std::atomic<bool> stop{false};
    struct Counter {
        std::atomic<int64_t> *n;
        void on(const lcm::ReceiveBuffer *, const std::string &, const geotraj::imu_t *) { ++*n; }
    } counter{&received};
    lcm::Subscription *subscription = sub.subscribe("GEOTRAJ_IMU", &Counter::on, &counter);
    subscription->setQueueCapacity(geotraj::recorder::RecorderConfig{}.lcm_queue_capacity);
    std::thread receiver([&] {
        while (!stop) {
            sub.handleTimeout(50);
        }
    });
    lcm::LCM lcm(kLcmUrl);
    StepResult r;
    std::tie(r.sent, r.rate_sent) = publish_steady(lcm, "BARE-" + std::to_string(rate), rate, seconds);
    // Settled when nothing more arrives for half a second.
    for (int64_t last = -1; received != last;) {
        last = received;
        std::this_thread::sleep_for(500ms);
    }
    stop = true;
    receiver.join();
    r.received = r.stored = received;
    return r;
}

// The highest rate of kRates (up to max_rate) at which `step` is lossless; two lossy steps
// in a row end the search.
template <class Step> int highest_lossless(int max_rate, Step step) {
    int best = 0;
    int lossy_steps = 0;
    for (int rate : kRates) {
        if (rate > max_rate) {
            break;
        }
        if (step(rate)) {
            best = rate;
            lossy_steps = 0;
        } else if (++lossy_steps == 2) {
            break;
        }
    }
    return best;
}

int lcm_ceiling(const Options &o) {
    std::printf("(0) the LCM ceiling: the same publisher into a bare subscriber, %.0f s per step:\n", o.seconds);
    std::printf("    %10s %12s %10s %10s\n", "rate/s", "achieved/s", "sent", "received");
    const int best = highest_lossless(o.max_rate, [&](int rate) {
        const StepResult r = bare_step(rate, o.seconds);
        std::printf("    %10d %12.0f %10lld %10lld  %s\n", rate, r.rate_sent, static_cast<long long>(r.sent),
                    static_cast<long long>(r.received), r.lossless() ? "lossless" : "LOSS");
        std::fflush(stdout);
        return r.lossless();
    });
    std::printf("    highest lossless rate of LCM alone: %d messages/s\n\n", best);
    return best;
}

// One rate step into a fresh geotrajd: OPEN, `rate` imu_t per second for `seconds`, CLOSE.
StepResult ingest_step(const std::filesystem::path &dir, int rate, double seconds) {
    Service service(dir, "ingest-" + std::to_string(rate), false);
    lcm::LCM lcm(kLcmUrl);
    const std::string source = "BENCH-" + std::to_string(rate);
    const auto open = mission_msg("ingest-" + std::to_string(rate), source, geotraj::mission_t::OPEN);
    lcm.publish("GEOTRAJ_MISSION", &open);
    if (!wait_until([&] { return service.status().num_open == 1; }, 5s)) {
        throw std::runtime_error("the mission did not open");
    }
    StepResult r;
    std::tie(r.sent, r.rate_sent) = publish_steady(lcm, source, rate, seconds);
    const geotraj::status_t s = service.settle(r.sent);
    r.received = s.imu_received;
    r.stored = s.imu_stored;
    r.missing_by_seq = s.missing_by_seq;
    r.queue_full = s.rejected_queue_full;
    r.rejected = s.rejected_invalid + s.rejected_duplicate + s.rejected_conflicting + s.rejected_out_of_order +
                 s.rejected_implausible_time + s.rejected_undecodable + s.rejected_no_mission +
                 s.rejected_source_not_allowed + s.rejected_control_not_allowed;
    return r;
}

void sustained_ingest(const std::filesystem::path &dir, const Options &o, int ceiling) {
    std::printf("(a) sustained ingest, one publisher, %.0f s per step, into geotrajd -> SQLite:\n", o.seconds);
    std::printf("    %10s %12s %10s %10s %10s %9s %10s %9s\n", "rate/s", "achieved/s", "sent", "received", "stored",
                "missing", "queue full", "rejected");
    const int best = highest_lossless(o.max_rate, [&](int rate) {
        const StepResult r = ingest_step(dir, rate, o.seconds);
        std::printf("    %10d %12.0f %10lld %10lld %10lld %9lld %10lld %9lld  %s\n", rate, r.rate_sent,
                    static_cast<long long>(r.sent), static_cast<long long>(r.received),
                    static_cast<long long>(r.stored), static_cast<long long>(r.missing_by_seq),
                    static_cast<long long>(r.queue_full), static_cast<long long>(r.rejected),
                    r.lossless() ? "lossless" : "LOSS");
        std::fflush(stdout);
        return r.lossless();
    });
    const int target = std::min(kTargetRate, ceiling);
    std::printf("    highest lossless rate: %d IMU messages/s for %.0f s (target %d: %d or LCM's ceiling %d, "
                "whichever is lower) %s\n\n",
                best, o.seconds, target, kTargetRate, ceiling, best >= target ? "met" : "NOT MET");
}

void replay_as_fast_as_possible(const std::filesystem::path &dir, const SimulatedFlight &flight) {
    Service service(dir, "replay-fast", false);
    const auto t0 = Clock::now();
    auto player = start_logplayer(LCM_LOGPLAYER_PATH, flight.log_path, 0.0, kLcmUrl, (dir / "player.log").string());
    const int code = player->wait();
    const double replay_s = seconds_since(t0);
    const geotraj::status_t s = service.settle(flight.counts.imu);
    const int64_t sent = flight.counts.imu + flight.counts.dgps;
    const int64_t stored = s.imu_stored + s.dgps_stored;
    std::printf("(b) lcm-logplayer -s 0 of the 10-minute flight (exit %d): %lld messages in %.2f s (%.0f/s); "
                "received %lld IMU + %lld DGPS, stored %lld + %lld; lost %lld (%.2f %%), missing by seq %lld, "
                "queue full %lld\n\n",
                code, static_cast<long long>(sent), replay_s, static_cast<double>(sent) / replay_s,
                static_cast<long long>(s.imu_received), static_cast<long long>(s.dgps_received),
                static_cast<long long>(s.imu_stored), static_cast<long long>(s.dgps_stored),
                static_cast<long long>(sent - stored), 100.0 * static_cast<double>(sent - stored) / sent,
                static_cast<long long>(s.missing_by_seq), static_cast<long long>(s.rejected_queue_full));
}

void close_to_solution(const std::filesystem::path &dir, const SimulatedFlight &flight) {
    Service service(dir, "latency", true);
    Collector<geotraj::solution_t> solutions("GEOTRAJ_SOLUTION");
    auto player = start_logplayer(LCM_LOGPLAYER_PATH, flight.log_path, 20.0, kLcmUrl, (dir / "player.log").string());
    const int code = player->wait();
    const auto t_close = Clock::now(); // the CLOSE is the log's last message
    if (!wait_until([&] { return solutions.size() == 1; }, 300s)) {
        std::printf("(c) no solution_t within 300 s\n");
        return;
    }
    const double latency_s = seconds_since(t_close);
    const geotraj::solution_t s = solutions.messages()[0];
    std::printf("(c) CLOSE -> published solution_t of the 10-minute flight (replayed at -s 20, exit %d): %.2f s "
                "(engine %.2f s, %lld epochs in %d chunks, status %s)\n",
                code, latency_s, s.processing_time_s, static_cast<long long>(s.trajectory_epochs), s.chunk_count,
                s.status == geotraj::solution_t::STATUS_OK ? "ok" : s.message.c_str());
}

} // namespace

int main(int argc, char **argv) {
    Options o;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string key = argv[i];
        if (key == "--seconds") {
            o.seconds = std::atof(argv[i + 1]);
        } else if (key == "--max-rate") {
            o.max_rate = std::atoi(argv[i + 1]);
        } else {
            std::fprintf(stderr, "usage: ingest_bench [--seconds S] [--max-rate R]\n");
            return 2;
        }
    }
    try {
        const TempDir dir;
        const int ceiling = lcm_ceiling(o);
        sustained_ingest(dir.path(), o, ceiling);
        const SimulatedFlight flight = simulate_flight(GEOTRAJ_EXE, dir.path(), {"bench-10min", "D-BENCH", 5, 600.0});
        replay_as_fast_as_possible(dir.path(), flight);
        close_to_solution(dir.path(), flight);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "ingest_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
