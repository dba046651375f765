// An interpolated pose as text and as JSON (degrees for angles), for `geotraj pose`.
#pragma once

#include "client/trajectory/map_frame.hpp"
#include "client/trajectory/trajectory_interpolation.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace geotraj::client {

// Keys: utime, gps_week, gps_sow, utc, lat_deg, lon_deg, h_m, vel_ned_mps [3], roll_deg,
// pitch_deg, yaw_deg (-180, 180], std_pos_ned_m [3], std_vel_ned_mps [3], std_rpy_deg [3].
nlohmann::ordered_json pose_json(const InterpolatedPose &pose);

// Four lines: time, position, velocity, attitude, each with its std.
std::string format_pose(const InterpolatedPose &pose);

// The position in a map frame. Keys: crs (its name), then for a projected frame easting_m,
// northing_m, height_m, grid_convergence_deg, scale_factor; for heights only height_m.
nlohmann::ordered_json map_pose_json(const MapPoint &map, bool projected, const std::string &crs_name);

// One line: "grid:      E ... m, N ... m, H ... m (CRS); convergence ... deg, scale ..." or, for
// heights only, "height:    ... m (CRS)".
std::string format_map_pose(const MapPoint &map, bool projected, const std::string &crs_name);

} // namespace geotraj::client
