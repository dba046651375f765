#include "service/adjust/input_check.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/nav/time.hpp"

#include <algorithm>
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

// Increments for the `missing` samples between a and b, interpolating the rates linearly,
// written to out[0 .. missing).
void bridge(const nav::ImuSample &a, const nav::ImuSample &b, int64_t missing, nav::ImuSample *out) {
    const int64_t step = (b.utime - a.utime) / (missing + 1);
    for (int64_t j = 1; j <= missing; ++j) {
        const double w = static_cast<double>(j) / static_cast<double>(missing + 1);
        nav::ImuSample s;
        s.utime = a.utime + j * step;
        s.dt_s = static_cast<double>(step) * 1e-6;
        s.dtheta_b = ((1.0 - w) * a.dtheta_b / a.dt_s + w * b.dtheta_b / b.dt_s) * s.dt_s;
        s.dvel_b = ((1.0 - w) * a.dvel_b / a.dt_s + w * b.dvel_b / b.dt_s) * s.dt_s;
        out[j - 1] = s;
    }
}

// The time without samples between p and s (after s's own interval) and the samples it holds.
struct Interval {
    double gap_s = 0.0;
    int64_t missing = 0;
};

Interval interval_before(const nav::ImuSample &p, const nav::ImuSample &s) {
    Interval v;
    v.gap_s = static_cast<double>(s.utime - p.utime) * 1e-6 - s.dt_s;
    v.missing = static_cast<int64_t>(std::llround(v.gap_s / s.dt_s));
    return v;
}

// What a bridge may miss: the true rate during the gap lies somewhere between the rates
// either side, taken as uniform between them (the variance of a uniform distribution,
// (r_b - r_a)^2 / 12; Koch 1999, §2.4), spread over the three axes.
BridgeNoise bridge_noise(const nav::ImuSample &a, const nav::ImuSample &b, double gap_s, std::size_t imu_end) {
    const Eigen::Vector3d df = b.dvel_b / b.dt_s - a.dvel_b / a.dt_s;
    const Eigen::Vector3d dw = b.dtheta_b / b.dt_s - a.dtheta_b / a.dt_s;
    BridgeNoise n;
    n.imu_end = imu_end;
    n.begin_utime = a.utime;
    n.end_utime = b.utime;
    n.gap_s = gap_s;
    n.f_std_mps2 = df.norm() / std::sqrt(3.0 * 12.0);
    n.w_std_radps = dw.norm() / std::sqrt(3.0 * 12.0);
    return n;
}

// The IMU's own intervals against its time stamps, as the ratio sum(dt) / elapsed time over the
// consecutive samples without a gap between them, before any bridging. When they disagree by
// more than half a sample over those intervals, the time stamps (on the GNSS time scale) are
// taken as the truth: the mechanization is to run on the clock the DGPS fixes are on.
struct ClockCheck {
    double ratio = 1.0;
    double ppm = 0.0;
    bool rescale = false;
};

ClockCheck check_imu_clock(const std::vector<nav::ImuSample> &imu, double max_gap_s) {
    double sum_dt = 0.0, elapsed = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 1; i < imu.size(); ++i) {
        const Interval v = interval_before(imu[i - 1], imu[i]);
        if (v.missing == 0 && v.gap_s <= max_gap_s) {
            sum_dt += imu[i].dt_s;
            elapsed += static_cast<double>(imu[i].utime - imu[i - 1].utime) * 1e-6;
            ++n;
        }
    }
    ClockCheck c;
    if (n == 0 || !(elapsed > 0.0)) {
        return c;
    }
    c.ratio = sum_dt / elapsed;
    c.ppm = (c.ratio - 1.0) * 1e6;
    c.rescale = std::abs(sum_dt - elapsed) > 0.5 * sum_dt / static_cast<double>(n);
    return c;
}

double fix_std_scale(const AdjustConfig &config, int fix_type) {
    switch (fix_type) {
    case 1: // geotraj.dgps_t FIX_SINGLE
        return config.dgps_std_scale_single;
    case 2: // FIX_DGPS
        return config.dgps_std_scale_dgps;
    case 3: // FIX_FLOAT
        return config.dgps_std_scale_float;
    default: // FIX_FIXED
        return 1.0;
    }
}

} // namespace

