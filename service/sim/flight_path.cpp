#include "service/sim/flight_path.hpp"

#include "service/sim/quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace geotraj::sim {

namespace {

constexpr double kPi = std::numbers::pi;

// The raised-cosine functions of a ramp of duration T, w = pi/T, tau in [0, T]: sin(w tau),
// sin^2(w tau/2) = (1 - cos(w tau))/2 and cos^2(w tau/2) = (1 + cos(w tau))/2, evaluated from the
// nearer end of the ramp (with u = T - tau past the middle: sin(w tau) = sin(w u), sin(w tau/2) =
// cos(w u/2)), so they keep full relative precision where they vanish.
struct RampTrig {
    double sin_wt = 0.0;
    double sin2_half = 0.0;
    double cos2_half = 1.0;
};

RampTrig ramp_trig(double tau, double T) {
    const double w = kPi / T;
    RampTrig r;
    if (tau <= 0.5 * T) {
        const double a = w * tau;
        const double sh = std::sin(0.5 * a), ch = std::cos(0.5 * a);
        r.sin_wt = std::sin(a);
        r.sin2_half = sh * sh;
        r.cos2_half = ch * ch;
    } else {
        const double b = w * (T - tau);
        const double sh = std::sin(0.5 * b), ch = std::cos(0.5 * b);
        r.sin_wt = std::sin(b);
        r.sin2_half = ch * ch;
        r.cos2_half = sh * sh;
    }
    return r;
}

// Heading on a turn-rate ramp of rate R, tau in [0, T]: the integral of
// psidot = R (1 -+ cos(w tau)) / 2 is R/2 (tau -+ sin(w tau)/w).
double ramp_heading(const FlightSegment &s, double tau, const RampTrig &r) {
    const double w = kPi / s.T_s;
    const double sign = s.kind == SegmentKind::RampIn ? -1.0 : 1.0;
    return s.psi0_rad + 0.5 * s.rate_radps * (tau + sign * r.sin_wt / w);
}

// Planar displacement over [0, tau] of a ramp: integral of V_c (cos psi, sin psi), composite
// 8-point Gauss-Legendre on panels no longer than min(1 s, T/4). The integrand is entire with
// frequencies below max(|R|, pi/T), so the panel error (Abramowitz & Stegun eq. 25.4.30,
// ~ (h w)^16 / 10^22) is far below 1e-12 m.
Eigen::Vector2d ramp_displacement(const FlightSegment &s, double tau) {
    static const GaussLegendre kRule = gauss_legendre(8);
    if (tau <= 0.0) {
        return Eigen::Vector2d::Zero();
    }
    const double panel_max = std::min(1.0, 0.25 * s.T_s);
    const int panels = std::max(1, static_cast<int>(std::ceil(tau / panel_max)));
    const double h = tau / panels;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int p = 0; p < panels; ++p) {
        sum += integrate(kRule, p * h, (p + 1) * h, [&](double x) {
            const double psi = ramp_heading(s, x, ramp_trig(x, s.T_s));
            return Eigen::Vector2d(std::cos(psi), std::sin(psi));
        });
    }
    return s.speed_mps * sum;
}

FlightSegment make_segment(SegmentKind kind, double t0, double T, double psi0, double rate, double speed,
                           const Eigen::Vector2d &ne0, int index) {
    FlightSegment s;
    s.kind = kind;
    s.t0_s = t0;
    s.T_s = T;
    s.t1_s = t0 + T;
    s.psi0_rad = psi0;
    s.rate_radps = rate;
    s.speed_mps = speed;
    s.ne0_m = ne0;
    s.index = index;
    return s;
}

// Builds a path piece by piece, carrying time, heading and position from one segment to the next.
struct PathBuilder {
    std::vector<FlightSegment> segs;
    double t = 0.0;
    double psi = 0.0;
    Eigen::Vector2d ne = Eigen::Vector2d::Zero();

    void add(SegmentKind kind, double T, double rate, double speed, int index) {
        if (T <= 0.0) {
            return; // e.g. an arc of zero length when the ramps alone make the turn
        }
        segs.push_back(make_segment(kind, t, T, psi, rate, speed, ne, index));
        const PlanarState end = planar_state_at(segs.back(), T);
        t += T;
        psi = end.psi_rad;
        ne = end.ne_m;
    }

