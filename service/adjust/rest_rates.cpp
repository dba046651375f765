#include "service/adjust/rest_rates.hpp"

#include "service/nav/wgs84.hpp"

#include <algorithm>
#include <cmath>

namespace geotraj::adjust {

namespace {

constexpr double kEarthRateMisfit = 0.2 * nav::wgs84::kOmegaIe;

} // namespace

RestMeans rest_means(std::span<const nav::ImuSample> imu, const std::vector<TimeSpan> &spans) {
    RestMeans r;
    Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dth = dv, sw2 = dv;
    int64_t n = 0;
    for (const TimeSpan &span : spans) {
        auto it = std::upper_bound(imu.begin(), imu.end(), span.begin_utime,
                                   [](int64_t t, const nav::ImuSample &s) { return t < s.utime; });
        for (; it != imu.end() && it->utime <= span.end_utime; ++it) {
            dv += it->dvel_b;
            dth += it->dtheta_b;
            sw2 += (it->dtheta_b / it->dt_s).cwiseAbs2();
            r.duration_s += it->dt_s;
            ++n;
        }
    }
    if (n < 2 || r.duration_s <= 0.0) {
        return RestMeans{};
    }
    r.f_b = dv / r.duration_s;
    r.w_b = dth / r.duration_s;
    const double nd = static_cast<double>(n);
    r.w_std_radps = std::sqrt(((sw2 / nd - r.w_b.cwiseAbs2()).cwiseMax(0.0) / nd).sum());
    return r;
}

bool shows_earth_rate(const RestMeans &rest, double lat_rad) {
    const Eigen::Vector3d up = rest.f_b.normalized(); // at rest the specific force points up
    const double vertical = rest.w_b.dot(up);
    const double horizontal = (rest.w_b - vertical * up).norm();
    const double misfit = std::max(std::abs(vertical - nav::wgs84::kOmegaIe * std::sin(lat_rad)),
                                   std::abs(horizontal - nav::wgs84::kOmegaIe * std::cos(lat_rad)));
    return misfit <= kEarthRateMisfit + 3.0 * rest.w_std_radps;
}

Eigen::Vector3d gyro_bias_at_rest(const RestMeans &rest, double lat_rad) {
    const Eigen::Vector3d up = rest.f_b.normalized();
    return rest.w_b - nav::wgs84::kOmegaIe * std::sin(lat_rad) * up;
}

std::optional<Eigen::Vector3d> poor_gyro_bias_at_rest(std::span<const nav::ImuSample> imu,
                                                      const std::vector<TimeSpan> &periods, double lat_rad) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double duration_s = 0.0;
    for (const TimeSpan &p : periods) {
        const RestMeans rest = rest_means(imu, {p});
        if (rest.duration_s <= 0.0) {
            continue;
        }
        if (shows_earth_rate(rest, lat_rad)) {
            return std::nullopt;
        }
        sum += rest.duration_s * gyro_bias_at_rest(rest, lat_rad);
        duration_s += rest.duration_s;
    }
    if (duration_s <= 0.0) {
        return std::nullopt;
    }
    return sum / duration_s;
}

} // namespace geotraj::adjust
