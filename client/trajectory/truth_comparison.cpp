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

} // namespace

void TruthComparer::compare(const nav::NavState &t, const nav::NavState &x, const adjust::TrajectoryEpoch &s) {
    const Eigen::Vector3d dp = adjust::position_difference_ned(x.pos, t.pos);
    const Eigen::Vector3d dv = x.vel_n - t.vel_n;
    const nav::Euler ex = nav::quat_to_euler(x.q_bn);
    const nav::Euler et = nav::quat_to_euler(t.q_bn);
    const Eigen::Vector3d da(nav::wrap_pi(ex.roll_rad - et.roll_rad), nav::wrap_pi(ex.pitch_rad - et.pitch_rad),
                             nav::wrap_pi(ex.yaw_rad - et.yaw_rad));
    sums_.pos.add(dp);
    sums_.vel.add(dv);
    sums_.rpy.add(da * kRadToDeg);
    if (s.std_pos_ned_m.minCoeff() > 0.0 && s.std_vel_ned_mps.minCoeff() > 0.0 && s.std_rpy_rad.minCoeff() > 0.0) {
        sums_.norm_sq += Eigen::Vector3d(dp.cwiseQuotient(s.std_pos_ned_m).squaredNorm(),
                                         dv.cwiseQuotient(s.std_vel_ned_mps).squaredNorm(),
                                         da.cwiseQuotient(s.std_rpy_rad).squaredNorm());
        ++sums_.norm_n;
    }
    if (c_.epochs == 0) {
        c_.first_utime = t.utime;
    }
    c_.last_utime = t.utime;
    ++c_.epochs;
}

void TruthComparer::add(const adjust::TrajectoryEpoch &epoch) {
    const nav::NavState &b = epoch.state;
    if (!last_) {
        first_solution_utime_ = b.utime;
        while (next_ < truth_.size() && truth_[next_].utime < b.utime) {
            ++next_; // before the solution
        }
    } else {
        // the truth epochs in [a, b): the solution interpolated between a and b (at a itself: a),
        // with a's std
        const nav::NavState &a = last_->state;
        while (next_ < truth_.size() && truth_[next_].utime < b.utime) {
            const nav::NavState &t = truth_[next_];
            if (t.utime >= a.utime) {
                const nav::NavState x =
                    t.utime > a.utime
                        ? interpolate(a, b,
                                      static_cast<double>(t.utime - a.utime) / static_cast<double>(b.utime - a.utime))
                        : a;
                compare(t, x, *last_);
            }
            ++next_;
        }
    }
    last_ = epoch;
}

TruthComparison TruthComparer::result() const {
    if (!last_) {
        throw std::runtime_error("the solution has no epochs to compare with the truth");
    }
    TruthComparer end = *this; // the truth epochs at the last solution epoch: that epoch itself
    for (std::size_t i = end.next_; i < truth_.size() && truth_[i].utime == last_->state.utime; ++i) {
        end.compare(truth_[i], last_->state, *last_);
    }
    TruthComparison c = end.c_;
    if (c.epochs == 0) {
        throw std::runtime_error("no truth epoch lies within the solution (" +
                                 adjust::format_gps_time(first_solution_utime_) + " to " +
                                 adjust::format_gps_time(last_->state.utime) + ")");
    }
    c.pos_rms_ned_m = end.sums_.pos.rms(c.epochs);
    c.pos_max_ned_m = end.sums_.pos.max_abs;
    c.vel_rms_ned_mps = end.sums_.vel.rms(c.epochs);
    c.vel_max_ned_mps = end.sums_.vel.max_abs;
    c.rpy_rms_deg = end.sums_.rpy.rms(c.epochs);
    c.rpy_max_deg = end.sums_.rpy.max_abs;
    c.pos_rms_3d_m = c.pos_rms_ned_m.norm();
    if (end.sums_.norm_n > 0) {
        const double m = static_cast<double>(end.sums_.norm_n);
        c.normalized_rms_pva = (end.sums_.norm_sq / (3.0 * m)).cwiseSqrt();
        c.normalized_rms = std::sqrt(end.sums_.norm_sq.sum() / (9.0 * m));
    }
    return c;
}

TruthComparison compare_to_truth(const std::vector<nav::NavState> &truth,
                                 const std::vector<adjust::TrajectoryEpoch> &solution) {
    TruthComparer c(truth);
    for (const adjust::TrajectoryEpoch &e : solution) {
        c.add(e);
    }
    return c.result();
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
