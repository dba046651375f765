#include "client/formats/pose_json.hpp"

#include "client/cli/gps_time_text.hpp"
#include "client/cli/time_arg.hpp"

#include <cmath>
#include <cstdio>

namespace geotraj::client {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;

nlohmann::ordered_json vec_json(const Eigen::Vector3d &v, double factor = 1.0) {
    return nlohmann::ordered_json::array({v.x() * factor, v.y() * factor, v.z() * factor});
}
} // namespace

nlohmann::ordered_json pose_json(const InterpolatedPose &p) {
    const GpsWeekSow g = gps_week_sow(p.utime);
    nlohmann::ordered_json j;
    j["utime"] = p.utime;
    j["gps_week"] = g.week;
    j["gps_sow"] = g.sow_s;
    j["utc"] = format_utc_iso(p.utime);
    j["lat_deg"] = p.pos.lat_rad * kRadToDeg;
    j["lon_deg"] = p.pos.lon_rad * kRadToDeg;
    j["h_m"] = p.pos.h_m;
    j["vel_ned_mps"] = vec_json(p.vel_ned_mps);
    j["roll_deg"] = p.rpy.roll_rad * kRadToDeg;
    j["pitch_deg"] = p.rpy.pitch_rad * kRadToDeg;
    j["yaw_deg"] = p.rpy.yaw_rad * kRadToDeg;
    j["std_pos_ned_m"] = vec_json(p.std_pos_ned_m);
    j["std_vel_ned_mps"] = vec_json(p.std_vel_ned_mps);
    j["std_rpy_deg"] = vec_json(p.std_rpy_rad, kRadToDeg);
    return j;
}

std::string format_pose(const InterpolatedPose &p) {
    char buf[1024];
    const Eigen::Vector3d sr = p.std_rpy_rad * kRadToDeg;
    std::snprintf(buf, sizeof buf,
                  "time:      GPS %s = %s\n"
                  "position:  lat %.10f deg, lon %.10f deg, h %.4f m;  std N/E/D %.4f %.4f %.4f m\n"
                  "velocity:  N/E/D %.4f %.4f %.4f m/s;  std %.5f %.5f %.5f m/s\n"
                  "attitude:  roll %.6f, pitch %.6f, yaw %.6f deg;  std %.6f %.6f %.6f deg\n",
                  format_gps_week_sow(p.utime, 6).c_str(), format_utc_iso(p.utime).c_str(), p.pos.lat_rad * kRadToDeg,
                  p.pos.lon_rad * kRadToDeg, p.pos.h_m, p.std_pos_ned_m.x(), p.std_pos_ned_m.y(), p.std_pos_ned_m.z(),
                  p.vel_ned_mps.x(), p.vel_ned_mps.y(), p.vel_ned_mps.z(), p.std_vel_ned_mps.x(), p.std_vel_ned_mps.y(),
                  p.std_vel_ned_mps.z(), p.rpy.roll_rad * kRadToDeg, p.rpy.pitch_rad * kRadToDeg,
                  p.rpy.yaw_rad * kRadToDeg, sr.x(), sr.y(), sr.z());
    return buf;
}

nlohmann::ordered_json map_pose_json(const MapPoint &map, bool projected, const std::string &crs_name) {
    nlohmann::ordered_json j;
    j["crs"] = crs_name;
    if (projected) {
        j["easting_m"] = map.easting_m;
        j["northing_m"] = map.northing_m;
    }
    j["height_m"] = map.height_m;
    if (projected) {
        j["grid_convergence_deg"] = map.convergence_rad * kRadToDeg;
        j["scale_factor"] = map.scale_factor;
    }
    return j;
}

std::string format_map_pose(const MapPoint &map, bool projected, const std::string &crs_name) {
    char buf[512];
    if (projected) {
        std::snprintf(buf, sizeof buf,
                      "grid:      E %.4f m, N %.4f m, H %.4f m (%s); convergence %.9f deg, scale %.10f\n",
                      map.easting_m, map.northing_m, map.height_m, crs_name.c_str(), map.convergence_rad * kRadToDeg,
                      map.scale_factor);
    } else {
        std::snprintf(buf, sizeof buf, "height:    %.4f m (%s)\n", map.height_m, crs_name.c_str());
    }
    return buf;
}

} // namespace geotraj::client
