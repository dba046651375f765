#include "service/adjust/dgps_track.hpp"

#include "service/adjust/unknowns.hpp"

#include <algorithm>

namespace geotraj::adjust {

std::size_t fix_before(std::span<const nav::DgpsFix> dgps, int64_t t) {
    const auto it =
        std::upper_bound(dgps.begin(), dgps.end(), t, [](int64_t v, const nav::DgpsFix &f) { return v < f.utime; });
    return it == dgps.begin() ? 0 : static_cast<std::size_t>(it - dgps.begin() - 1);
}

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

} // namespace geotraj::adjust
