// The solved trajectory as CSV: one row per epoch, degrees for angles, the std in the units
// of their values.
//
// In a map frame (client/trajectory/map_frame.hpp, `geotraj export --crs/--height`):
//   projected CRS: easting_m, northing_m, height_m in place of lat_deg, lon_deg, height_m, and
//     grid_convergence_deg, scale_factor appended; velocity and its std stay NED, yaw stays the
//     true heading (grid heading = yaw - grid_convergence), the position std stay N, E, D;
//   heights only (no CRS): the same columns as without, height_m in the frame's height system.
#pragma once

#include "client/trajectory/map_frame.hpp"
#include "service/adjust/result.hpp"

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace geotraj::client {

inline constexpr std::string_view kTrajectoryCsvHeader =
    "utime_us,gps_week,gps_sow,lat_deg,lon_deg,height_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg,"
    "std_n_m,std_e_m,std_d_m,std_vn_mps,std_ve_mps,std_vd_mps,std_roll_deg,std_pitch_deg,std_yaw_deg";

inline constexpr std::string_view kTrajectoryMapCsvHeader =
    "utime_us,gps_week,gps_sow,easting_m,northing_m,height_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg,"
    "std_n_m,std_e_m,std_d_m,std_vn_mps,std_ve_mps,std_vd_mps,std_roll_deg,std_pitch_deg,std_yaw_deg,"
    "grid_convergence_deg,scale_factor";

// One CSV row (no newline): lat/lon with 10 decimals, yaw in (-180, 180].
std::string trajectory_csv_row(const adjust::TrajectoryEpoch &epoch);

// One row in a map frame: the header kTrajectoryMapCsvHeader for a projected frame (easting and
// northing with 4 decimals), kTrajectoryCsvHeader for heights only. `map` is
// frame.to_map(epoch.state.pos).
std::string trajectory_map_csv_row(const adjust::TrajectoryEpoch &epoch, const MapPoint &map, bool projected);

// The CSV written row by row as the epochs come (an engine's sink): into FILE.part, renamed to
// FILE by close() once everything reached the disk, so that a run that fails half-way leaves
// no half file and the file it would have replaced as it was (the destructor removes the
// .part of an unclosed writer). Throws std::runtime_error "cannot write FILE: reason" from the
// constructor, write and close.
class TrajectoryCsvWriter {
public:
    explicit TrajectoryCsvWriter(const std::string &path);
    ~TrajectoryCsvWriter();
    TrajectoryCsvWriter(const TrajectoryCsvWriter &) = delete;
    TrajectoryCsvWriter &operator=(const TrajectoryCsvWriter &) = delete;
    void write(const adjust::TrajectoryEpoch &epoch);
    void close();

private:
    [[noreturn]] void fail() const;
    std::string path_, part_;
    std::FILE *file_ = nullptr;
};

// Header and rows. Throws std::runtime_error "cannot write FILE: reason".
void write_trajectory_csv(const std::string &path, const std::vector<adjust::TrajectoryEpoch> &trajectory);

} // namespace geotraj::client
