#include "service/adjust/continuity.hpp"

#include "service/adjust/unknowns.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>

namespace geotraj::adjust {

void ContinuityMeter::add(const TrajectoryEpoch &e) {
    if (b_) {
        const nav::NavState &a = b_->state;
        const nav::NavState &b = e.state;
        const double dt = static_cast<double>(b.utime - a.utime) * 1e-6;
        if (dt <= max_interval_s_) {
            const Eigen::Vector3d step = position_difference_ned(b.pos, a.pos) - 0.5 * (a.vel_n + b.vel_n) * dt;
            if (step.norm() > c_.max_position_step_m) {
                c_.max_position_step_m = step.norm();
                c_.max_position_step_utime = b.utime;
            }
            c_.max_position_std_step_m =
                std::max(c_.max_position_std_step_m, std::abs(e.std_pos_ned_m.norm() - b_->std_pos_ned_m.norm()));
        }
        // the second differences over a_, b_, e: when the pair a_, b_ was within the interval
        // and the two intervals are equal
        if (a_) {
            const nav::NavState &p = a_->state;
            const double dt_ab = static_cast<double>(a.utime - p.utime) * 1e-6;
            if (dt_ab <= max_interval_s_ && std::llabs((b.utime - a.utime) - (a.utime - p.utime)) <= 1) {
                c_.max_velocity_kink_mps =
                    std::max(c_.max_velocity_kink_mps, (b.vel_n - 2.0 * a.vel_n + p.vel_n).norm());
                const Eigen::Quaterniond step_ab = a.q_bn * p.q_bn.conjugate();
                const Eigen::Quaterniond step_bc = b.q_bn * a.q_bn.conjugate();
                c_.max_attitude_kink_rad =
                    std::max(c_.max_attitude_kink_rad, Eigen::AngleAxisd(step_bc * step_ab.conjugate()).angle());
            }
        }
    }
    a_ = std::move(b_);
    b_ = e;
}

ContinuitySummary continuity(const std::vector<TrajectoryEpoch> &trajectory, double max_interval_s) {
    ContinuityMeter m(max_interval_s);
    for (const TrajectoryEpoch &e : trajectory) {
        m.add(e);
    }
    return m.summary();
}

} // namespace geotraj::adjust
