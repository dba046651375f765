// Helpers for the replay tests and the ingest benchmark: a flight simulated by `geotraj
// simulate` into an LCM log file, the log's message counts, a copy with glitched times,
// lcm-logplayer as a child process, and the accuracy of a stored solution against the
// simulator's truth (.nav file).
#pragma once

#include "client/formats/truth_nav.hpp"
#include "client/trajectory/stored_trajectory.hpp"
#include "client/trajectory/truth_comparison.hpp"
#include "daemon_process.hpp"
#include "storage/database.hpp"
#include "storage/solution_repo.hpp"

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace geotraj::service_test {

// Runs a shell command; its exit code, or -1 when it did not exit normally.
inline int run_command(const std::string &cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Messages of an LCM log file by channel.
struct LogCounts {
    int64_t imu = 0;
    int64_t dgps = 0;
    int64_t mission = 0;
    int64_t other = 0;
};

inline LogCounts count_log(const std::string &path) {
    lcm::LogFile log(path, "r");
    if (!log.good()) {
        throw std::runtime_error("cannot read the LCM log " + path);
    }
    LogCounts c;
    for (const lcm::LogEvent *ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
        if (ev->channel == "GEOTRAJ_IMU") {
            ++c.imu;
        } else if (ev->channel == "GEOTRAJ_DGPS") {
            ++c.dgps;
        } else if (ev->channel == "GEOTRAJ_MISSION") {
            ++c.mission;
        } else {
            ++c.other;
        }
    }
    return c;
}

struct SimulatedFlight {
    std::string mission;
    std::string source;
    std::string log_path;   // OPEN, IMU and DGPS in time order, CLOSE
    std::string truth_path; // KF-GINS .nav truth at every IMU epoch
    std::array<double, 3> lever_arm_m{};
    LogCounts counts;
};

struct FlightOptions {
    std::string mission;
    std::string source;
    uint64_t seed = 1;
    double duration_s = 600.0;
    int lines = 3;
    std::string preset = "navigation";
    std::array<double, 3> lever_arm_m{0.1, -0.2, -1.0}; // body FRD, sent as the mission's setting
    int imu_rate_hz = 200;
};

// Writes the flight into `dir` with the geotraj executable; throws when simulate fails.
inline SimulatedFlight simulate_flight(const std::string &geotraj_exe, const std::filesystem::path &dir,
                                       const FlightOptions &o) {
    SimulatedFlight f;
    f.mission = o.mission;
    f.source = o.source;
    f.log_path = (dir / (o.mission + ".lcmlog")).string();
    f.truth_path = (dir / (o.mission + ".nav")).string();
    f.lever_arm_m = o.lever_arm_m;
    char lever_arm[96];
    std::snprintf(lever_arm, sizeof lever_arm, "%.6f,%.6f,%.6f", o.lever_arm_m[0], o.lever_arm_m[1], o.lever_arm_m[2]);
    const std::string cmd =
        geotraj_exe + " simulate --preset " + o.preset + " --duration " + std::to_string(o.duration_s) +
        " --imu-rate " + std::to_string(o.imu_rate_hz) + " --lines " + std::to_string(o.lines) + " --seed " +
        std::to_string(o.seed) + " --mission " + o.mission + " --source " + o.source + " --lever-arm " + lever_arm +
        " --out " + f.log_path + " --truth " + f.truth_path + " > " + (dir / (o.mission + ".simulate.txt")).string();
    if (run_command(cmd) != 0) {
        throw std::runtime_error("geotraj simulate failed: " + cmd);
    }
    f.counts = count_log(f.log_path);
    return f;
}

// A copy of the flight's log in which the IMU message number `imu_index` and the DGPS fix number
// `dgps_index` (counted from 0 on their channels) carry their utime plus the given shift (a clock
// glitch); every message keeps its place and its log time stamp. The copy's counts are the
// original's.
inline SimulatedFlight with_glitched_times(const SimulatedFlight &f, const std::filesystem::path &dir,
                                           int64_t imu_index, int64_t imu_shift_us, int64_t dgps_index,
                                           int64_t dgps_shift_us) {
    SimulatedFlight out = f;
    out.log_path = (dir / (f.mission + "-glitched.lcmlog")).string();
    lcm::LogFile in(f.log_path, "r");
    lcm::LogFile copy(out.log_path, "w");
    if (!in.good() || !copy.good()) {
        throw std::runtime_error("cannot copy the LCM log " + f.log_path + " to " + out.log_path);
    }
    int64_t imu = 0, dgps = 0;
    for (const lcm::LogEvent *ev = in.readNextEvent(); ev != nullptr; ev = in.readNextEvent()) {
        lcm::LogEvent event = *ev;
        std::vector<uint8_t> bytes(static_cast<const uint8_t *>(ev->data),
                                   static_cast<const uint8_t *>(ev->data) + ev->datalen);
        const auto shift = [&](auto msg, int64_t add_us) {
            if (msg.decode(bytes.data(), 0, static_cast<int>(bytes.size())) < 0) {
                throw std::runtime_error("undecodable message on " + ev->channel + " in " + f.log_path);
            }
            msg.utime += add_us;
            bytes.assign(static_cast<size_t>(msg.getEncodedSize()), 0);
            msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        };
        if (ev->channel == "GEOTRAJ_IMU" && imu++ == imu_index) {
            shift(geotraj::imu_t{}, imu_shift_us);
        } else if (ev->channel == "GEOTRAJ_DGPS" && dgps++ == dgps_index) {
            shift(geotraj::dgps_t{}, dgps_shift_us);
        }
        event.data = bytes.data();
        event.datalen = static_cast<int32_t>(bytes.size());
        if (copy.writeEvent(&event) != 0) {
            throw std::runtime_error("cannot write " + out.log_path);
        }
    }
    return out;
}

// lcm-logplayer replaying a log at `speed` on `url`, as a child process.
inline std::unique_ptr<DaemonProcess> start_logplayer(const std::string &logplayer, const std::string &log_path,
                                                      double speed, const std::string &url,
                                                      const std::string &output_path) {
    if (!std::filesystem::exists(logplayer)) {
        throw std::runtime_error("lcm-logplayer not found at '" + logplayer + "' (Debian package liblcm-bin)");
    }
    return std::make_unique<DaemonProcess>(
        logplayer, std::vector<std::string>{"-s", std::to_string(speed), "-l", url, log_path}, output_path);
}

// The stored solution against the simulator's truth file.
inline client::TruthComparison solution_accuracy(storage::Database &db, int64_t solution_id,
                                                 const std::string &truth_path) {
    const std::vector<nav::NavState> truth = client::read_truth_nav(truth_path, 0); // the file's own weeks
    return client::compare_to_truth(truth, client::to_trajectory(storage::SolutionRepo(db).epochs(solution_id)));
}

} // namespace geotraj::service_test
