#include "service/adjust/arcs.hpp"

#include "service/nav/time.hpp"

#include <algorithm>

namespace geotraj::adjust {

std::vector<Arc> make_arcs(const PreparedInput &input, double arc_length_s) {
    const auto &imu = input.imu;
    const int64_t t0 = imu.front().utime - nav::s_to_utime(imu.front().dt_s);
    const int64_t t_end = imu.back().utime;
    const int64_t length = arc_length_s > 0.0 ? nav::s_to_utime(arc_length_s) : (t_end - t0 + 1);

    // Split points: the first sample whose end reaches each multiple of the arc length.
    std::vector<std::size_t> begins = {0};
    int64_t next = t0 + length;
    for (std::size_t i = 0; i < imu.size(); ++i) {
        if (imu[i].utime >= next && i + 1 < imu.size()) {
            begins.push_back(i + 1);
            next = imu[i].utime + length;
        }
    }
    // A short remainder joins the previous arc.
    if (begins.size() > 1) {
        const int64_t last_start = imu[begins.back() - 1].utime;
        if (t_end - last_start < length / 2) {
            begins.pop_back();
        }
    }

    std::vector<Arc> arcs;
    for (std::size_t k = 0; k < begins.size(); ++k) {
        Arc a;
        a.imu_begin = begins[k];
        a.imu_end = k + 1 < begins.size() ? begins[k + 1] : imu.size();
        a.start_utime = a.imu_begin == 0 ? t0 : imu[a.imu_begin - 1].utime;
        a.end_utime = imu[a.imu_end - 1].utime;
        arcs.push_back(a);
    }
    // DGPS fixes per arc: (start, end], the first arc closed at its start.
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

} // namespace geotraj::adjust
