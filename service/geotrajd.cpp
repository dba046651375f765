// geotrajd: the geotraj recording and processing service.
//
//     geotrajd --config FILE [--db FILE] [--lcm-url URL]
//
// Reads the YAML config (every key has a default, deploy/geotrajd.yaml lists them), checks
// the database file's integrity, re-queues jobs a crash left running, resumes the missions
// still recording, records and processes closed missions (worker) until SIGINT/SIGTERM;
// publishes status_t at 1 Hz. On a signal it stops receiving, commits what it holds,
// cancels a job in progress (queued again with nothing of it stored; one already storing its
// solution finishes that transaction) and exits 0.
#include "service/daemon_config.hpp"
#include "service/recorder/recorder.hpp"
#include "service/recorder/recorder_config.hpp"
#include "service/recorder/status_message.hpp"
#include "service/worker/worker.hpp"
#include "service/worker/worker_config.hpp"
#include "storage/clock.hpp"
#include "storage/database.hpp"
#include "storage/job_queue.hpp"
#include "storage/solution_repo.hpp"

#include <geotraj/channels.hpp>
#include <geotraj/status_t.hpp>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using geotraj::service::DaemonConfig;
using geotraj::service::engine_config;
using geotraj::service::load_config;

void setup_logging(const DaemonConfig &c) {
    std::vector<spdlog::sink_ptr> sinks;
    sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
    if (!c.log_file.empty()) {
        sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(c.log_file));
    }
    auto logger = std::make_shared<spdlog::logger>("geotrajd", sinks.begin(), sinks.end());
    const auto level = spdlog::level::from_str(c.log_level);
    if (level == spdlog::level::off && c.log_level != "off") {
        throw std::runtime_error("unknown log level '" + c.log_level +
                                 "' (trace, debug, info, warning, error, critical, off)");
    }
    logger->set_level(level);
    logger->flush_on(spdlog::level::info);
    spdlog::set_default_logger(logger);
}

// ---- signals -------------------------------------------------------------------------

std::atomic<bool> g_stop{false}; // set by the signal handler only
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int) { g_stop.store(true); }

void install_signal_handlers() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

// ---- the service ---------------------------------------------------------------------

// Integrity check and crash recovery on the file, before anything records into it.
void prepare_database(const DaemonConfig &c) {
    const fs::path parent = fs::path(c.database).parent_path();
    if (!parent.empty() && !fs::exists(parent)) {
        throw std::runtime_error("the database directory '" + parent.string() + "' does not exist");
    }
    geotraj::storage::Database db(c.database);
    const geotraj::storage::IntegrityReport report = db.quick_check();
    if (!report.ok) {
        throw std::runtime_error("database '" + c.database + "' failed its integrity check: " + report.message);
    }
    const int64_t requeued = geotraj::storage::JobQueue(db).requeue_running();
    if (requeued > 0) {
        spdlog::warn("{} job(s) left running by the previous run queued again", requeued);
    }
    const int64_t drafts = geotraj::storage::SolutionRepo(db).discard_drafts();
    if (drafts > 0) {
        spdlog::warn("{} solution(s) left half-written by the previous run discarded", drafts);
    }
    spdlog::info("database {} (schema {}): integrity ok", c.database, db.schema_version());
}

int run(const DaemonConfig &c) {
    const auto started = std::chrono::steady_clock::now();
    engine_config(c); // refuse bad engine settings before recording anything
    prepare_database(c);

    lcm::LCM publisher(c.lcm_url);
    if (!publisher.good()) {
        throw std::runtime_error("cannot open LCM at '" + c.lcm_url + "'");
    }
    geotraj::recorder::Recorder recorder(c.lcm_url, c.database, c.recorder);
    geotraj::storage::Database status_db(c.database);
    geotraj::storage::JobQueue jobs(status_db);
    geotraj::worker::WorkerConfig worker_config;
    worker_config.engine = c.engine;
    worker_config.trajectory_channel = c.trajectory_channel;
    worker_config.solution_channel = c.solution_channel;
    worker_config.poll_interval = c.worker_poll_interval;
    geotraj::worker::Worker worker(c.lcm_url, c.database, worker_config);
    recorder.start();
    if (c.worker_enabled) {
        worker.start();
    }
    spdlog::info("geotrajd running: LCM {}, database {}", c.lcm_url, c.database);

    auto next_beat = std::chrono::steady_clock::now();
    while (!g_stop.load()) {
        const auto now = std::chrono::steady_clock::now();
        if (now >= next_beat) {
            next_beat = now + c.heartbeat_interval;
            try {
                const double uptime = std::chrono::duration<double>(now - started).count();
                const geotraj::status_t status = geotraj::recorder::to_status(recorder.stats(), jobs.counts(), uptime,
                                                                              geotraj::storage::system_clock_utime());
                publisher.publish(c.status_channel, &status);
            } catch (const std::exception &e) {
                spdlog::error("heartbeat failed: {}", e.what());
            }
        }
        std::this_thread::sleep_for(20ms);
    }
    spdlog::info("stop requested: committing and shutting down");
    worker.request_stop(); // a job in progress is cancelled and queued again
    recorder.stop();
    worker.stop();
    const auto s = recorder.stats();
    spdlog::info("geotrajd stopped: stored {} IMU samples and {} DGPS fixes this run", s.imu_stored, s.dgps_stored);
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    CLI::App app{"geotrajd: records IMU and DGPS over LCM into SQLite and processes closed missions"};
    std::string config_path;
    std::string db_override;
    std::string lcm_override;
    app.add_option("--config", config_path, "YAML config file (deploy/geotrajd.yaml); defaults for every key");
    app.add_option("--db", db_override, "SQLite database file (overrides 'database')");
    app.add_option("--lcm-url", lcm_override, "LCM URL (overrides 'lcm_url')");
    CLI11_PARSE(app, argc, argv);

    try {
        DaemonConfig config = load_config(config_path);
        if (!db_override.empty()) {
            config.database = db_override;
        }
        if (!lcm_override.empty()) {
            config.lcm_url = lcm_override;
        }
        setup_logging(config);
        install_signal_handlers();
        return run(config);
    } catch (const std::exception &e) {
        spdlog::critical("geotrajd: {}", e.what());
        return 1;
    }
}
