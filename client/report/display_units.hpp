// Estimated sensor errors in the units people read them in: mGal for accelerometer biases,
// deg/h for gyro biases, ppm for scale factors (SI inside, these only at the edges).
#pragma once

#include "service/adjust/result.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace geotraj::client {

struct DisplayParameter {
    std::string name;
    double value = 0.0;
    double std = 0.0;
    std::string unit;
};

// The parameter converted from its SI unit; units without a display form pass unchanged.
DisplayParameter to_display_units(const adjust::EstimatedParameter &p);

// {name, value, std, unit (SI), display_value, display_std, display_unit}: one estimated
// parameter in the --json output of `geotraj adjust` and `geotraj show`.
nlohmann::ordered_json parameter_json(const adjust::EstimatedParameter &p);

} // namespace geotraj::client
