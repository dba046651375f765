#include "client/trajectory/truth_comparison.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/adjust/unknowns.hpp"
#include "service/nav/attitude.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The solution between epochs a and b at fraction w in [0, 1].
nav::NavState interpolate(const nav::NavState &a, const nav::NavState &b, double w) {
    nav::NavState x;
    x.utime = a.utime;
    x.pos.lat_rad = a.pos.lat_rad + w * (b.pos.lat_rad - a.pos.lat_rad);
    x.pos.lon_rad = a.pos.lon_rad + w * nav::wrap_pi(b.pos.lon_rad - a.pos.lon_rad);
    x.pos.h_m = a.pos.h_m + w * (b.pos.h_m - a.pos.h_m);
    x.vel_n = a.vel_n + w * (b.vel_n - a.vel_n);
    x.q_bn = a.q_bn.slerp(w, b.q_bn);
    return x;
}

struct Accumulator {
    Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
    Eigen::Vector3d max_abs = Eigen::Vector3d::Zero();
    void add(const Eigen::Vector3d &e) {
        sum_sq += e.cwiseAbs2();
        max_abs = max_abs.cwiseMax(e.cwiseAbs());
    }
    Eigen::Vector3d rms(int64_t n) const { return (sum_sq / static_cast<double>(n)).cwiseSqrt(); }
};

} // namespace

TruthComparison compare_to_truth(const std::vector<nav::NavState> &truth,
                                 const std::vector<adjust::TrajectoryEpoch> &solution) {
    if (solution.empty()) {
        throw std::runtime_error("the solution has no epochs to compare with the truth");
    }
    TruthComparison c;
    Accumulator pos, vel, rpy;
    Eigen::Vector3d norm_sq = Eigen::Vector3d::Zero();
    int64_t norm_n = 0;
    std::size_t k = 0; // solution[k].utime <= t < solution[k + 1].utime
    for (const nav::NavState &t : truth) {
        if (t.utime < solution.front().state.utime || t.utime > solution.back().state.utime) {
            continue;
        }
        while (k + 1 < solution.size() && solution[k + 1].state.utime <= t.utime) {
            ++k;
        }
        const nav::NavState &a = solution[k].state;
        nav::NavState x = a;
        if (k + 1 < solution.size() && t.utime > a.utime) {
            const nav::NavState &b = solution[k + 1].state;
            x = interpolate(a, b, static_cast<double>(t.utime - a.utime) / static_cast<double>(b.utime - a.utime));
        }
        const Eigen::Vector3d dp = adjust::position_difference_ned(x.pos, t.pos);
        const Eigen::Vector3d dv = x.vel_n - t.vel_n;
        pos.add(dp);
        vel.add(dv);
        const nav::Euler ex = nav::quat_to_euler(x.q_bn);
        const nav::Euler et = nav::quat_to_euler(t.q_bn);
        const Eigen::Vector3d da(nav::wrap_pi(ex.roll_rad - et.roll_rad), nav::wrap_pi(ex.pitch_rad - et.pitch_rad),
                                 nav::wrap_pi(ex.yaw_rad - et.yaw_rad));
        rpy.add(da * kRadToDeg);
        const adjust::TrajectoryEpoch &s = solution[k];
        if (s.std_pos_ned_m.minCoeff() > 0.0 && s.std_vel_ned_mps.minCoeff() > 0.0 && s.std_rpy_rad.minCoeff() > 0.0) {
            norm_sq += Eigen::Vector3d(dp.cwiseQuotient(s.std_pos_ned_m).squaredNorm(),
                                       dv.cwiseQuotient(s.std_vel_ned_mps).squaredNorm(),
                                       da.cwiseQuotient(s.std_rpy_rad).squaredNorm());
            ++norm_n;
        }
        if (c.epochs == 0) {
            c.first_utime = t.utime;
        }
        c.last_utime = t.utime;
        ++c.epochs;
    }
    if (c.epochs == 0) {
        throw std::runtime_error("no truth epoch lies within the solution (" +
                                 adjust::format_gps_time(solution.front().state.utime) + " to " +
                                 adjust::format_gps_time(solution.back().state.utime) + ")");
    }
    c.pos_rms_ned_m = pos.rms(c.epochs);
    c.pos_max_ned_m = pos.max_abs;
    c.vel_rms_ned_mps = vel.rms(c.epochs);
    c.vel_max_ned_mps = vel.max_abs;
    c.rpy_rms_deg = rpy.rms(c.epochs);
    c.rpy_max_deg = rpy.max_abs;
    c.pos_rms_3d_m = c.pos_rms_ned_m.norm();
    if (norm_n > 0) {
        c.normalized_rms_pva = (norm_sq / (3.0 * static_cast<double>(norm_n))).cwiseSqrt();
        c.normalized_rms = std::sqrt(norm_sq.sum() / (9.0 * static_cast<double>(norm_n)));
    }
    return c;
}

std::string format_truth_table(const TruthComparison &c) {
    std::string out;
    char line[160];
    std::snprintf(line, sizeof line, "accuracy against truth: %lld epochs, %s to %s\n",
                  static_cast<long long>(c.epochs), adjust::format_gps_time(c.first_utime).c_str(),
                  adjust::format_gps_time(c.last_utime).c_str());
    out += line;
    out += "                     north/roll  east/pitch    down/yaw\n";
    auto row = [&](const char *name, const Eigen::Vector3d &v) {
        std::snprintf(line, sizeof line, "  %-17s %11.5f %11.5f %11.5f\n", name, v.x(), v.y(), v.z());
        out += line;
    };
    row("position rms m", c.pos_rms_ned_m);
    row("position max m", c.pos_max_ned_m);
    row("velocity rms m/s", c.vel_rms_ned_mps);
    row("velocity max m/s", c.vel_max_ned_mps);
    row("attitude rms deg", c.rpy_rms_deg);
    row("attitude max deg", c.rpy_max_deg);
    std::snprintf(line, sizeof line, "  position rms 3D %.4f m\n", c.pos_rms_3d_m);
    out += line;
    std::snprintf(line, sizeof line, "  rms(error/std) %.2f (position %.2f, velocity %.2f, attitude %.2f)\n",
                  c.normalized_rms, c.normalized_rms_pva.x(), c.normalized_rms_pva.y(), c.normalized_rms_pva.z());
    out += line;
    return out;
}

} // namespace geotraj::client
