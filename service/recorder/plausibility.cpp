#include "service/recorder/plausibility.hpp"

#include <cmath>
#include <string>

namespace geotraj::recorder {
namespace {

std::string out_of(const char *name, double value, double lo, double hi) {
    if (!std::isfinite(value)) {
        return std::string(name) + " is " + std::to_string(value);
    }
    if (value < lo || value > hi) {
        return std::string(name) + " = " + std::to_string(value) + " outside [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]";
    }
    return {};
}

std::string common(int64_t utime, int64_t seq, const std::string &source) {
    if (utime <= 0) {
        return "utime " + std::to_string(utime) + " is not positive";
    }
    if (seq < 0) {
        return "seq " + std::to_string(seq) + " is negative";
    }
    if (source.empty()) {
        return "empty source";
    }
    return {};
}

} // namespace

std::string implausible(const geotraj::imu_t &msg) {
    if (auto why = common(msg.utime, msg.seq, msg.source); !why.empty()) {
        return why;
    }
    if (auto why = out_of("dt", msg.dt, 0.0, 1.0); !why.empty() || msg.dt <= 0.0) {
        return why.empty() ? "dt is not positive" : why;
    }
    constexpr double kMaxRate = 50.0;   // rad/s
    constexpr double kMaxForce = 500.0; // m/s^2
    static constexpr const char *kTheta[] = {"dtheta[0]", "dtheta[1]", "dtheta[2]"};
    static constexpr const char *kVel[] = {"dvel[0]", "dvel[1]", "dvel[2]"};
    for (int i = 0; i < 3; ++i) {
        if (auto why = out_of(kTheta[i], msg.dtheta[i], -kMaxRate * msg.dt, kMaxRate * msg.dt); !why.empty()) {
            return why;
        }
        if (auto why = out_of(kVel[i], msg.dvel[i], -kMaxForce * msg.dt, kMaxForce * msg.dt); !why.empty()) {
            return why;
        }
    }
    return {};
}

std::string implausible(const geotraj::dgps_t &msg) {
    if (auto why = common(msg.utime, msg.seq, msg.source); !why.empty()) {
        return why;
    }
    if (auto why = out_of("lat_deg", msg.lat_deg, -90.0, 90.0); !why.empty()) {
        return why;
    }
    if (auto why = out_of("lon_deg", msg.lon_deg, -180.0, 360.0); !why.empty()) {
        return why;
    }
    if (auto why = out_of("height_m", msg.height_m, -1000.0, 100000.0); !why.empty()) {
        return why;
    }
    const double stds[] = {msg.std_n_m, msg.std_e_m, msg.std_d_m};
    static constexpr const char *kStd[] = {"std_n_m", "std_e_m", "std_d_m"};
    for (int i = 0; i < 3; ++i) {
        if (auto why = out_of(kStd[i], stds[i], 0.0, 1000.0); !why.empty() || stds[i] <= 0.0) {
            return why.empty() ? std::string(kStd[i]) + " is not positive" : why;
        }
    }
    if (msg.has_velocity) {
        static constexpr const char *kVel[] = {"vel_ned[0]", "vel_ned[1]", "vel_ned[2]"};
        static constexpr const char *kVelStd[] = {"std_vel_ned_mps[0]", "std_vel_ned_mps[1]", "std_vel_ned_mps[2]"};
        for (int i = 0; i < 3; ++i) {
            if (auto why = out_of(kVel[i], msg.vel_ned[i], -1000.0, 1000.0); !why.empty()) {
                return why;
            }
            const double s = msg.std_vel_ned_mps[i];
            if (auto why = out_of(kVelStd[i], s, 0.0, 100.0); !why.empty() || s <= 0.0) {
                return why.empty() ? std::string(kVelStd[i]) + " is not positive" : why;
            }
        }
    }
    if (msg.fix_type < geotraj::dgps_t::FIX_NONE || msg.fix_type > geotraj::dgps_t::FIX_FIXED) {
        return "fix_type " + std::to_string(msg.fix_type) + " outside 0..4";
    }
    if (msg.num_sats < 0) {
        return "num_sats " + std::to_string(msg.num_sats) + " is negative";
    }
    return {};
}

} // namespace geotraj::recorder
