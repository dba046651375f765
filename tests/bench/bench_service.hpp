// A geotrajd of its own for a benchmark: a config file and database in `dir`, started and
// waited for (its first heartbeat), stopped with SIGTERM at the end.
#pragma once

#include "../service/daemon_process.hpp"
#include "../service/service_test_util.hpp"

#include <geotraj/status_t.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace geotraj::service_test {

class Service {
    using Clock = std::chrono::steady_clock;

public:
    Service(const std::filesystem::path &dir, const std::string &name, bool worker)
        : db_(dir / (name + ".sqlite")), log_(dir / (name + ".log")) {
        const std::filesystem::path config = dir / (name + ".yaml");
        std::ofstream(config) << "lcm_url: \"" + kLcmUrl +
                                     "\"\n"
                                     "recorder:\n  heartbeat_s: 0.2\n  auto_close_s: 600\n"
                                     "worker:\n  enabled: " +
                                     (worker ? "true" : "false") + "\nlog:\n  level: warning\n";
        daemon_ = std::make_unique<DaemonProcess>(
            GEOTRAJD_PATH, std::vector<std::string>{"--config", config.string(), "--db", db_.string()}, log_.string());
        if (!wait_until([&] { return status_.latest().has_value(); }, std::chrono::seconds(10))) {
            throw std::runtime_error("geotrajd sent no heartbeat within 10 s (log " + log_.string() + ")");
        }
    }
    ~Service() { daemon_->stop(SIGTERM); }
    Service(const Service &) = delete;
    Service &operator=(const Service &) = delete;

    geotraj::status_t status() { return *status_.latest(); }
    pid_t pid() const { return daemon_->pid(); }
    const std::filesystem::path &db() const { return db_; }

    // Waits until the stored IMU count reaches `target` or stops growing for 2 s.
    geotraj::status_t settle(int64_t target) {
        int64_t last = -1;
        auto since = Clock::now();
        for (;;) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            const geotraj::status_t s = status();
            if (s.imu_stored >= target && s.queue_depth == 0) {
                return s;
            }
            if (s.imu_stored != last) {
                last = s.imu_stored;
                since = Clock::now();
            } else if (std::chrono::duration<double>(Clock::now() - since).count() > 2.0) {
                return s;
            }
        }
    }

private:
    std::filesystem::path db_;
    std::filesystem::path log_;
    StatusListener status_;
    std::unique_ptr<DaemonProcess> daemon_;
};

} // namespace geotraj::service_test
