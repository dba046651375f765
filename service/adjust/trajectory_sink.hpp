// Where the engine delivers the trajectory: epoch by epoch, in increasing time, as its output
// pass produces them, so that a long flight's trajectory is never held whole (a CSV file,
// SQLite rows, LCM chunks; or a vector when the caller wants one). With more than one thread
// the engine calls it from a thread of its own (never two calls at once, all before
// run_adjustment returns, the caller's thread waiting in it): a sink must not depend on the
// thread it is called from.
#pragma once

#include "service/adjust/result.hpp"

#include <functional>

namespace geotraj::adjust {

using TrajectorySink = std::function<void(const TrajectoryEpoch &)>;

} // namespace geotraj::adjust
