// geotrajd as a child process of a test, and a listener for its status_t heartbeat.
#pragma once

#include "service_test_util.hpp"

#include <geotraj/status_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <csignal>
#include <fcntl.h>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace geotraj::service_test {

class DaemonProcess {
public:
    DaemonProcess(const std::string &binary, const std::vector<std::string> &args, const std::string &log_path) {
        pid_ = fork();
        if (pid_ < 0) {
            throw std::runtime_error("fork failed");
        }
        if (pid_ == 0) {
            const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
            if (fd >= 0) {
                dup2(fd, STDOUT_FILENO);
                dup2(fd, STDERR_FILENO);
            }
            std::vector<char *> argv;
            argv.push_back(const_cast<char *>(binary.c_str()));
            for (const std::string &a : args) {
                argv.push_back(const_cast<char *>(a.c_str()));
            }
            argv.push_back(nullptr);
            execv(binary.c_str(), argv.data());
            _exit(127);
        }
    }
    ~DaemonProcess() {
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    DaemonProcess(const DaemonProcess &) = delete;
    DaemonProcess &operator=(const DaemonProcess &) = delete;

    pid_t pid() const { return pid_; }

    // Sends `sig` and waits for the exit; returns the exit code, or 128 + signal number.
    int stop(int sig) {
        kill(pid_, sig);
        int status = 0;
        waitpid(pid_, &status, 0);
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }

    // Waits for the process to exit by itself; returns as stop() does.
    int wait() {
        int status = 0;
        waitpid(pid_, &status, 0);
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }

    // Whether the process is still running.
    bool running() {
        int status = 0;
        return waitpid(pid_, &status, WNOHANG) == 0;
    }

private:
    pid_t pid_ = -1;
};

class StatusListener {
public:
    StatusListener() : lcm_(kLcmUrl) {
        if (!lcm_.good()) {
            throw std::runtime_error("cannot open LCM at " + kLcmUrl);
        }
        lcm_.subscribe("GEOTRAJ_STATUS", &StatusListener::on_status, this);
        thread_ = std::thread([this] {
            while (!stop_) {
                lcm_.handleTimeout(20);
            }
        });
    }
    ~StatusListener() {
        stop_ = true;
        thread_.join();
    }
    StatusListener(const StatusListener &) = delete;
    StatusListener &operator=(const StatusListener &) = delete;

    std::optional<geotraj::status_t> latest() {
        std::lock_guard lock(mutex_);
        return latest_;
    }
    int64_t count() {
        std::lock_guard lock(mutex_);
        return count_;
    }
    void clear() {
        std::lock_guard lock(mutex_);
        latest_.reset();
    }

private:
    void on_status(const lcm::ReceiveBuffer *, const std::string &, const geotraj::status_t *msg) {
        std::lock_guard lock(mutex_);
        latest_ = *msg;
        ++count_;
    }

    lcm::LCM lcm_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    std::mutex mutex_;
    std::optional<geotraj::status_t> latest_;
    int64_t count_ = 0;
};

// Collects every message of one type on one channel.
template <class Message> class Collector {
public:
    explicit Collector(const std::string &channel) : lcm_(kLcmUrl) {
        if (!lcm_.good()) {
            throw std::runtime_error("cannot open LCM at " + kLcmUrl);
        }
        lcm_.subscribe(channel, &Collector::on_message, this)->setQueueCapacity(100'000);
        thread_ = std::thread([this] {
            while (!stop_) {
                lcm_.handleTimeout(20);
            }
        });
    }
    ~Collector() {
        stop_ = true;
        thread_.join();
    }
    Collector(const Collector &) = delete;
    Collector &operator=(const Collector &) = delete;

    std::vector<Message> messages() {
        std::lock_guard lock(mutex_);
        return messages_;
    }
    size_t size() {
        std::lock_guard lock(mutex_);
        return messages_.size();
    }

private:
    void on_message(const lcm::ReceiveBuffer *, const std::string &, const Message *msg) {
        std::lock_guard lock(mutex_);
        messages_.push_back(*msg);
    }

    lcm::LCM lcm_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    std::mutex mutex_;
    std::vector<Message> messages_;
};

} // namespace geotraj::service_test
