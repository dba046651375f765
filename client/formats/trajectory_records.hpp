// A stored trajectory epoch (storage::TrajectoryEpochRow) as the record of each export format.
#pragma once

#include "client/formats/sbet.hpp"
#include "client/trajectory/body_motion.hpp"
#include "storage/solution.hpp"

#include <cstdint>

namespace geotraj::client {

// SBET: time in seconds of GPS week `gps_week` (beyond 604800 s after a week rollover, so it
// keeps increasing); velocity North, East, Down, positive towards north, east and down: SBET's
// x, y, z velocity are in the wander-angle local-level frame, whose x, y, z are North, East,
// Down when the wander angle is 0 (the reference file of ../shared/data/sbet agrees: heading
// 174.6 deg, x velocity -2.33 m/s, i.e. moving south); platform heading = yaw in (-pi, pi]
// (= true heading with wander 0); body acceleration and angular rate from body_motion.
SbetRecord sbet_record(const storage::TrajectoryEpochRow &row, const BodyMotion &motion, int64_t gps_week);

// smrmsg: the std of position and velocity (N, E, D) as stored, those of roll, pitch and yaw
// in arc-minutes (rad * 180 / pi * 60).
SmrmsgRecord smrmsg_record(const storage::TrajectoryEpochRow &row, int64_t gps_week);

// Seconds since the start of GPS week `gps_week`.
double gps_seconds_of_week(int64_t utime, int64_t gps_week);

} // namespace geotraj::client
