#include "service/sim/flight_plan.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace geotraj::sim {

namespace {

void require(bool ok, const std::string &what) {
    if (!ok) {
        throw std::invalid_argument("flight plan: " + what);
    }
}

} // namespace

void validate_flight_plan(const FlightPlan &p) {
    require(std::isfinite(p.lat0_rad) && std::abs(p.lat0_rad) < 89.0 * kDegToRad,
            "lat0 must be finite and within +-89 deg (got " + std::to_string(p.lat0_rad / kDegToRad) + " deg)");
    require(std::isfinite(p.lon0_rad), "lon0 must be finite");
    require(std::isfinite(p.h0_m) && p.h0_m > -1000.0 && p.h0_m < 50'000.0,
            "height must be in (-1000, 50000) m (got " + std::to_string(p.h0_m) + " m)");
    require(std::isfinite(p.heading0_rad), "heading0 must be finite");
    require(std::isfinite(p.speed_mps) && p.speed_mps > 0.0,
            "speed must be positive (got " + std::to_string(p.speed_mps) + " m/s)");
    require(std::isfinite(p.max_bank_rad) && p.max_bank_rad > 0.0 && p.max_bank_rad < 80.0 * kDegToRad,
            "max bank must be in (0, 80) deg (got " + std::to_string(p.max_bank_rad / kDegToRad) + " deg)");
    require(std::isfinite(p.roll_ramp_s) && p.roll_ramp_s > 0.0,
            "roll ramp must be positive (got " + std::to_string(p.roll_ramp_s) + " s)");
    require(std::isfinite(p.static_s) && p.static_s >= 0.0,
            "static period must be >= 0 (got " + std::to_string(p.static_s) + " s)");
    require(p.static_s == 0.0 || (std::isfinite(p.accel_s) && p.accel_s > 0.0),
            "acceleration time must be positive when there is a static period (got " + std::to_string(p.accel_s) +
                " s)");
    require(std::isfinite(p.line_length_m) && p.line_length_m > 0.0,
            "line length must be positive (got " + std::to_string(p.line_length_m) + " m)");
    require(std::isfinite(p.line_spacing_m) && p.line_spacing_m > 0.0,
            "line spacing must be positive (got " + std::to_string(p.line_spacing_m) + " m)");
    require(p.lines >= 1 && p.lines <= 10'000,
            "number of lines must be in [1, 10000] (got " + std::to_string(p.lines) + ")");
    require(std::isfinite(p.duration_s) && p.duration_s >= 0.0,
            "duration must be >= 0 (got " + std::to_string(p.duration_s) + " s)");
    const double cruise_from_s = p.static_s > 0.0 ? p.static_s + p.accel_s : 0.0;
    double previous_end_s = cruise_from_s, h_m = p.h0_m;
    for (const HeightChange &c : p.height_changes) {
        require(std::isfinite(c.start_s) && std::isfinite(c.duration_s) && std::isfinite(c.dh_m) &&
                    c.duration_s > 0.0 && c.start_s >= previous_end_s,
                "height changes must be finite, last > 0 s, lie in time order after the acceleration run and not "
                "overlap (one at " +
                    std::to_string(c.start_s) + " s)");
        // the steepest rate, dh S'(1/2) / T with S'(1/2) = 15/8, below half the cruise speed
        require(std::abs(c.dh_m) * 1.875 / c.duration_s < 0.5 * p.speed_mps,
                "a height change of " + std::to_string(c.dh_m) + " m in " + std::to_string(c.duration_s) +
                    " s is steeper than half the cruise speed");
        h_m += c.dh_m;
        require(h_m > -1000.0 && h_m < 50'000.0, "the height changes leave (-1000, 50000) m");
        previous_end_s = c.start_s + c.duration_s;
    }
}

} // namespace geotraj::sim
