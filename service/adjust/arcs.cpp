#include "service/adjust/arcs.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/nav/time.hpp"

#include <algorithm>

namespace geotraj::adjust {

namespace {

// The first samples of the arcs of one stretch of IMU data [first, last).
void split_stretch(const std::vector<nav::ImuSample> &imu, std::size_t first, std::size_t last, int64_t length,
                   std::vector<std::size_t> &begins) {
    const int64_t t0 = imu[first].utime - nav::s_to_utime(imu[first].dt_s);
    const int64_t t_end = imu[last - 1].utime;
    const std::size_t stretch_start = begins.size();
    begins.push_back(first);
    // Split points: the first sample whose end reaches each multiple of the arc length.
    int64_t next = t0 + length;
    for (std::size_t i = first; i < last; ++i) {
        if (imu[i].utime >= next && i + 1 < last) {
            begins.push_back(i + 1);
            next = imu[i].utime + length;
        }
    }
    // A short remainder joins the previous arc.
    if (begins.size() > stretch_start + 1) {
        const int64_t last_start = imu[begins.back() - 1].utime;
        if (t_end - last_start < length / 2) {
            begins.pop_back();
        }
    }
}

} // namespace

std::vector<Arc> make_arcs(const PreparedInput &input, double arc_length_s) {
    const auto &imu = input.imu;
    std::vector<std::size_t> stretch = {0};
    stretch.insert(stretch.end(), input.breaks.begin(), input.breaks.end());
    stretch.push_back(imu.size());

    std::vector<std::size_t> begins;
    std::vector<char> after_break;
    for (std::size_t s = 0; s + 1 < stretch.size(); ++s) {
        const std::size_t first = stretch[s], last = stretch[s + 1];
        const int64_t span = imu[last - 1].utime - (imu[first].utime - nav::s_to_utime(imu[first].dt_s));
        const int64_t length = arc_length_s > 0.0 ? nav::s_to_utime(arc_length_s) : span + 1;
        const std::size_t n = begins.size();
        split_stretch(imu, first, last, length, begins);
        after_break.resize(begins.size(), 0);
        after_break[n] = s > 0 ? 1 : 0;
    }

    std::vector<Arc> arcs;
    for (std::size_t k = 0; k < begins.size(); ++k) {
        Arc a;
        a.imu_begin = begins[k];
        a.imu_end = k + 1 < begins.size() ? begins[k + 1] : imu.size();
        a.after_break = after_break[k] != 0;
        // An arc starts where its first interval starts: the previous sample, or after a break
        // (and at the very start) the sample's own interval before it.
        const nav::ImuSample &first = imu[a.imu_begin];
        a.start_utime =
            a.imu_begin == 0 || a.after_break ? first.utime - nav::s_to_utime(first.dt_s) : imu[a.imu_begin - 1].utime;
        a.end_utime = imu[a.imu_end - 1].utime;
        arcs.push_back(a);
    }
    // DGPS fixes per arc: (start, end], the first arc of a stretch closed at its start (the
    // prepared fixes lie within the stretches).
    const auto &dgps = input.dgps;
    std::size_t j = 0;
    for (std::size_t k = 0; k < arcs.size(); ++k) {
        arcs[k].dgps_begin = j;
        while (j < dgps.size() && dgps[j].utime <= arcs[k].end_utime) {
            ++j;
        }
        arcs[k].dgps_end = j;
    }
    return arcs;
}

std::span<const nav::DgpsFix> stretch_fixes(const PreparedInput &input, const std::vector<Arc> &arcs, std::size_t k) {
    std::size_t first = k, last = k;
    while (first > 0 && !arcs[first].after_break) {
        --first;
    }
    while (last + 1 < arcs.size() && !arcs[last + 1].after_break) {
        ++last;
    }
    return std::span<const nav::DgpsFix>(input.dgps)
        .subspan(arcs[first].dgps_begin, arcs[last].dgps_end - arcs[first].dgps_begin);
}

void check_stretches(const PreparedInput &input, const std::vector<Arc> &arcs) {
    constexpr std::size_t kMinFixes = 3;
    for (std::size_t k = 0; k < arcs.size();) {
        std::size_t end = k + 1;
        while (end < arcs.size() && !arcs[end].after_break) {
            ++end;
        }
        const std::size_t fixes = arcs[end - 1].dgps_end - arcs[k].dgps_begin;
        if (fixes < kMinFixes && !input.breaks.empty()) {
            throw AdjustError(
                "the IMU data from " + format_gps_time(arcs[k].start_utime) + " to " +
                format_gps_time(arcs[end - 1].end_utime) + ", cut off by IMU gaps longer than max_imu_gap_s, has " +
                std::to_string(fixes) + (fixes == 1 ? " DGPS fix" : " DGPS fixes") +
                ": too few to solve it on its own (at least " + std::to_string(kMinFixes) + "); cut it from the data");
        }
        k = end;
    }
}

} // namespace geotraj::adjust
