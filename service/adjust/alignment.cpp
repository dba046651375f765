#include "service/adjust/alignment.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/adjust/unknowns.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/lever_arm.hpp"
#include "service/nav/time.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace geotraj::adjust {

namespace {

constexpr double kStaticSpeed_mps = 0.2;
constexpr double kMinStatic_s = 10.0;
constexpr double kMaxStatic_s = 120.0;

// Index of the last fix at or before t (0 if t precedes all).
std::size_t fix_before(std::span<const nav::DgpsFix> dgps, int64_t t) {
    const auto it =
        std::upper_bound(dgps.begin(), dgps.end(), t, [](int64_t v, const nav::DgpsFix &f) { return v < f.utime; });
    return it == dgps.begin() ? 0 : static_cast<std::size_t>(it - dgps.begin() - 1);
}

// Antenna position at t, linear between the bracketing fixes (clamped at the ends).
nav::Geodetic dgps_position(std::span<const nav::DgpsFix> dgps, int64_t t) {
    const std::size_t i = fix_before(dgps, t);
    if (i + 1 >= dgps.size() || t <= dgps[i].utime) {
        return dgps[i].pos;
    }
    const nav::DgpsFix &a = dgps[i], &b = dgps[i + 1];
    const double w = static_cast<double>(t - a.utime) / static_cast<double>(b.utime - a.utime);
    nav::Geodetic p;
    p.lat_rad = a.pos.lat_rad + w * (b.pos.lat_rad - a.pos.lat_rad);
    p.lon_rad = a.pos.lon_rad + w * (b.pos.lon_rad - a.pos.lon_rad);
    p.h_m = a.pos.h_m + w * (b.pos.h_m - a.pos.h_m);
    return p;
}

// Antenna velocity at t: the DGPS velocity where given, else the central difference of the
// positions one fix either side (first-order one-sided at the ends).
Eigen::Vector3d dgps_velocity(std::span<const nav::DgpsFix> dgps, int64_t t) {
    if (dgps.size() < 2) {
        return dgps.front().has_velocity ? dgps.front().vel_n : Eigen::Vector3d::Zero();
    }
    const std::size_t i = fix_before(dgps, t);
    if (dgps[i].has_velocity) {
        return dgps[i].vel_n;
    }
    const std::size_t lo = i == 0 ? 0 : i - 1;
    const std::size_t hi = std::min(i + 1, dgps.size() - 1);
    const std::size_t a = lo == hi ? hi - 1 : lo;
    const double dt = static_cast<double>(dgps[hi].utime - dgps[a].utime) * 1e-6;
    return position_difference_ned(dgps[hi].pos, dgps[a].pos) / dt;
}

// Static leveling and gyrocompassing from mean increments (Groves eq. 5.101-5.103).
nav::Euler level_and_gyrocompass(const Eigen::Vector3d &f_b, const Eigen::Vector3d &w_b) {
    nav::Euler e;
    e.roll_rad = std::atan2(-f_b.y(), -f_b.z());
    e.pitch_rad = std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z()));
    const double sr = std::sin(e.roll_rad), cr = std::cos(e.roll_rad);
    const double sp = std::sin(e.pitch_rad), cp = std::cos(e.pitch_rad);
    const double sin_yaw = -w_b.y() * cr + w_b.z() * sr;
    const double cos_yaw = w_b.x() * cp + w_b.y() * sr * sp + w_b.z() * cr * sp;
    e.yaw_rad = std::atan2(sin_yaw, cos_yaw);
    return e;
}

// True when the DGPS speed stays below the static threshold over [t, t + span].
bool static_over(std::span<const nav::DgpsFix> dgps, int64_t t, double span_s) {
    const int64_t end = t + nav::s_to_utime(span_s);
    for (std::size_t i = fix_before(dgps, t); i < dgps.size() && dgps[i].utime <= end; ++i) {
        if (dgps_velocity(dgps, dgps[i].utime).norm() > kStaticSpeed_mps) {
            return false;
        }
    }
    return dgps.back().utime >= end || dgps.size() >= 2;
}

} // namespace

Alignment align_at(const std::vector<nav::ImuSample> &imu, std::span<const nav::DgpsFix> dgps, int64_t t,
                   const Eigen::Vector3d &lever_arm_b) {
    if (dgps.empty()) {
        throw AdjustError("no DGPS fix to align the IMU data at " + format_gps_time(t));
    }
    Alignment out;
    out.state.utime = t;
    const Eigen::Vector3d vel = dgps_velocity(dgps, t);

    nav::Euler att;
    if (vel.norm() < kStaticSpeed_mps && static_over(dgps, t, kMinStatic_s)) {
        // Mean specific force and angular rate over the static IMU data from t on.
        Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dth = Eigen::Vector3d::Zero();
        double T = 0.0;
        const int64_t end = t + nav::s_to_utime(kMaxStatic_s);
        for (const auto &s : imu) {
            if (s.utime <= t) {
                continue;
            }
            if (s.utime > end || dgps_velocity(dgps, s.utime).norm() > kStaticSpeed_mps) {
                break;
            }
            dv += s.dvel_b;
            dth += s.dtheta_b;
            T += s.dt_s;
        }
        if (T >= kMinStatic_s) {
            att = level_and_gyrocompass(dv / T, dth / T);
            out.method = "static leveling and gyrocompassing";
        }
    }
    if (out.method.empty()) {
        // Flight path: heading from the track, pitch from the climb, roll from the turn rate.
        const double v_h = std::hypot(vel.x(), vel.y());
        att.yaw_rad = std::atan2(vel.y(), vel.x());
        att.pitch_rad = std::atan2(-vel.z(), std::max(v_h, 1e-3));
        const int64_t dt = nav::s_to_utime(1.0);
        const Eigen::Vector3d v1 = dgps_velocity(dgps, t - dt), v2 = dgps_velocity(dgps, t + dt);
        const double psi_rate = nav::wrap_pi(std::atan2(v2.y(), v2.x()) - std::atan2(v1.y(), v1.x())) / 2.0;
        att.roll_rad = v_h > 5.0 ? std::atan(v_h * psi_rate / nav::normal_gravity(dgps.front().pos.lat_rad, 0.0)) : 0.0;
        out.method = "flight path";
    }
    out.state.q_bn = nav::euler_to_quat(att);
    out.state.vel_n = vel;
    // Antenna to IMU centre: x_imu = x_ant - C_bn l_b.
    const nav::Geodetic antenna = dgps_position(dgps, t);
    out.state.pos = nav::offset_geodetic(antenna, -(out.state.q_bn.toRotationMatrix() * lever_arm_b));
    return out;
}

} // namespace geotraj::adjust
