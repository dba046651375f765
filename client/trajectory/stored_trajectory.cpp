// Stored epochs -> adjust::TrajectoryEpoch: the attitude back to a quaternion (ZYX Euler,
// service/nav/attitude.hpp), everything else copied.
#include "client/trajectory/stored_trajectory.hpp"

#include "service/nav/attitude.hpp"

namespace geotraj::client {

adjust::TrajectoryEpoch to_trajectory_epoch(const storage::TrajectoryEpochRow &row) {
    adjust::TrajectoryEpoch e;
    e.state.utime = row.utime;
    e.state.pos = {row.lat_rad, row.lon_rad, row.h_m};
    e.state.vel_n = Eigen::Vector3d(row.vel_ned_mps[0], row.vel_ned_mps[1], row.vel_ned_mps[2]);
    e.state.q_bn = nav::euler_to_quat({row.rpy_rad[0], row.rpy_rad[1], row.rpy_rad[2]});
    e.std_pos_ned_m = Eigen::Vector3d(row.std_pos_ned_m[0], row.std_pos_ned_m[1], row.std_pos_ned_m[2]);
    e.std_vel_ned_mps = Eigen::Vector3d(row.std_vel_ned_mps[0], row.std_vel_ned_mps[1], row.std_vel_ned_mps[2]);
    e.std_rpy_rad = Eigen::Vector3d(row.std_rpy_rad[0], row.std_rpy_rad[1], row.std_rpy_rad[2]);
    return e;
}

std::vector<adjust::TrajectoryEpoch> to_trajectory(const std::vector<storage::TrajectoryEpochRow> &rows) {
    std::vector<adjust::TrajectoryEpoch> out;
    out.reserve(rows.size());
    for (const storage::TrajectoryEpochRow &r : rows) {
        out.push_back(to_trajectory_epoch(r));
    }
    return out;
}

} // namespace geotraj::client
