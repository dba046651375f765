#include "service/adjust/alignment.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/adjust/dgps_track.hpp"
#include "service/adjust/rest_rates.hpp"
#include "service/adjust/unknowns.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/lever_arm.hpp"
#include "service/nav/time.hpp"
#include "service/nav/wgs84.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

namespace geotraj::adjust {

namespace {

// The static data used for levelling: at least this much, at most this much from t on, s.
constexpr double kMinStatic_s = 10.0;
constexpr double kMaxStatic_s = 120.0;
// The first motion gives the heading when the antenna's speed exceeds this, m/s.
constexpr double kMotionSpeed_mps = 1.0;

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

// The heading of the first motion after t: the DGPS track where the speed first exceeds
// kMotionSpeed_mps; none when the data do not move.
std::optional<double> first_motion_heading(std::span<const nav::DgpsFix> dgps, int64_t t) {
    for (std::size_t j = fix_before(dgps, t); j < dgps.size(); ++j) {
        const Eigen::Vector3d v = dgps_velocity(dgps, dgps[j].utime);
        if (dgps[j].utime >= t && std::hypot(v.x(), v.y()) > kMotionSpeed_mps) {
            return std::atan2(v.y(), v.x());
        }
    }
    return std::nullopt;
}

} // namespace

Alignment align_at(const std::vector<nav::ImuSample> &imu, std::span<const nav::DgpsFix> dgps,
                   const std::vector<TimeSpan> &static_periods, int64_t t, const Eigen::Vector3d &lever_arm_b) {
    if (dgps.empty()) {
        throw AdjustError("no DGPS fix to align the IMU data at " + format_gps_time(t));
    }
    Alignment out;
    out.state.utime = t;
    const Eigen::Vector3d vel = dgps_velocity(dgps, t);

    nav::Euler att;
    if (const TimeSpan *period = period_at(static_periods, t)) {
        // the static IMU data from t on
        const RestMeans rest =
            rest_means(imu, {TimeSpan{t, std::min(period->end_utime, t + nav::s_to_utime(kMaxStatic_s))}});
        if (rest.duration_s >= kMinStatic_s) {
            att = level_and_gyrocompass(rest.f_b, rest.w_b);
            if (shows_earth_rate(rest, dgps_position(dgps, t).lat_rad)) {
                out.method = "static leveling and gyrocompassing";
            } else if (const auto heading = first_motion_heading(dgps, period->end_utime)) {
                att.yaw_rad = *heading;
                out.method = "static leveling, heading from the first motion (the gyros cannot gyrocompass)";
            } else {
                out.method = "static leveling and gyrocompassing (poor gyros; no motion to take the heading from)";
            }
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
