#include "client/formats/flight_log.hpp"

#include "client/cli/progress.hpp"
#include "client/formats/lcm_log_writer.hpp"

#include <geotraj/channels.hpp>
#include <geotraj/mission_t.hpp>

#include "service/nav/time.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

mission_t mission_message(const FlightLogHeader &h, int64_t utime, int8_t action) {
    mission_t m;
    m.utime = utime;
    m.mission = h.mission;
    m.source = h.source;
    m.action = action;
    if (action == mission_t::OPEN) {
        for (const auto &[key, value] : h.settings) {
            m.setting_keys.push_back(key);
            m.setting_values.push_back(value);
        }
    }
    m.num_settings = static_cast<int32_t>(m.setting_keys.size());
    return m;
}

} // namespace

imu_t imu_message(const nav::ImuSample &s, int64_t seq, const std::string &source) {
    imu_t m;
    m.utime = s.utime;
    m.seq = seq;
    m.source = source;
    for (int k = 0; k < 3; ++k) {
        m.dtheta[k] = s.dtheta_b[k];
        m.dvel[k] = s.dvel_b[k];
    }
    m.dt = s.dt_s;
    return m;
}

dgps_t dgps_message(const nav::DgpsFix &f, int64_t seq, const std::string &source) {
    dgps_t m;
    m.utime = f.utime;
    m.seq = seq;
    m.source = source;
    m.lat_deg = f.pos.lat_rad * kRadToDeg;
    m.lon_deg = f.pos.lon_rad * kRadToDeg;
    m.height_m = f.pos.h_m;
    m.std_n_m = f.std_ned_m.x();
    m.std_e_m = f.std_ned_m.y();
    m.std_d_m = f.std_ned_m.z();
    m.has_velocity = f.has_velocity;
    for (int k = 0; k < 3; ++k) {
        m.vel_ned[k] = f.vel_n[k];
        m.std_vel_ned_mps[k] = f.std_vel_ned_mps[k];
    }
    m.fix_type = static_cast<int8_t>(f.fix_type);
    m.num_sats = static_cast<int16_t>(f.num_sats);
    return m;
}

FlightLogCounts write_flight_log(const std::string &path, const FlightLogHeader &header,
                                 const std::vector<nav::ImuSample> &imu, const std::vector<nav::DgpsFix> &fixes,
                                 const std::string &progress_label) {
    if (imu.empty() && fixes.empty()) {
        throw std::runtime_error("no samples to write to " + path);
    }
    FlightLogCounts counts;
    counts.open_utime =
        std::min(imu.empty() ? fixes.front().utime : imu.front().utime - nav::s_to_utime(imu.front().dt_s),
                 fixes.empty() ? imu.front().utime : fixes.front().utime);
    counts.close_utime = std::max(imu.empty() ? fixes.back().utime : imu.back().utime,
                                  fixes.empty() ? imu.back().utime : fixes.back().utime);
    LogWriter log(path);
    const auto total = static_cast<int64_t>(imu.size() + fixes.size());
    Progress progress(progress_label, total, "samples");
    log.write(channels::kMission, counts.open_utime, mission_message(header, counts.open_utime, mission_t::OPEN));
    std::size_t j = 0;
    auto write_fix = [&] {
        log.write(channels::kDgps, fixes[j].utime, dgps_message(fixes[j], static_cast<int64_t>(j), header.source));
        ++j;
    };
    for (std::size_t i = 0; i < imu.size(); ++i) {
        while (j < fixes.size() && fixes[j].utime <= imu[i].utime) {
            write_fix();
        }
        log.write(channels::kImu, imu[i].utime, imu_message(imu[i], static_cast<int64_t>(i), header.source));
        progress.update(static_cast<int64_t>(i + j + 1));
    }
    while (j < fixes.size()) {
        write_fix();
    }
    log.write(channels::kMission, counts.close_utime, mission_message(header, counts.close_utime, mission_t::CLOSE));
    log.commit();
    progress.update(total);
    progress.finish();
    counts.events = log.events();
    return counts;
}

} // namespace geotraj::client
