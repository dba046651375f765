#include "client/formats/events_csv.hpp"

#include "client/cli/gps_time_text.hpp"
#include "client/cli/time_arg.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace geotraj::client {

std::string events_csv_row(int event_number, const EventTime &event, const InterpolatedPose &imu_pose,
                           const ExteriorOrientation &eo) {
    constexpr double kRadToDeg = 180.0 / M_PI;
    const GpsWeekSow g = gps_week_sow(event.utime);
    const Eigen::Vector3d sp = imu_pose.std_pos_ned_m, sa = imu_pose.std_rpy_rad * kRadToDeg;
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  "%d,%d,%" PRId64 ",%" PRId64 ",%.6f,%s,%.10f,%.10f,%.4f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.4f,%.4f,%.4f,"
                  "%.6f,%.6f,%.6f",
                  event_number, event.line, event.utime, g.week, g.sow_s, format_utc_iso(event.utime).c_str(),
                  eo.pos.lat_rad * kRadToDeg, eo.pos.lon_rad * kRadToDeg, eo.pos.h_m, eo.opk.omega_rad * kRadToDeg,
                  eo.opk.phi_rad * kRadToDeg, eo.opk.kappa_rad * kRadToDeg, eo.rpy.roll_rad * kRadToDeg,
                  eo.rpy.pitch_rad * kRadToDeg, eo.rpy.yaw_rad * kRadToDeg, sp.x(), sp.y(), sp.z(), sa.x(), sa.y(),
                  sa.z());
    return buf;
}

} // namespace geotraj::client
