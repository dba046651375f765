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
#pragma once

#include "client/formats/event_times.hpp"
#include "client/trajectory/exterior_orientation.hpp"
#include "client/trajectory/trajectory_interpolation.hpp"

#include <string>
#include <string_view>

namespace geotraj::client {

inline constexpr std::string_view kEventsCsvHeader =
    "event,line,utime_us,gps_week,gps_sow,utc,lat_deg,lon_deg,height_m,omega_deg,phi_deg,kappa_deg,roll_deg,"
    "pitch_deg,yaw_deg,std_n_m,std_e_m,std_d_m,std_roll_deg,std_pitch_deg,std_yaw_deg";

// One row without newline: lat/lon with 10 decimals, height 4, angles 7, std 4 (m) and 6 (deg).
std::string events_csv_row(int event_number, const EventTime &event, const InterpolatedPose &imu_pose,
                           const ExteriorOrientation &eo);

} // namespace geotraj::client
