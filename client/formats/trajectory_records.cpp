#include "client/formats/trajectory_records.hpp"

#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"

#include <cmath>

namespace geotraj::client {

namespace {

constexpr double kRadToArcmin = 180.0 / M_PI * 60.0;

} // namespace

double gps_seconds_of_week(int64_t utime, int64_t gps_week) {
    return nav::utime_to_s(utime - gps_week * nav::kMicrosPerWeek);
}

SbetRecord sbet_record(const storage::TrajectoryEpochRow &row, const BodyMotion &m, int64_t gps_week) {
    SbetRecord r;
    r.time_sow_s = gps_seconds_of_week(row.utime, gps_week);
    r.lat_rad = row.lat_rad;
    r.lon_rad = row.lon_rad;
    r.alt_m = row.h_m;
    r.vel_x_mps = row.vel_ned_mps[0];
    r.vel_y_mps = row.vel_ned_mps[1];
    r.vel_z_mps = row.vel_ned_mps[2];
    r.roll_rad = row.rpy_rad[0];
    r.pitch_rad = row.rpy_rad[1];
    r.heading_rad = nav::wrap_pi(row.rpy_rad[2]);
    r.wander_rad = 0.0;
    r.acc_x_mps2 = m.accel_b_mps2.x();
    r.acc_y_mps2 = m.accel_b_mps2.y();
    r.acc_z_mps2 = m.accel_b_mps2.z();
    r.rate_x_radps = m.rate_nb_b_radps.x();
    r.rate_y_radps = m.rate_nb_b_radps.y();
    r.rate_z_radps = m.rate_nb_b_radps.z();
    return r;
}

SmrmsgRecord smrmsg_record(const storage::TrajectoryEpochRow &row, int64_t gps_week) {
    return {gps_seconds_of_week(row.utime, gps_week),
            row.std_pos_ned_m[0],
            row.std_pos_ned_m[1],
            row.std_pos_ned_m[2],
            row.std_vel_ned_mps[0],
            row.std_vel_ned_mps[1],
            row.std_vel_ned_mps[2],
            row.std_rpy_rad[0] * kRadToArcmin,
            row.std_rpy_rad[1] * kRadToArcmin,
            row.std_rpy_rad[2] * kRadToArcmin};
}

} // namespace geotraj::client
