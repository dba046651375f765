#include "service/recorder/sample_conversion.hpp"

#include <numbers>

namespace geotraj::recorder {

storage::ImuRow to_row(const geotraj::imu_t &msg, int64_t mission_id) {
    storage::ImuRow row;
    row.mission_id = mission_id;
    row.utime = msg.utime;
    row.seq = msg.seq;
    row.dt_s = msg.dt;
    for (int i = 0; i < 3; ++i) {
        row.dtheta_rad[i] = msg.dtheta[i];
        row.dvel_mps[i] = msg.dvel[i];
    }
    return row;
}

storage::DgpsRow to_row(const geotraj::dgps_t &msg, int64_t mission_id) {
    constexpr double kRad = std::numbers::pi / 180.0;
    storage::DgpsRow row;
    row.mission_id = mission_id;
    row.utime = msg.utime;
    row.seq = msg.seq;
    row.lat_rad = msg.lat_deg * kRad;
    row.lon_rad = msg.lon_deg * kRad;
    row.h_m = msg.height_m;
    row.std_ned_m = {msg.std_n_m, msg.std_e_m, msg.std_d_m};
    row.has_velocity = msg.has_velocity;
    for (int i = 0; i < 3; ++i) {
        row.vel_ned_mps[i] = msg.has_velocity ? msg.vel_ned[i] : 0.0;
        row.std_vel_ned_mps[i] = msg.has_velocity ? msg.std_vel_ned_mps[i] : 0.0;
    }
    row.fix_type = msg.fix_type;
    row.num_sats = msg.num_sats;
    return row;
}

} // namespace geotraj::recorder
