#include "client/trajectory/body_motion.hpp"

#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"

namespace geotraj::client {

namespace {

Eigen::Quaterniond attitude(const storage::TrajectoryEpochRow &e) {
    return nav::euler_to_quat({e.rpy_rad[0], e.rpy_rad[1], e.rpy_rad[2]});
}

Eigen::Vector3d velocity(const storage::TrajectoryEpochRow &e) {
    return {e.vel_ned_mps[0], e.vel_ned_mps[1], e.vel_ned_mps[2]};
}

} // namespace

BodyMotion body_motion(const storage::TrajectoryEpochRow *prev, const storage::TrajectoryEpochRow &cur,
                       const storage::TrajectoryEpochRow *next) {
    const storage::TrajectoryEpochRow &a = prev != nullptr ? *prev : cur;
    const storage::TrajectoryEpochRow &b = next != nullptr ? *next : cur;
    BodyMotion m;
    if (b.utime <= a.utime) {
        return m;
    }
    const double dt_s = nav::utime_to_s(b.utime - a.utime);
    const Eigen::Quaterniond q_bn = attitude(cur);
    m.accel_b_mps2 = q_bn.conjugate() * ((velocity(b) - velocity(a)) / dt_s);
    // q_a^-1 q_b: the rotation of body frame b relative to body frame a, in a's axes
    const Eigen::Quaterniond dq = attitude(a).conjugate() * attitude(b);
    m.rate_nb_b_radps = nav::quat_to_rotvec(dq.normalized()) / dt_s;
    return m;
}

} // namespace geotraj::client
