// The partition of a mission into arcs (DESIGN.md, "The estimation", 6): consecutive runs of
// IMU samples, each with its own 9 initial unknowns; one arc spanning the mission is the
// paper's formulation.
#pragma once

#include "service/adjust/problem.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace geotraj::adjust {

struct Arc {
    std::size_t imu_begin = 0;  // first IMU sample of the arc
    std::size_t imu_end = 0;    // one past the last
    int64_t start_utime = 0;    // time of the arc's initial state (start of imu_begin's interval)
    int64_t end_utime = 0;      // time of the last sample
    std::size_t dgps_begin = 0; // DGPS fixes in (start, end]; the first arc of a stretch also takes start itself
    std::size_t dgps_end = 0;
    bool after_break = false; // the first arc after an IMU gap too long to bridge: no tie to the one before
};

// Arcs of about arc_length_s (0 = one arc per stretch of IMU data); a remainder shorter than
// half an arc joins the last full arc. Each break of the IMU data (a gap longer than
// max_imu_gap_s) ends the arcs of the stretch before it.
std::vector<Arc> make_arcs(const PreparedInput &input, double arc_length_s);

// The DGPS fixes of the stretch of IMU data (between breaks) that arc k belongs to.
std::span<const nav::DgpsFix> stretch_fixes(const PreparedInput &input, const std::vector<Arc> &arcs, std::size_t k);

// Throws AdjustError when a stretch of IMU data between breaks has too few DGPS fixes to fix
// its initial values on its own (fewer than 3 epochs for its 9 initial unknowns).
void check_stretches(const PreparedInput &input, const std::vector<Arc> &arcs);

} // namespace geotraj::adjust
