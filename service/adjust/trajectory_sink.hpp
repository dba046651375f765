// Where the engine delivers the trajectory: epoch by epoch, in increasing time, as its output
// pass produces them, so that a long flight's trajectory is never held whole (a CSV file,
// SQLite rows, LCM chunks; or a vector when the caller wants one).
#pragma once

#include "service/adjust/result.hpp"

#include <functional>

namespace geotraj::adjust {

using TrajectorySink = std::function<void(const TrajectoryEpoch &)>;

} // namespace geotraj::adjust
