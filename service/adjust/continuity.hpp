// How continuous a trajectory is from one epoch to the next: a georeferenced point cloud shows
// a seam wherever the position steps by more than the trajectory's own velocity explains, or
// the velocity, attitude or standard deviations jump.
#pragma once

#include "service/adjust/result.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace geotraj::adjust {

// ContinuitySummary (result.hpp) holds:
//  max_position_step_m: max over consecutive epochs a, b of |dp - (v_a + v_b) / 2 (t_b - t_a)|,
//   dp the position difference in NED (the trapezoid rule, exact to (t_b - t_a)^3 times the jerk / 12)
//   (max_position_step_utime: the later epoch's time);
//  max_velocity_kink_mps, max_attitude_kink_rad: max of the second differences |v_c - 2 v_b + v_a| and of the rotation
//  angle between the
//   attitude increments of b -> c and a -> b, over three consecutive equally spaced epochs;
//  max_position_std_step_m: max change of the position std (3D) between consecutive epochs.
// Pairs of epochs further apart than max_interval_s (a break of the IMU data) are skipped.
// The same figures as the trajectory streams past, epoch by epoch in time order (it keeps the
// last two).
class ContinuityMeter {
public:
    explicit ContinuityMeter(double max_interval_s) : max_interval_s_(max_interval_s) {}
    void add(const TrajectoryEpoch &e);
    const ContinuitySummary &summary() const { return c_; }

private:
    double max_interval_s_;
    ContinuitySummary c_;
    std::optional<TrajectoryEpoch> a_, b_; // the epoch before the last, the last
};

ContinuitySummary continuity(const std::vector<TrajectoryEpoch> &trajectory, double max_interval_s);

} // namespace geotraj::adjust
