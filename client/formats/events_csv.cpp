#include "client/formats/events_csv.hpp"

#include "client/cli/gps_time_text.hpp"
#include "client/cli/time_arg.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace geotraj::client {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
} // namespace

std::string events_csv_row(int event_number, const EventTime &event, const InterpolatedPose &imu_pose,
                           const ExteriorOrientation &eo, double height_m) {
    const GpsWeekSow g = gps_week_sow(event.utime);
    const Eigen::Vector3d sp = imu_pose.std_pos_ned_m, sa = imu_pose.std_rpy_rad * kRadToDeg;
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  "%d,%d,%" PRId64 ",%" PRId64 ",%.6f,%s,%.10f,%.10f,%.4f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.4f,%.4f,%.4f,"
                  "%.6f,%.6f,%.6f",
                  event_number, event.line, event.utime, g.week, g.sow_s, format_utc_iso(event.utime).c_str(),
                  eo.pos.lat_rad * kRadToDeg, eo.pos.lon_rad * kRadToDeg, height_m, eo.opk.omega_rad * kRadToDeg,
                  eo.opk.phi_rad * kRadToDeg, eo.opk.kappa_rad * kRadToDeg, eo.rpy.roll_rad * kRadToDeg,
                  eo.rpy.pitch_rad * kRadToDeg, eo.rpy.yaw_rad * kRadToDeg, sp.x(), sp.y(), sp.z(), sa.x(), sa.y(),
                  sa.z());
    return buf;
}

namespace {

// A CSV field (RFC 4180): quoted when it holds a comma, a double quote or a line break.
std::string csv_field(const std::string &text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos) {
        return text;
    }
    std::string quoted = "\"";
    for (const char c : text) {
        quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return quoted + "\"";
}

} // namespace

GridEvent grid_event(const InterpolatedPose &imu_pose, const ExteriorOrientation &eo, const SensorMount &mount,
                     const MapPoint &map) {
    GridEvent g;
    g.map = map;
    g.opk = grid_opk(eo, map.convergence_rad);
    // v_g = R_z(gamma) v_ENU, times the scale (law of error propagation with N and E uncorrelated).
    const double c = std::cos(map.convergence_rad), s = std::sin(map.convergence_rad);
    const double sn = imu_pose.std_pos_ned_m.x(), se = imu_pose.std_pos_ned_m.y();
    g.std_enh_m = {map.scale_factor * std::sqrt(c * c * se * se + s * s * sn * sn),
                   map.scale_factor * std::sqrt(s * s * se * se + c * c * sn * sn), imu_pose.std_pos_ned_m.z()};
    g.std_opk_rad = opk_std_rad(imu_pose.q_bn, imu_pose.std_rpy_rad, mount, map.convergence_rad);
    return g;
}

std::string events_grid_csv_row(int event_number, const EventTime &event, const ExteriorOrientation &eo,
                                const GridEvent &grid) {
    const GpsWeekSow g = gps_week_sow(event.utime);
    const Eigen::Vector3d so = grid.std_opk_rad * kRadToDeg;
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  ",%" PRId64 ",%" PRId64 ",%.6f,%s,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.9f,%.10f,%.4f,%.4f,"
                  "%.4f,%.6f,%.6f,%.6f",
                  event.utime, g.week, g.sow_s, format_utc_iso(event.utime).c_str(), grid.map.easting_m,
                  grid.map.northing_m, grid.map.height_m, grid.opk.omega_rad * kRadToDeg, grid.opk.phi_rad * kRadToDeg,
                  grid.opk.kappa_rad * kRadToDeg, eo.rpy.roll_rad * kRadToDeg, eo.rpy.pitch_rad * kRadToDeg,
                  eo.rpy.yaw_rad * kRadToDeg, grid.map.convergence_rad * kRadToDeg, grid.map.scale_factor,
                  grid.std_enh_m.x(), grid.std_enh_m.y(), grid.std_enh_m.z(), so.x(), so.y(), so.z());
    return std::to_string(event_number) + "," + std::to_string(event.line) + "," + csv_field(event.label) + buf;
}

std::string events_photogrammetry_csv_row(int event_number, const EventTime &event, const GridEvent &grid) {
    const Eigen::Vector3d so = grid.std_opk_rad * kRadToDeg;
    char buf[512];
    std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f", grid.map.easting_m,
                  grid.map.northing_m, grid.map.height_m, grid.opk.omega_rad * kRadToDeg, grid.opk.phi_rad * kRadToDeg,
                  grid.opk.kappa_rad * kRadToDeg, grid.std_enh_m.x(), grid.std_enh_m.y(), grid.std_enh_m.z(), so.x(),
                  so.y(), so.z());
    return csv_field(event.label.empty() ? std::to_string(event_number) : event.label) + buf;
}

} // namespace geotraj::client
