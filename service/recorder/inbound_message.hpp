// A decoded message on its way from the LCM thread to the database writer.
#pragma once

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>
#include <geotraj/mission_t.hpp>

#include <variant>

namespace geotraj::recorder {

using InboundMessage = std::variant<geotraj::imu_t, geotraj::dgps_t, geotraj::mission_t>;

} // namespace geotraj::recorder
