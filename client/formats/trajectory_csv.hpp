// The solved trajectory as CSV: one row per epoch, degrees for angles, the std in the units
// of their values.
#pragma once

#include "service/adjust/result.hpp"

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace geotraj::client {

inline constexpr std::string_view kTrajectoryCsvHeader =
    "utime_us,gps_week,gps_sow,lat_deg,lon_deg,height_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg,"
    "std_n_m,std_e_m,std_d_m,std_vn_mps,std_ve_mps,std_vd_mps,std_roll_deg,std_pitch_deg,std_yaw_deg";

// One CSV row (no newline): lat/lon with 10 decimals, yaw in (-180, 180].
std::string trajectory_csv_row(const adjust::TrajectoryEpoch &epoch);

// Header and rows. Throws std::runtime_error "cannot write FILE: reason".
void write_trajectory_csv(const std::string &path, const std::vector<adjust::TrajectoryEpoch> &trajectory);

} // namespace geotraj::client
