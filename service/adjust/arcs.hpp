// The partition of a mission into arcs (DESIGN.md, "The estimation", 6): consecutive runs of
// IMU samples, each with its own 9 initial unknowns; one arc spanning the mission is the
// paper's formulation.
#pragma once

#include "service/adjust/problem.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace geotraj::adjust {

struct Arc {
    std::size_t imu_begin = 0;  // first IMU sample of the arc
    std::size_t imu_end = 0;    // one past the last
    int64_t start_utime = 0;    // time of the arc's initial state (start of imu_begin's interval)
    int64_t end_utime = 0;      // time of the last sample
    std::size_t dgps_begin = 0; // DGPS fixes in (start, end] (the first arc also takes start itself)
    std::size_t dgps_end = 0;
};

// Arcs of about arc_length_s (0 = one arc); a remainder shorter than half an arc joins the
// last full arc.
std::vector<Arc> make_arcs(const PreparedInput &input, double arc_length_s);

} // namespace geotraj::adjust
