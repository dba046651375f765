// The CSV of `geotraj events`: one row per event time, in the order of the times file.
//
// Columns (header line first, comma-separated, '.' decimal point):
//   event            1-based number of the event in the file
//   line             its line in the times file
//   utime_us         the event time, µs on the GPS time scale
//   gps_week, gps_sow  the same as GPS week and seconds of week
//   utc              the same in UTC, ISO 8601, milliseconds
//   lat_deg, lon_deg, height_m  the sensor's projection centre, WGS84 (ellipsoidal height)
//   omega_deg, phi_deg, kappa_deg  image frame -> local ENU at the sensor, R = R_x(omega)
//                    R_y(phi) R_z(kappa) (client/trajectory/exterior_orientation.hpp)
//   roll_deg, pitch_deg, yaw_deg  the sensor mount frame in local NED (ZYX), yaw (-180, 180]
//   std_n_m, std_e_m, std_d_m, std_roll_deg, std_pitch_deg, std_yaw_deg  the standard
//                    deviations of the IMU centre's position and attitude interpolated at
//                    the event (the lever arm and boresight are taken as exact)
//
// In a projected CRS (`--crs`), the grid layout: event, line, label (the times file's, may be
// empty), the times as above, easting_m, northing_m, height_m (in the --height system),
// omega_deg, phi_deg, kappa_deg of the image frame in the grid frame (kappa from grid north,
// exterior_orientation.hpp), roll/pitch/yaw as above (true north), grid_convergence_deg,
// scale_factor, then std_easting_m, std_northing_m, std_height_m (the IMU centre's N/E std
// turned by the convergence and times the scale, D std), std_omega_deg, std_phi_deg,
// std_kappa_deg (propagated from the roll/pitch/yaw std, exterior_orientation.hpp).
// The photogrammetry layout (`--layout photogrammetry`): what image-orientation imports take,
//   label, X, Y, Z, omega, phi, kappa, std_X, std_Y, std_Z, std_omega, std_phi, std_kappa
// in metres and degrees, X easting, Y northing, Z height; label the times file's, or the event
// number without one.
#pragma once

#include "client/formats/event_times.hpp"
#include "client/trajectory/exterior_orientation.hpp"
#include "client/trajectory/map_frame.hpp"
#include "client/trajectory/trajectory_interpolation.hpp"

#include <string>
#include <string_view>

namespace geotraj::client {

inline constexpr std::string_view kEventsCsvHeader =
    "event,line,utime_us,gps_week,gps_sow,utc,lat_deg,lon_deg,height_m,omega_deg,phi_deg,kappa_deg,roll_deg,"
    "pitch_deg,yaw_deg,std_n_m,std_e_m,std_d_m,std_roll_deg,std_pitch_deg,std_yaw_deg";

inline constexpr std::string_view kEventsGridCsvHeader =
    "event,line,label,utime_us,gps_week,gps_sow,utc,easting_m,northing_m,height_m,omega_deg,phi_deg,kappa_deg,"
    "roll_deg,pitch_deg,yaw_deg,grid_convergence_deg,scale_factor,std_easting_m,std_northing_m,std_height_m,"
    "std_omega_deg,std_phi_deg,std_kappa_deg";

inline constexpr std::string_view kEventsPhotogrammetryCsvHeader =
    "label,X,Y,Z,omega,phi,kappa,std_X,std_Y,std_Z,std_omega,std_phi,std_kappa";

// One row without newline: lat/lon with 10 decimals, height 4, angles 7, std 4 (m) and 6 (deg).
// `height_m` is the sensor's height in the output's height system (eo.pos.h_m when ellipsoidal).
std::string events_csv_row(int event_number, const EventTime &event, const InterpolatedPose &imu_pose,
                           const ExteriorOrientation &eo, double height_m);

// An event in the grid frame of a projected CRS: `map` is the map frame's point of eo.pos.
struct GridEvent {
    MapPoint map;
    OmegaPhiKappa opk;         // image frame -> grid frame
    Eigen::Vector3d std_enh_m; // easting, northing, height
    Eigen::Vector3d std_opk_rad;
};
GridEvent grid_event(const InterpolatedPose &imu_pose, const ExteriorOrientation &eo, const SensorMount &mount,
                     const MapPoint &map);

// Rows of the two grid layouts, without newline: coordinates with 4 decimals, angles 7, std 4 (m)
// and 6 (deg). A label holding a comma or a double quote is quoted as CSV (RFC 4180).
std::string events_grid_csv_row(int event_number, const EventTime &event, const ExteriorOrientation &eo,
                                const GridEvent &grid);
std::string events_photogrammetry_csv_row(int event_number, const EventTime &event, const GridEvent &grid);

} // namespace geotraj::client
