#include "service/adjust/continuity.hpp"

#include "service/adjust/unknowns.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>

namespace geotraj::adjust {

ContinuitySummary continuity(const std::vector<TrajectoryEpoch> &trajectory, double max_interval_s) {
    ContinuitySummary c;
    for (std::size_t k = 1; k < trajectory.size(); ++k) {
        const nav::NavState &a = trajectory[k - 1].state;
        const nav::NavState &b = trajectory[k].state;
        const double dt = static_cast<double>(b.utime - a.utime) * 1e-6;
        if (dt > max_interval_s) {
            continue;
        }
        const Eigen::Vector3d step = position_difference_ned(b.pos, a.pos) - 0.5 * (a.vel_n + b.vel_n) * dt;
        if (step.norm() > c.max_position_step_m) {
            c.max_position_step_m = step.norm();
            c.max_position_step_utime = b.utime;
        }
        c.max_position_std_step_m =
            std::max(c.max_position_std_step_m,
                     std::abs(trajectory[k].std_pos_ned_m.norm() - trajectory[k - 1].std_pos_ned_m.norm()));
        if (k + 1 < trajectory.size()) {
            const nav::NavState &n = trajectory[k + 1].state;
            if (std::llabs((n.utime - b.utime) - (b.utime - a.utime)) > 1) {
                continue; // unequal intervals: second differences mean nothing
            }
            c.max_velocity_kink_mps = std::max(c.max_velocity_kink_mps, (n.vel_n - 2.0 * b.vel_n + a.vel_n).norm());
            const Eigen::Quaterniond step_ab = b.q_bn * a.q_bn.conjugate();
            const Eigen::Quaterniond step_bc = n.q_bn * b.q_bn.conjugate();
            c.max_attitude_kink_rad =
                std::max(c.max_attitude_kink_rad, Eigen::AngleAxisd(step_bc * step_ab.conjugate()).angle());
        }
    }
    return c;
}

} // namespace geotraj::adjust