    // A turn of `angle` (rad, > 0) at signed rate R: ramp-in, arc, ramp-out. The ramps each
    // turn R T_r / 2, so the arc lasts angle/|R| - T_r; the final heading is set exactly.
    void add_turn(double angle, double R, double ramp_s, double speed, int index) {
        const double psi_end = psi + std::copysign(angle, R);
        const double arc_s = angle / std::abs(R) - ramp_s;
        add(SegmentKind::RampIn, ramp_s, R, speed, index);
        add(SegmentKind::Arc, arc_s, R, speed, index);
        add(SegmentKind::RampOut, ramp_s, R, speed, index);
        psi = psi_end;
    }
};

// Cross-track displacement of a right turn from heading 0 (a 180 deg turn, or two 90 deg
// turns with a crossover of length cross_m between them).
double turn_lateral_m(double R, double ramp_s, double speed, bool split, double cross_m) {
    PathBuilder b;
    if (split) {
        b.add_turn(0.5 * kPi, R, ramp_s, speed, 0);
        b.add(SegmentKind::Crossover, cross_m / speed, 0.0, speed, 0);
        b.add_turn(0.5 * kPi, R, ramp_s, speed, 0);
    } else {
        b.add_turn(kPi, R, ramp_s, speed, 0);
    }
    return b.ne.y();
}

// The turn rate of a level coordinated turn at the maximum bank: lift balances gravity,
// L cos(bank) = m g0, and supplies the centripetal force, L sin(bank) = m V psidot, so
// R = g0 tan(bank) / V.
double max_turn_rate(const FlightPlan &p) { return kStandardGravity * std::tan(p.max_bank_rad) / p.speed_mps; }

std::string fmt(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
}

} // namespace

const char *segment_kind_name(SegmentKind kind) {
    switch (kind) {
    case SegmentKind::Static:
        return "static";
    case SegmentKind::Accelerate:
        return "accelerate";
    case SegmentKind::Line:
        return "line";
    case SegmentKind::RampIn:
        return "ramp-in";
    case SegmentKind::Arc:
        return "arc";
    case SegmentKind::RampOut:
        return "ramp-out";
    case SegmentKind::Crossover:
        return "crossover";
    }
    return "?";
}

double min_line_spacing_m(const FlightPlan &plan) {
    validate_flight_plan(plan);
    const double R = max_turn_rate(plan);
    if (kPi / R < plan.roll_ramp_s) {
        throw std::invalid_argument("flight plan: the roll ramp of " + fmt(plan.roll_ramp_s) +
                                    " s is longer than a whole 180 deg turn at the maximum bank (" + fmt(kPi / R) +
                                    " s); shorten the ramp");
    }
    return turn_lateral_m(R, plan.roll_ramp_s, plan.speed_mps, false, 0.0);
}

FlightPath build_flight_path(const FlightPlan &plan) {
    FlightPath path;
    path.min_spacing_m = min_line_spacing_m(plan); // validates
    const double V = plan.speed_mps;
    const double Tr = plan.roll_ramp_s;
    const double R_max = max_turn_rate(plan);
    double R = R_max;
    double cross_m = 0.0;
    bool split = false;
    if (plan.lines > 1) {
        const double d = plan.line_spacing_m;
        if (d < path.min_spacing_m * (1.0 - 1e-12)) {
            throw std::invalid_argument("flight plan: line spacing " + fmt(d) + " m is below the minimum " +
                                        fmt(path.min_spacing_m) + " m of a 180 deg turn at " + fmt(V) +
                                        " m/s with a maximum bank of " + fmt(plan.max_bank_rad / kDegToRad) +
                                        " deg and a " + fmt(Tr) + " s roll ramp");
        }
        // Two 90 deg turns at full bank need an arc each (pi/(2R) >= T_r) to exist.
        const bool split_possible = 0.5 * kPi / R_max >= Tr;
        const double d_split =
            split_possible ? turn_lateral_m(R_max, Tr, V, true, 0.0) : std::numeric_limits<double>::infinity();
        if (d > d_split) {
            split = true;
            cross_m = d - d_split;
        } else if (d > path.min_spacing_m) {
            // Reduce the turn rate until the 180 deg turn spans d: the lateral offset
            // 2 (V/R + p) decreases monotonically with R, so bisect on [V/d, R_max]
            // (at R = V/d the offset exceeds 2 d).
            double lo = V / d, hi = R_max;
            for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
                const double mid = 0.5 * (lo + hi);
                (turn_lateral_m(mid, Tr, V, false, 0.0) > d ? lo : hi) = mid;
            }
            R = hi;
        }
    }
    path.turn_rate_radps = R;
    path.crossover_m = cross_m;

    PathBuilder b;
    b.psi = plan.heading0_rad;
    if (plan.static_s > 0.0) {
        b.add(SegmentKind::Static, plan.static_s, 0.0, V, -1);
        b.add(SegmentKind::Accelerate, plan.accel_s, 0.0, V, -1);
    }
    for (int k = 0; k < plan.lines; ++k) {
        b.add(SegmentKind::Line, plan.line_length_m / V, 0.0, V, k);
        if (k + 1 == plan.lines) {
            break;
        }
        const bool right = (k % 2 == 0) == plan.first_turn_right;
        const double Rs = right ? R : -R;
        if (split) {
            b.add_turn(0.5 * kPi, Rs, Tr, V, k);
            b.add(SegmentKind::Crossover, cross_m / V, 0.0, V, k);
            b.add_turn(0.5 * kPi, Rs, Tr, V, k);
        } else {
            b.add_turn(kPi, Rs, Tr, V, k);
        }
    }
    path.pattern_end_s = b.t;
    path.end_s = plan.duration_s > 0.0 ? plan.duration_s : b.t;
    path.segments = std::move(b.segs);
    // Extend the last line or end the flight early: drop what starts after the end.
    while (path.segments.size() > 1 && path.segments.back().t0_s >= path.end_s) {
        path.segments.pop_back();
    }
    path.segments.back().t1_s = path.end_s;
    return path;
}

