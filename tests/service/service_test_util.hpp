// Helpers for the service tests: a temporary directory, message builders, a paced LCM
// publisher and waiting for a condition. The tests run in their own network namespace.
#pragma once

#include "tests/support/temp_dir.hpp"

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>
#include <geotraj/mission_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace geotraj::service_test {

inline const std::string kLcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

using TempDir = geotraj::test::TempDir;

inline constexpr int64_t kT0 = 1'400'000'000'000'000; // µs, GPS time scale
inline constexpr int64_t kImuPeriodUs = 5'000;        // 200 Hz

inline geotraj::imu_t imu_msg(const std::string &source, int64_t i) {
    geotraj::imu_t m;
    m.utime = kT0 + i * kImuPeriodUs;
    m.seq = i;
    m.source = source;
    m.dt = 0.005;
    m.dtheta[0] = 1e-6 * static_cast<double>(i);
    m.dtheta[1] = -2e-6;
    m.dtheta[2] = 3e-7;
    m.dvel[0] = 0.001;
    m.dvel[1] = -0.0004;
    m.dvel[2] = -0.049;
    return m;
}

// 1 Hz fixes at the IMU's time base.
inline geotraj::dgps_t dgps_msg(const std::string &source, int64_t i) {
    geotraj::dgps_t m;
    m.utime = kT0 + i * 1'000'000;
    m.seq = i;
    m.source = source;
    m.lat_deg = 48.0 + 1e-6 * static_cast<double>(i);
    m.lon_deg = 11.0;
    m.height_m = 600.0;
    m.std_n_m = 0.02;
    m.std_e_m = 0.02;
    m.std_d_m = 0.05;
    m.has_velocity = true;
    for (int k = 0; k < 3; ++k) {
        m.vel_ned[k] = 10.0 * k;
        m.std_vel_ned_mps[k] = 0.01;
    }
    m.fix_type = geotraj::dgps_t::FIX_FIXED;
    m.num_sats = 11;
    return m;
}

inline geotraj::mission_t mission_msg(const std::string &name, const std::string &source, int8_t action,
                                      int64_t utime = kT0) {
    geotraj::mission_t m;
    m.utime = utime;
    m.mission = name;
    m.source = source;
    m.action = action;
    m.num_settings = 0;
    return m;
}

// Publishes on the test URL, pausing after every `burst` messages so loopback never drops.
class Publisher {
public:
    Publisher() : lcm_(kLcmUrl) {
        if (!lcm_.good()) {
            throw std::runtime_error("cannot open LCM at " + kLcmUrl);
        }
    }
    template <class M> void send(const std::string &channel, const M &msg) {
        if (lcm_.publish(channel, &msg) != 0) {
            throw std::runtime_error("publish on " + channel + " failed");
        }
        pace();
    }
    void send_raw(const std::string &channel, const std::vector<uint8_t> &bytes) {
        if (lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0) {
            throw std::runtime_error("raw publish on " + channel + " failed");
        }
        pace();
    }
    lcm::LCM &lcm() { return lcm_; }

private:
    void pace() {
        if (++count_ % 20 == 0) {
            std::this_thread::sleep_for(std::chrono::microseconds(1000));
        }
    }
    lcm::LCM lcm_;
    int64_t count_ = 0;
};

// Polls cond every 10 ms until it holds or the timeout passes; returns whether it held.
inline bool wait_until(const std::function<bool()> &cond, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (cond()) {
            return true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return cond();
}

} // namespace geotraj::service_test
