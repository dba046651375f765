// The configuration of a simulated survey flight: an optional static period on the ground,
// an acceleration run, then `lines` parallel straight lines joined by 180 deg turns that
// alternate right and left (a serpentine pattern), at constant speed, at constant height but
// for the climbs and descents asked for.
// Angles in rad, lengths in m, times in s; defaults are a small photogrammetry block.
#pragma once

#include <vector>

#include <numbers>

namespace geotraj::sim {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;

// Standard gravity g0, m/s^2 (CGPM 1901): the constant of the coordinated-turn bank angle.
inline constexpr double kStandardGravity = 9.80665;

// A climb (dh_m > 0) or descent: the height changes by dh_m over [start_s, start_s + duration_s]
// as h0 + dh_m S(u), u = (t - start_s) / duration_s, with the quintic smoothstep
// S(u) = 10u^3 - 15u^4 + 6u^5, whose rate and acceleration are zero at both ends (so the
// specific force is continuous). The pitch follows the flight-path angle atan(hdot / V).
struct HeightChange {
    double start_s = 0.0;
    double duration_s = 60.0;
    double dh_m = 0.0;
};

struct FlightPlan {
    double lat0_rad = 48.78 * kDegToRad;    // start latitude (WGS84)
    double lon0_rad = 9.18 * kDegToRad;     // start longitude
    double h0_m = 1500.0;                   // ellipsoidal height at the start
    double heading0_rad = 0.0;              // heading of the first line, from north towards east
    double speed_mps = 70.0;                // cruise speed V
    double max_bank_rad = 20.0 * kDegToRad; // bank of the turns' constant-rate part; never exceeded
    double roll_ramp_s = 5.0;               // raised-cosine ramp of the turn rate into and out of a turn
    double static_s = 0.0;                  // time at rest before the flight (0: start at cruise speed)
    double accel_s = 60.0;                  // raised-cosine speed ramp 0 -> V, flown only if static_s > 0
    double line_length_m = 10'000.0;        // length of each straight line
    double line_spacing_m = 3000.0;         // distance between neighbouring lines
    int lines = 3;                          // number of lines
    bool first_turn_right = true;           // the turns alternate starting with this one
    double duration_s = 0.0;                // 0: end of the pattern; longer: the last line is extended;
                                            // shorter: the flight ends early
    // Climbs and descents, in time order, not overlapping, flown at cruise speed (after the
    // static period and the acceleration run); none: constant height.
    std::vector<HeightChange> height_changes;
};

// Throws std::invalid_argument naming the first field out of range.
void validate_flight_plan(const FlightPlan &plan);

} // namespace geotraj::sim