const FlightSegment &segment_at(const FlightPath &path, double t_s) {
    const auto it = std::upper_bound(path.segments.begin(), path.segments.end(), t_s,
                                     [](double t, const FlightSegment &s) { return t < s.t0_s; });
    return it == path.segments.begin() ? path.segments.front() : *(it - 1);
}

PlanarState planar_state(const FlightSegment &seg, double t_s) { return planar_state_at(seg, t_s - seg.t0_s); }

PlanarState planar_state_at(const FlightSegment &s, double tau) {
    const double V = s.speed_mps;
    PlanarState p;
    p.psi_rad = s.psi0_rad;
    p.ne_m = s.ne0_m;
    const Eigen::Vector2d dir(std::cos(s.psi0_rad), std::sin(s.psi0_rad));
    switch (s.kind) {
    case SegmentKind::Static:
        break;
    case SegmentKind::Accelerate: {
        // V = V_c (1 - cos(w tau))/2, w = pi/T; distance V_c/2 (tau - sin(w tau)/w)
        const double w = kPi / s.T_s;
        const RampTrig r = ramp_trig(tau, s.T_s);
        p.speed_mps = V * r.sin2_half;
        p.speed_rate_mps2 = 0.5 * V * w * r.sin_wt;
        p.ne_m += 0.5 * V * (tau - r.sin_wt / w) * dir;
        break;
    }
    case SegmentKind::Line:
    case SegmentKind::Crossover:
        p.speed_mps = V;
        p.ne_m += V * tau * dir;
        break;
    case SegmentKind::RampIn:
    case SegmentKind::RampOut: {
        // psidot = R (1 -+ cos(w tau))/2, psiddot = +- R w sin(w tau)/2 (raised-cosine ramp)
        const double w = kPi / s.T_s;
        const RampTrig r = ramp_trig(tau, s.T_s);
        const bool in = s.kind == SegmentKind::RampIn;
        p.speed_mps = V;
        p.psi_rad = ramp_heading(s, tau, r);
        p.psi_rate_radps = s.rate_radps * (in ? r.sin2_half : r.cos2_half);
        p.psi_acc_radps2 = (in ? 0.5 : -0.5) * s.rate_radps * w * r.sin_wt;
        p.ne_m += ramp_displacement(s, tau);
        break;
    }
    case SegmentKind::Arc: {
        // Circle of radius V/R: north V/R (sin psi - sin psi0), east -V/R (cos psi - cos psi0),
        // written with half-angle products to avoid cancellation at small tau.
        const double R = s.rate_radps;
        const double half = 0.5 * R * tau;
        const double m = s.psi0_rad + half;
        const double chord = 2.0 * V / R * std::sin(half);
        p.speed_mps = V;
        p.psi_rad = s.psi0_rad + R * tau;
        p.psi_rate_radps = R;
        p.ne_m += chord * Eigen::Vector2d(std::cos(m), std::sin(m));
        break;
    }
    }
    return p;
}

} // namespace geotraj::sim