PreparedInput prepare_input(const AdjustInput &input, const AdjustConfig &config) {
    AdjustInput copy = input;
    return prepare_input(std::move(copy), config);
}

PreparedInput prepare_input(AdjustInput &&input, const AdjustConfig &config) {
    if (input.imu.size() < 2) {
        throw AdjustError("no IMU data: the mission has " + std::to_string(input.imu.size()) + " IMU samples");
    }
    for (const nav::ImuSample &s : input.imu) {
        check_imu_sample(s);
    }
    PreparedInput out;
    const ClockCheck clock = check_imu_clock(input.imu, config.max_imu_gap_s);
    out.imu_clock_ppm = clock.ppm;
    out.imu_clock_corrected = clock.rescale;
    auto rescaled = [&](nav::ImuSample s) {
        if (clock.rescale) {
            s.dt_s /= clock.ratio;
        }
        return s;
    };
    // First the gaps: those bridged, those too long (a break), and where each sample goes.
    const std::size_t n = input.imu.size();
    std::size_t inserted = 0; // bridged samples before the current one
    nav::ImuSample p = rescaled(input.imu[0]);
    for (std::size_t i = 1; i < n; ++i) {
        const nav::ImuSample s = rescaled(input.imu[i]);
        if (s.utime <= p.utime) {
            throw AdjustError("IMU time does not increase at " + format_gps_time(s.utime) + " (previous sample at " +
                              format_gps_time(p.utime) + ")");
        }
        const auto [gap_s, missing] = interval_before(p, s);
        if (missing > 0 && gap_s > config.max_imu_gap_s) {
            out.gaps.push_back({p.utime, missing, gap_s, false});
            out.breaks.push_back(i + inserted);
        } else if (missing > 0) {
            inserted += static_cast<std::size_t>(missing);
            out.gaps.push_back({p.utime, missing, gap_s, true});
            out.bridge_noise.push_back(bridge_noise(p, s, gap_s, i + inserted));
            out.imu_missing += missing;
        }
        p = s;
    }
    // Then the samples, where they lie (the input's storage becomes the prepared input's: one
    // copy of a long flight, not two). Bridged samples are inserted from the back, each sample
    // moving up by the bridged samples before it, so that every sample is read before its place
    // is written; only a vector without room for them is reallocated.
    out.imu = std::move(input.imu);
    out.imu.reserve(n + inserted); // exactly (a resize alone may double the room)
    out.imu.resize(n + inserted);
    auto gap = out.gaps.rbegin(); // the gaps in reverse, as the samples are moved
    for (std::size_t i = n; i-- > 0;) {
        const nav::ImuSample s = rescaled(out.imu[i]);
        out.imu[i + inserted] = s;
        if (i == 0 || inserted == 0) {
            continue; // before the first bridged gap every sample is already in its place
        }
        const nav::ImuSample before = rescaled(out.imu[i - 1]);
        while (gap != out.gaps.rend() && !gap->bridged) {
            ++gap; // a break moves nothing
        }
        if (gap != out.gaps.rend() && gap->after_utime == before.utime) {
            const auto missing = static_cast<std::size_t>(gap->missing);
            inserted -= missing;
            bridge(before, s, gap->missing, &out.imu[i + inserted]);
            ++gap;
        }
    }
    mount_imu(out.imu, config.imu_mounting); // sensor axes into body FRD

    // The IMU data cover [start of the first interval, last sample], less the breaks.
    const int64_t t_begin = out.imu.front().utime - nav::s_to_utime(out.imu.front().dt_s);
    const int64_t t_end = out.imu.back().utime;
    auto in_break = [&](int64_t t) {
        for (const std::size_t b : out.breaks) {
            const nav::ImuSample &first = out.imu[b];
            if (t > out.imu[b - 1].utime && t < first.utime - nav::s_to_utime(first.dt_s)) {
                return true;
            }
        }
        return false;
    };
    const int64_t offset_us = std::llround(config.gnss_time_offset_s * 1e6); // |offset| <= 1 s (validate)
    for (std::size_t i = 0; i < input.dgps.size(); ++i) {
        nav::DgpsFix f = input.dgps[i];
        if (i > 0 && input.dgps[i].utime <= input.dgps[i - 1].utime) {
            throw AdjustError("DGPS time does not increase at " + format_gps_time(f.utime));
        }
        if (f.fix_type < 0 || f.fix_type > 4) {
            throw AdjustError("DGPS fix at " + format_gps_time(f.utime) + " has fix_type " +
                              std::to_string(f.fix_type) + ", not one of geotraj.dgps_t FIX_NONE..FIX_FIXED (0..4)");
        }
        if (f.fix_type == 0) { // geotraj.dgps_t FIX_NONE: the receiver had no position
            ++out.dgps_counts.no_position;
            continue;
        }
        check_dgps_fix(f);
        f.utime += offset_us; // the known IMU-GNSS timing offset
        if (f.utime < t_begin || f.utime > t_end || in_break(f.utime)) {
            ++out.dgps_counts.outside_imu;
            continue;
        }
        f.std_ned_m *= fix_std_scale(config, f.fix_type);
        ++out.dgps_counts.used_by_fix[static_cast<std::size_t>(f.fix_type)];
        out.dgps.push_back(f);
    }
    if (out.dgps.empty()) {
        if (input.dgps.empty()) {
            throw AdjustError("no DGPS data: the mission has no DGPS fixes");
        }
        if (out.dgps_counts.outside_imu == 0) {
            throw AdjustError("no DGPS fix has a position: all " + std::to_string(input.dgps.size()) +
                              " fixes are FIX_NONE");
        }
        throw AdjustError("no DGPS fix lies within the IMU data (" + format_gps_time(t_begin) + " to " +
                          format_gps_time(t_end) + ")");
    }
    return out;
}

