#include "service/adjust/input_check.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/nav/time.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace geotraj::adjust {

std::string format_gps_time(int64_t utime) {
    const int64_t week_us = nav::kSecondsPerWeek * nav::kMicrosPerSecond;
    const int64_t week = utime >= 0 ? utime / week_us : (utime - week_us + 1) / week_us;
    const double sow = static_cast<double>(utime - week * week_us) * 1e-6;
    char buf[80];
    std::snprintf(buf, sizeof buf, "GPS week %" PRId64 ", %.3f s", week, sow);
    return buf;
}

namespace {

bool finite(const Eigen::Vector3d &v) { return v.allFinite(); }

void check_imu_sample(const nav::ImuSample &s) {
    if (!finite(s.dtheta_b) || !finite(s.dvel_b) || !std::isfinite(s.dt_s)) {
        throw AdjustError("IMU sample at " + format_gps_time(s.utime) + " has a non-finite value");
    }
    if (!(s.dt_s > 0.0) || s.dt_s > 1.0) {
        throw AdjustError("IMU sample at " + format_gps_time(s.utime) +
                          " has an implausible interval dt = " + std::to_string(s.dt_s) + " s");
    }
}

void check_dgps_fix(const nav::DgpsFix &f) {
    if (!std::isfinite(f.pos.lat_rad) || !std::isfinite(f.pos.lon_rad) || !std::isfinite(f.pos.h_m) ||
        !finite(f.std_ned_m)) {
        throw AdjustError("DGPS fix at " + format_gps_time(f.utime) + " has a non-finite value");
    }
    if (!(f.std_ned_m.minCoeff() > 0.0)) {
        throw AdjustError("DGPS fix at " + format_gps_time(f.utime) + " has a standard deviation that is not positive");
    }
    if (f.has_velocity && (!finite(f.vel_n) || !finite(f.std_vel_ned_mps) || !(f.std_vel_ned_mps.minCoeff() > 0.0))) {
        throw AdjustError("DGPS fix at " + format_gps_time(f.utime) + " has an invalid velocity or velocity std");
    }
}

// Increments for the samples missing between a and b, interpolating the rates linearly.
void bridge(const nav::ImuSample &a, const nav::ImuSample &b, int64_t missing, std::vector<nav::ImuSample> &out) {
    const int64_t step = (b.utime - a.utime) / (missing + 1);
    for (int64_t j = 1; j <= missing; ++j) {
        const double w = static_cast<double>(j) / static_cast<double>(missing + 1);
        nav::ImuSample s;
        s.utime = a.utime + j * step;
        s.dt_s = static_cast<double>(step) * 1e-6;
        s.dtheta_b = ((1.0 - w) * a.dtheta_b / a.dt_s + w * b.dtheta_b / b.dt_s) * s.dt_s;
        s.dvel_b = ((1.0 - w) * a.dvel_b / a.dt_s + w * b.dvel_b / b.dt_s) * s.dt_s;
        out.push_back(s);
    }
}

} // namespace

PreparedInput prepare_input(const AdjustInput &input, const AdjustConfig &config) {
    if (input.imu.size() < 2) {
        throw AdjustError("no IMU data: the mission has " + std::to_string(input.imu.size()) + " IMU samples");
    }
    PreparedInput out;
    out.imu.reserve(input.imu.size());
    for (std::size_t i = 0; i < input.imu.size(); ++i) {
        const nav::ImuSample &s = input.imu[i];
        check_imu_sample(s);
        if (i > 0) {
            const nav::ImuSample &p = input.imu[i - 1];
            if (s.utime <= p.utime) {
                throw AdjustError("IMU time does not increase at " + format_gps_time(s.utime) +
                                  " (previous sample at " + format_gps_time(p.utime) + ")");
            }
            const double gap_s = static_cast<double>(s.utime - p.utime) * 1e-6 - s.dt_s;
            if (gap_s > config.max_imu_gap_s) {
                throw AdjustError("IMU gap of " + std::to_string(gap_s) + " s after " + format_gps_time(p.utime) +
                                  " is longer than the limit max_imu_gap_s = " + std::to_string(config.max_imu_gap_s) +
                                  " s");
            }
            const auto missing = static_cast<int64_t>(std::llround(gap_s / s.dt_s));
            if (missing > 0) {
                bridge(p, s, missing, out.imu);
                out.gaps.push_back({p.utime, missing});
                out.imu_missing += missing;
            }
        }
        out.imu.push_back(s);
    }
    mount_imu(out.imu, config.imu_mounting); // sensor axes into body FRD
    const int64_t t_begin = out.imu.front().utime - nav::s_to_utime(out.imu.front().dt_s);
    const int64_t t_end = out.imu.back().utime;
    const int64_t offset_us = std::llround(config.gnss_time_offset_s * 1e6); // |offset| <= 1 s (validate)
    for (std::size_t i = 0; i < input.dgps.size(); ++i) {
        nav::DgpsFix f = input.dgps[i];
        check_dgps_fix(f);
        f.utime += offset_us; // the known IMU-GNSS timing offset
        if (i > 0 && input.dgps[i].utime <= input.dgps[i - 1].utime) {
            throw AdjustError("DGPS time does not increase at " + format_gps_time(f.utime));
        }
        if (f.utime >= t_begin && f.utime <= t_end) {
            out.dgps.push_back(f);
        }
    }
    if (out.dgps.empty()) {
        throw AdjustError(input.dgps.empty() ? "no DGPS data: the mission has no DGPS fixes"
                                             : "no DGPS fix lies within the IMU data (" + format_gps_time(t_begin) +
                                                   " to " + format_gps_time(t_end) + ")");
    }
    return out;
}

} // namespace geotraj::adjust
