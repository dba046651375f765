#include "client/trajectory/trajectory_interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geotraj::client {

namespace {

Eigen::Vector3d vec(const std::array<double, 3> &a) { return {a[0], a[1], a[2]}; }

// d(lat, lon, h)/dt from the NED velocity (Groves 2013 eq. 2.111).
Eigen::Vector3d geodetic_rate(const storage::TrajectoryEpochRow &e) {
    const nav::Radii r = nav::radii(e.lat_rad);
    return {e.vel_ned_mps[0] / (r.M_m + e.h_m), e.vel_ned_mps[1] / ((r.N_m + e.h_m) * std::cos(e.lat_rad)),
            -e.vel_ned_mps[2]};
}

Eigen::Quaterniond quat_of(const storage::TrajectoryEpochRow &e) {
    return nav::euler_to_quat({e.rpy_rad[0], e.rpy_rad[1], e.rpy_rad[2]});
}

} // namespace

InterpolatedPose pose_of(const storage::TrajectoryEpochRow &e) {
    InterpolatedPose p;
    p.utime = e.utime;
    p.pos = {e.lat_rad, e.lon_rad, e.h_m};
    p.vel_ned_mps = vec(e.vel_ned_mps);
    p.q_bn = quat_of(e);
    p.rpy = {e.rpy_rad[0], e.rpy_rad[1], nav::wrap_pi(e.rpy_rad[2])};
    p.std_pos_ned_m = vec(e.std_pos_ned_m);
    p.std_vel_ned_mps = vec(e.std_vel_ned_mps);
    p.std_rpy_rad = vec(e.std_rpy_rad);
    return p;
}

InterpolatedPose interpolate_between(const storage::TrajectoryEpochRow &a, const storage::TrajectoryEpochRow &b,
                                     int64_t utime) {
    if (!(a.utime < b.utime && a.utime <= utime && utime <= b.utime)) {
        throw std::invalid_argument("interpolate_between: utime must lie between two increasing epochs");
    }
    if (utime == a.utime) {
        return pose_of(a);
    }
    if (utime == b.utime) {
        return pose_of(b);
    }
    const double dt_s = static_cast<double>(b.utime - a.utime) * 1e-6;
    const double s = static_cast<double>(utime - a.utime) / static_cast<double>(b.utime - a.utime);

    // Cubic Hermite basis on [0, 1] (e.g. Burden & Faires, Numerical Analysis, sec. 3.4).
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s;
    const double h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
    // The longitude of b taken on the same side of the antimeridian as a.
    const Eigen::Vector3d p0(a.lat_rad, a.lon_rad, a.h_m);
    const Eigen::Vector3d p1(b.lat_rad, a.lon_rad + nav::wrap_pi(b.lon_rad - a.lon_rad), b.h_m);
    const Eigen::Vector3d p = h00 * p0 + h10 * dt_s * geodetic_rate(a) + h01 * p1 + h11 * dt_s * geodetic_rate(b);

    InterpolatedPose out;
    out.utime = utime;
    out.pos = {p.x(), nav::wrap_pi(p.y()), p.z()};
    out.vel_ned_mps = (1.0 - s) * vec(a.vel_ned_mps) + s * vec(b.vel_ned_mps);
    // Eigen's slerp takes the shorter arc (it flips the sign of one quaternion when their dot
    // product is negative).
    out.q_bn = quat_of(a).slerp(s, quat_of(b)).normalized();
    out.rpy = nav::quat_to_euler(out.q_bn);
    out.std_pos_ned_m = (1.0 - s) * vec(a.std_pos_ned_m) + s * vec(b.std_pos_ned_m);
    out.std_vel_ned_mps = (1.0 - s) * vec(a.std_vel_ned_mps) + s * vec(b.std_vel_ned_mps);
    out.std_rpy_rad = (1.0 - s) * vec(a.std_rpy_rad) + s * vec(b.std_rpy_rad);
    return out;
}

std::optional<InterpolatedPose> interpolate(std::span<const storage::TrajectoryEpochRow> epochs, int64_t utime) {
    if (epochs.empty() || utime < epochs.front().utime || utime > epochs.back().utime) {
        return std::nullopt;
    }
    // The first epoch after utime; the one before it is at or before utime.
    const auto after = std::upper_bound(epochs.begin(), epochs.end(), utime,
                                        [](int64_t t, const storage::TrajectoryEpochRow &e) { return t < e.utime; });
    const auto at_or_before = std::prev(after);
    if (at_or_before->utime == utime || after == epochs.end()) {
        return pose_of(*at_or_before);
    }
    return interpolate_between(*at_or_before, *after, utime);
}

} // namespace geotraj::client
