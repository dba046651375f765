// Adjustment settings from a YAML file and from `--set key=value` overrides. The file is
// either a map of settings or has them in an `engine:` section (the geotrajd config format);
// every key goes through adjust::apply_setting, the one parser of setting values.
#pragma once

#include "service/adjust/adjust_config.hpp"

#include <string>
#include <string_view>

namespace geotraj::client {

// Defaults overridden by the file, then validated. A geotrajd config without an engine
// section gives the defaults. Lists (lever_arm_m: [x, y, z]) become
// "x,y,z". Throws std::runtime_error "FILE:LINE: <apply_setting's message>" for unknown keys
// and bad values, "cannot open FILE: ..." and "FILE: ..." otherwise.
adjust::AdjustConfig load_adjust_config(const std::string &path);

// Applies one "key=value" override (not validated: call adjust::validate after the last one).
// Throws std::invalid_argument with apply_setting's message.
void apply_key_value(adjust::AdjustConfig &config, std::string_view key_value);

} // namespace geotraj::client