InputFigures input_figures(const PreparedInput &in) {
    InputFigures f;
    for (const ImuGap &g : in.gaps) {
        ++(g.bridged ? f.imu_gaps_bridged : f.imu_gap_breaks);
        f.imu_gap_longest_s = std::max(f.imu_gap_longest_s, g.duration_s);
        f.imu_gap_total_s += g.duration_s;
    }
    f.imu_clock_ppm = in.imu_clock_ppm;
    f.imu_clock_corrected = in.imu_clock_corrected;
    const DgpsInputCounts &d = in.dgps_counts;
    f.dgps_fixed = d.used_by_fix[4]; // geotraj.dgps_t FIX_FIXED
    f.dgps_float = d.used_by_fix[3];
    f.dgps_code = d.used_by_fix[2];
    f.dgps_single = d.used_by_fix[1];
    f.dgps_no_position = d.no_position;
    f.dgps_outside_imu = d.outside_imu;
    return f;
}

std::string describe_input(const PreparedInput &in) {
    std::string out;
    auto add = [&](const char *format, auto... args) {
        char buf[256];
        std::snprintf(buf, sizeof buf, format, args...);
        out += buf;
    };
    const InputFigures f = input_figures(in);
    if (f.imu_gaps_bridged > 0) {
        const auto first = std::find_if(in.gaps.begin(), in.gaps.end(), [](const ImuGap &g) { return g.bridged; });
        add("bridged %" PRId64 " missing IMU samples in %" PRId64 " gaps (first after %s). ", in.imu_missing,
            f.imu_gaps_bridged, format_gps_time(first->after_utime).c_str());
    }
    for (const ImuGap &gap : in.gaps) {
        if (!gap.bridged) {
            add("IMU gap of %.3f s after %s: a new arc starts after it. ", gap.duration_s,
                format_gps_time(gap.after_utime).c_str());
        }
    }
    if (in.imu_clock_corrected) {
        add("the IMU's own sample intervals run %.1f ppm off its time stamps: rescaled to the time stamps. ",
            in.imu_clock_ppm);
    }
    const DgpsInputCounts &d = in.dgps_counts;
    if (d.no_position > 0) {
        add("%" PRId64 " DGPS records without a position (FIX_NONE) not used. ", d.no_position);
    }
    if (d.outside_imu > 0) {
        add("%" PRId64 " DGPS fixes outside the IMU data not used. ", d.outside_imu);
    }
    return out;
}

} // namespace geotraj::adjust
