// Child processes measured for the benchmarks that time whole programs (long_flight_bench,
// kf_gins_bench): wall time, CPU time and peak RSS of one run, read from wait4.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace geotraj::bench {

using Clock = std::chrono::steady_clock;

// Seconds from t0 to now (steady clock).
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A child process's figures: its exit code, wall time, CPU time (user + system) and peak RSS.
struct Measured {
    int exit_code = -1;
    double wall_s = 0.0;
    double cpu_s = 0.0;
    double peak_rss_mib = 0.0;
};

// Runs argv (argv[0] an absolute path) with stdout and stderr into `log`, measured by wait4.
inline Measured run_measured(const std::vector<std::string> &argv, const std::string &log) {
    std::fflush(stdout); // the child must not inherit unwritten output
    const auto t0 = Clock::now();
    const pid_t pid = fork();
    if (pid < 0) {
        throw std::runtime_error("fork failed");
    }
    if (pid == 0) {
        if (std::freopen(log.c_str(), "w", stdout) == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) {
            _exit(126);
        }
        std::vector<char *> args;
        for (const std::string &a : argv) {
            args.push_back(const_cast<char *>(a.c_str()));
        }
        args.push_back(nullptr);
        execv(args[0], args.data());
        _exit(127);
    }
    int status = 0;
    rusage ru{};
    if (wait4(pid, &status, 0, &ru) != pid) {
        throw std::runtime_error("wait4 failed");
    }
    Measured m;
    m.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    m.wall_s = seconds_since(t0);
    m.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    m.peak_rss_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;
    return m;
}

// The first line of `path` that starts with `prefix` ("" when none).
inline std::string line_starting(const std::string &path, const std::string &prefix) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(prefix, 0) == 0) {
            return line;
        }
    }
    return "";
}

// The peak resident set (VmHWM) of a running process ("self" or a pid), MiB; 0 when unknown.
inline double peak_rss_mib(const std::string &process) {
    std::ifstream in("/proc/" + process + "/status");
    std::string key;
    while (in >> key) {
        if (key == "VmHWM:") {
            double kib = 0.0;
            in >> kib;
            return kib / 1024.0;
        }
        in.ignore(1 << 20, '\n');
    }
    return 0.0;
}

} // namespace geotraj::bench
