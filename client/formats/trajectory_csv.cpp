#include "client/formats/trajectory_csv.hpp"

#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct FileCloser {
    void operator()(std::FILE *f) const { std::fclose(f); }
};

} // namespace

namespace {

// The row with its position columns given as text.
std::string csv_row(const adjust::TrajectoryEpoch &epoch, const char *position, const char *tail) {
    const nav::NavState &x = epoch.state;
    const int64_t week = nav::gps_week_of(x.utime);
    const int64_t sow_us = x.utime - week * nav::kMicrosPerWeek; // exact, no rounding through seconds
    const nav::Euler e = nav::quat_to_euler(x.q_bn);
    double yaw_deg = e.yaw_rad * kRadToDeg;
    if (yaw_deg <= -180.0 + 5e-9) { // would print as -180.00000000
        yaw_deg += 360.0;
    }
    const Eigen::Vector3d std_rpy_deg = epoch.std_rpy_rad * kRadToDeg;
    char buf[640];
    const int n = std::snprintf(buf, sizeof buf,
                                "%" PRId64 ",%" PRId64 ",%" PRId64 ".%06" PRId64
                                ",%s,%.6f,%.6f,%.6f,%.8f,%.8f,%.8f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g%s",
                                x.utime, week, sow_us / nav::kMicrosPerSecond, sow_us % nav::kMicrosPerSecond, position,
                                x.vel_n.x(), x.vel_n.y(), x.vel_n.z(), e.roll_rad * kRadToDeg, e.pitch_rad * kRadToDeg,
                                yaw_deg, epoch.std_pos_ned_m.x(), epoch.std_pos_ned_m.y(), epoch.std_pos_ned_m.z(),
                                epoch.std_vel_ned_mps.x(), epoch.std_vel_ned_mps.y(), epoch.std_vel_ned_mps.z(),
                                std_rpy_deg.x(), std_rpy_deg.y(), std_rpy_deg.z(), tail);
    return std::string(buf, static_cast<std::size_t>(std::clamp(n, 0, static_cast<int>(sizeof buf) - 1)));
}

} // namespace

std::string trajectory_csv_row(const adjust::TrajectoryEpoch &epoch) {
    const nav::Geodetic &p = epoch.state.pos;
    char position[96];
    std::snprintf(position, sizeof position, "%.10f,%.10f,%.4f", p.lat_rad * kRadToDeg, p.lon_rad * kRadToDeg, p.h_m);
    return csv_row(epoch, position, "");
}

std::string trajectory_map_csv_row(const adjust::TrajectoryEpoch &epoch, const MapPoint &map, bool projected) {
    const nav::Geodetic &p = epoch.state.pos;
    char position[96];
    char tail[64] = "";
    if (projected) {
        std::snprintf(position, sizeof position, "%.4f,%.4f,%.4f", map.easting_m, map.northing_m, map.height_m);
        std::snprintf(tail, sizeof tail, ",%.9f,%.10f", map.convergence_rad * kRadToDeg, map.scale_factor);
    } else {
        std::snprintf(position, sizeof position, "%.10f,%.10f,%.4f", p.lat_rad * kRadToDeg, p.lon_rad * kRadToDeg,
                      map.height_m);
    }
    return csv_row(epoch, position, tail);
}

void write_trajectory_csv(const std::string &path, const std::vector<adjust::TrajectoryEpoch> &trajectory) {
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "w"));
    if (!f) {
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    }
    bool ok =
        std::fprintf(f.get(), "%.*s\n", static_cast<int>(kTrajectoryCsvHeader.size()), kTrajectoryCsvHeader.data()) > 0;
    for (const adjust::TrajectoryEpoch &epoch : trajectory) {
        const std::string row = trajectory_csv_row(epoch);
        ok = ok && std::fprintf(f.get(), "%s\n", row.c_str()) > 0;
    }
    if (!ok || std::fflush(f.get()) != 0 || std::ferror(f.get()) != 0) {
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    }
    if (std::fclose(f.release()) != 0) {
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    }
}

} // namespace geotraj::client
