// A flight as an LCM log file that lcm-logplayer replays into geotrajd: mission OPEN, the IMU
// and DGPS samples as imu_t / dgps_t messages in time order (a fix before the IMU sample of
// the same time), CLOSE. Used by `geotraj simulate` and `geotraj import kfgins`.
#pragma once

#include "service/nav/dgps_fix.hpp"
#include "service/nav/imu_sample.hpp"

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace geotraj::client {

struct FlightLogHeader {
    std::string mission;
    std::string source;                                        // the platform
    std::vector<std::pair<std::string, std::string>> settings; // sent with OPEN, e.g. {"lever_arm_m", "0.1,0,-1"}
};

// The messages as geotrajd's recorder reads them: degrees for lat/lon (dgps_t), radians and
// m/s increments (imu_t), seq counting from 0 per kind.
imu_t imu_message(const nav::ImuSample &s, int64_t seq, const std::string &source);
dgps_t dgps_message(const nav::DgpsFix &f, int64_t seq, const std::string &source);

struct FlightLogCounts {
    int64_t events = 0;
    int64_t open_utime = 0;  // the start of the first IMU interval or the first fix, if earlier
    int64_t close_utime = 0; // the last sample
};

// Writes the log (temporary name, renamed when complete) with a progress bar on a terminal.
// imu and fixes each in increasing time. Throws std::runtime_error "cannot write PATH: reason".
FlightLogCounts write_flight_log(const std::string &path, const FlightLogHeader &header,
                                 const std::vector<nav::ImuSample> &imu, const std::vector<nav::DgpsFix> &fixes,
                                 const std::string &progress_label);

} // namespace geotraj::client
