#include "service/adjust/static_periods.hpp"

#include "service/adjust/dgps_track.hpp"
#include "service/adjust/statistics.hpp"
#include "service/nav/time.hpp"
#include "service/nav/wgs84.hpp"

#include <algorithm>
#include <cmath>

namespace geotraj::adjust {

namespace {

constexpr double kWindow_s = 1.0;
constexpr double kStillSpeed_mps = 0.2;
constexpr double kMargin_s = 1.0; // DGPS fixes this far around a window must be still too
constexpr double kAlpha = 0.001;  // of the scatter's F test
constexpr int kMinWindows = 2;

struct Window {
    std::size_t begin = 0, end = 0;                      // samples [begin, end)
    double rate_scatter = 0.0;                           // sum of the per-axis variances of w_ib^b, (rad/s)^2
    double force_scatter = 0.0;                          // sum of the per-axis variances of f^b, (m/s^2)^2
    Eigen::Vector3d mean_rate = Eigen::Vector3d::Zero(); // rad/s
    bool still_track = false;                            // test 1
};

Window measure(std::span<const nav::ImuSample> imu, std::size_t begin, std::size_t end) {
    Window w;
    w.begin = begin;
    w.end = end;
    const double n = static_cast<double>(end - begin);
    Eigen::Vector3d sw = Eigen::Vector3d::Zero(), sf = sw, sw2 = sw, sf2 = sw;
    for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3d rate = imu[i].dtheta_b / imu[i].dt_s, force = imu[i].dvel_b / imu[i].dt_s;
        sw += rate;
        sf += force;
        sw2 += rate.cwiseAbs2();
        sf2 += force.cwiseAbs2();
    }
    const Eigen::Vector3d mean_w = sw / n;
    w.mean_rate = mean_w;
    w.rate_scatter = ((sw2 - n * mean_w.cwiseAbs2()) / (n - 1.0)).cwiseMax(0.0).sum();
    w.force_scatter = ((sf2 - sf.cwiseAbs2() / n) / (n - 1.0)).cwiseMax(0.0).sum();
    return w;
}

bool dgps_still(std::span<const nav::DgpsFix> dgps, int64_t begin, int64_t end) {
    const int64_t margin = nav::s_to_utime(kMargin_s);
    bool any = false;
    for (std::size_t j = fix_before(dgps, begin - margin); j < dgps.size() && dgps[j].utime <= end + margin; ++j) {
        if (dgps[j].utime < begin - margin) {
            continue;
        }
        if (dgps_velocity(dgps, dgps[j].utime).norm() >= kStillSpeed_mps) {
            return false;
        }
        any = true;
    }
    return any;
}

double median(std::vector<double> v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

} // namespace

std::vector<TimeSpan> find_static_periods(std::span<const nav::ImuSample> imu, std::span<const nav::DgpsFix> dgps,
                                          double gyro_bias_prior_radps) {
    std::vector<TimeSpan> periods;
    if (imu.size() < 3 || dgps.size() < 2) {
        return periods;
    }
    // windows of consecutive samples (a gap of the IMU data ends one), with test 1
    std::vector<Window> windows;
    const int64_t window_us = nav::s_to_utime(kWindow_s);
    for (std::size_t b = 0; b < imu.size();) {
        std::size_t e = b + 1;
        while (e < imu.size() && imu[e].utime - imu[b].utime < window_us &&
               imu[e].utime - imu[e - 1].utime <= nav::s_to_utime(2.5 * imu[e].dt_s)) {
            ++e;
        }
        if (e - b >= 3) {
            Window w = measure(imu, b, e);
            w.still_track = dgps_still(dgps, imu[b].utime - nav::s_to_utime(imu[b].dt_s), imu[e - 1].utime);
            windows.push_back(w);
        }
        b = e;
    }
    // the rest level: medians over the windows whose track is still
    std::vector<double> rate, force, wx, wy, wz;
    double dof = 0.0;
    for (const Window &w : windows) {
        if (w.still_track) {
            rate.push_back(w.rate_scatter);
            force.push_back(w.force_scatter);
            wx.push_back(w.mean_rate.x());
            wy.push_back(w.mean_rate.y());
            wz.push_back(w.mean_rate.z());
            dof += 3.0 * static_cast<double>(w.end - w.begin - 1);
        }
    }
    if (rate.empty()) {
        return periods;
    }
    const double rest_rate = median(rate), rest_force = median(force);
    const Eigen::Vector3d rest_mean_rate(median(wx), median(wy), median(wz));
    dof /= static_cast<double>(rate.size());
    // ln F ~ N(0, 2/v1 + 2/v2) with v1 = v2 = the windows' degrees of freedom
    const double limit = std::exp(normal_quantile(1.0 - kAlpha) * std::sqrt(4.0 / dof));
    auto is_static = [&](const Window &w) {
        const double n = static_cast<double>(w.end - w.begin);
        // the earth rate in another attitude, the bias's drift, the mean's own noise
        const double turn_limit =
            2.0 * nav::wgs84::kOmegaIe + 3.0 * gyro_bias_prior_radps + 3.0 * std::sqrt(w.rate_scatter / n);
        return w.still_track && (w.mean_rate - rest_mean_rate).norm() <= turn_limit &&
               w.rate_scatter <= limit * rest_rate && w.force_scatter <= limit * rest_force;
    };
    int run = 0;
    for (std::size_t k = 0; k <= windows.size(); ++k) {
        const bool still = k < windows.size() && is_static(windows[k]);
        const bool contiguous = k > 0 && k < windows.size() && windows[k].begin == windows[k - 1].end;
        if (still && (run == 0 || contiguous)) {
            ++run;
            continue;
        }
        if (run >= kMinWindows) {
            const Window &first = windows[k - static_cast<std::size_t>(run)], &last = windows[k - 1];
            periods.push_back(
                {imu[first.begin].utime - nav::s_to_utime(imu[first.begin].dt_s), imu[last.end - 1].utime});
        }
        run = still ? 1 : 0;
    }
    return periods;
}

const TimeSpan *period_at(const std::vector<TimeSpan> &periods, int64_t t) {
    const auto it = std::upper_bound(periods.begin(), periods.end(), t,
                                     [](int64_t v, const TimeSpan &p) { return v < p.begin_utime; });
    return it != periods.begin() && t <= (it - 1)->end_utime ? &*(it - 1) : nullptr;
}

bool in_periods(const std::vector<TimeSpan> &periods, int64_t t) { return period_at(periods, t) != nullptr; }

} // namespace geotraj::adjust
