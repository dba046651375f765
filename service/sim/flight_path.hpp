// The planar path of a FlightPlan: heading psi(t) and speed V(t) piecewise in closed form,
// the position in metres north/east of the start as the integral of V (cos psi, sin psi),
// in closed form on straight segments and arcs, by Gauss-Legendre quadrature on the
// turn-rate ramps (no closed form there). Times in s from the flight start.
#pragma once

#include "service/sim/flight_plan.hpp"

#include <Eigen/Core>

#include <vector>

namespace geotraj::sim {

enum class SegmentKind {
    Static,     // at rest
    Accelerate, // V = V_c (1 - cos(pi tau/T)) / 2, straight
    Line,       // a survey line, straight at V_c
    RampIn,     // turn rate psidot = R (1 - cos(pi tau/T)) / 2
    Arc,        // constant turn rate R
    RampOut,    // turn rate psidot = R (1 + cos(pi tau/T)) / 2
    Crossover,  // straight at V_c between the two 90 deg halves of a wide turn
};

const char *segment_kind_name(SegmentKind kind);

struct FlightSegment {
    SegmentKind kind = SegmentKind::Line;
    double t0_s = 0.0;                               // start
    double T_s = 0.0;                                // planned duration: the shape of ramps depends on it
    double t1_s = 0.0;                               // actual end (the last segment ends with the flight)
    double psi0_rad = 0.0;                           // heading at t0, unwrapped (continuous over the flight)
    double rate_radps = 0.0;                         // turn rate R of the turn it belongs to, + = right; 0 else
    double speed_mps = 0.0;                          // cruise speed V_c
    Eigen::Vector2d ne0_m = Eigen::Vector2d::Zero(); // north, east of the start at t0
    int index = -1;                                  // line number of a Line, turn number of turn segments
};

// Planar kinematics at one instant.
struct PlanarState {
    Eigen::Vector2d ne_m = Eigen::Vector2d::Zero(); // north, east of the start, m
    double speed_mps = 0.0;                         // V
    double speed_rate_mps2 = 0.0;                   // dV/dt
    double psi_rad = 0.0;                           // heading, unwrapped
    double psi_rate_radps = 0.0;                    // dpsi/dt
    double psi_acc_radps2 = 0.0;                    // d2psi/dt2
};

struct FlightPath {
    std::vector<FlightSegment> segments; // contiguous, sorted by t0_s
    double end_s = 0.0;                  // end of the flight
    double pattern_end_s = 0.0;          // end of the planned pattern (>= end_s unless extended)
    double turn_rate_radps = 0.0;        // |R| of the turns' constant part
    double crossover_m = 0.0;            // straight between the turn halves (0: plain 180 deg turns)
    double min_spacing_m = 0.0;          // smallest line spacing possible at this speed and bank
};

// The segments of the plan (validated first). The 180 deg turn at the maximum bank gives a
// minimum line spacing d_min; a smaller spacing throws. A wider spacing is flown either as a
// 180 deg turn at a reduced, constant bank (while the spacing is below that of two 90 deg
// turns at full bank back to back), or as two 90 deg turns at full bank with a straight
// crossover between them.
FlightPath build_flight_path(const FlightPlan &plan);

// The smallest line spacing of the plan's speed, maximum bank and roll ramp, m.
double min_line_spacing_m(const FlightPlan &plan);

// The segment flown at t_s (the later one at a boundary); t_s is clamped to the flight.
const FlightSegment &segment_at(const FlightPath &path, double t_s);

// Planar state on a segment at time t_s from the flight start, or at tau_s from the segment's
// start (tau_s in [0, T_s]; beyond T_s only on straights). The second form keeps the full
// precision of short times (an ulp of t ~ 500 s is 1e-13 s, of tau ~ 5 s 1e-15 s).
PlanarState planar_state(const FlightSegment &seg, double t_s);
PlanarState planar_state_at(const FlightSegment &seg, double tau_s);

} // namespace geotraj::sim
