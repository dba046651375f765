#include "service/worker/mission_input.hpp"

#include "storage/mission.hpp"
#include "storage/sample_reader.hpp"

namespace geotraj::worker {

adjust::AdjustInput load_mission_input(storage::Database &db, const storage::MissionRow &mission) {
    const int64_t mission_id = mission.id;
    storage::SampleReader reader(db);
    adjust::AdjustInput input;
    // with room for the samples the recording lost, which the engine bridges where they lie
    // (adjust::prepare_input) instead of in a second copy
    input.imu.reserve(static_cast<size_t>(reader.count_imu(mission_id) + mission.imu_missing_by_seq));
    reader.for_each_imu(mission_id, storage::TimeRange::all(), [&](const storage::ImuRow &r) {
        nav::ImuSample s;
        s.utime = r.utime;
        s.dt_s = r.dt_s;
        s.dtheta_b = Eigen::Vector3d(r.dtheta_rad[0], r.dtheta_rad[1], r.dtheta_rad[2]);
        s.dvel_b = Eigen::Vector3d(r.dvel_mps[0], r.dvel_mps[1], r.dvel_mps[2]);
        input.imu.push_back(s);
    });
    reader.for_each_dgps(mission_id, storage::TimeRange::all(), [&](const storage::DgpsRow &r) {
        nav::DgpsFix f;
        f.utime = r.utime;
        f.pos = {r.lat_rad, r.lon_rad, r.h_m};
        f.std_ned_m = Eigen::Vector3d(r.std_ned_m[0], r.std_ned_m[1], r.std_ned_m[2]);
        f.has_velocity = r.has_velocity;
        f.vel_n = Eigen::Vector3d(r.vel_ned_mps[0], r.vel_ned_mps[1], r.vel_ned_mps[2]);
        f.std_vel_ned_mps = Eigen::Vector3d(r.std_vel_ned_mps[0], r.std_vel_ned_mps[1], r.std_vel_ned_mps[2]);
        f.fix_type = r.fix_type;
        f.num_sats = r.num_sats;
        input.dgps.push_back(f);
    });
    return input;
}

} // namespace geotraj::worker
