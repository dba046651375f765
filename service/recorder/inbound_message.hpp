// A decoded message on its way from the LCM thread to the database writer, with the time it
// was received (the receive clock the time checks compare sample times against).
#pragma once

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>
#include <geotraj/mission_t.hpp>

#include <chrono>
#include <cstddef>
#include <variant>

namespace geotraj::recorder {

using SteadyTime = std::chrono::steady_clock::time_point;

// The kinds of message the recorder listens to, one channel each.
enum class Kind : size_t { Imu, Dgps, Mission };
inline constexpr size_t kKinds = 3;

using Message = std::variant<geotraj::imu_t, geotraj::dgps_t, geotraj::mission_t>;

struct InboundMessage {
    Message message;
    SteadyTime received{};
};

} // namespace geotraj::recorder
