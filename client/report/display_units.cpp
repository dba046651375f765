#include "client/report/display_units.hpp"

#include <cmath>

namespace geotraj::client {

namespace {
constexpr double kRadpsToDegph = 180.0 / M_PI * 3600.0;
} // namespace

DisplayParameter to_display_units(const adjust::EstimatedParameter &p) {
    double factor = 1.0;
    std::string unit = p.unit;
    if (p.unit == "m/s^2") {
        factor = 1e5; // 1 mGal = 1e-5 m/s^2
        unit = "mGal";
    } else if (p.unit == "rad/s") {
        factor = kRadpsToDegph;
        unit = "deg/h";
    } else if (p.unit == "1") {
        factor = 1e6;
        unit = "ppm";
    } else if (p.unit == "rad/s/(m/s^2)") {
        factor = kRadpsToDegph;
        unit = "deg/h/(m/s^2)";
    } else if (p.unit == "rad/s/(m/s^2)^2") {
        factor = kRadpsToDegph;
        unit = "deg/h/(m/s^2)^2";
    }
    return {p.name, p.value * factor, p.std * factor, unit};
}

nlohmann::ordered_json parameter_json(const adjust::EstimatedParameter &p) {
    const DisplayParameter d = to_display_units(p);
    return {{"name", p.name},           {"value", p.value},     {"std", p.std},          {"unit", p.unit},
            {"display_value", d.value}, {"display_std", d.std}, {"display_unit", d.unit}};
}

} // namespace geotraj::client
