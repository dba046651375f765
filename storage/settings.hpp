// Settings as key/value text pairs (mission settings, a job's overrides), e.g.
// "lever_arm_m" -> "0.12,-0.40,-1.05". Ordered by key.
#pragma once

#include <map>
#include <string>

namespace geotraj::storage {

using Settings = std::map<std::string, std::string>;

} // namespace geotraj::storage
