// The body-frame acceleration and angular rate of a stored trajectory epoch, from the
// differences to its neighbours (the trajectory stores position, velocity and attitude only).
// Central differences, O(dt^2); one-sided at the ends of the trajectory.
//   acceleration  a^b = C_n^b dv^n/dt                      (kinematic, gravity excluded)
//   angular rate  w_nb^b: C_b^n(t2) = C_b^n(t1) exp([w_nb^b x] (t2 - t1)), the integral of
//                 dC_b^n/dt = C_b^n [w_nb^b x] (Groves 2013 section 2.4.1): the rotation
//                 of the body with respect to the local NED frame; a gyro would also sense
//                 the earth and transport rates (< 1e-4 rad/s at survey speeds).
#pragma once

#include "storage/solution.hpp"

#include <Eigen/Core>

namespace geotraj::client {

struct BodyMotion {
    Eigen::Vector3d accel_b_mps2 = Eigen::Vector3d::Zero();    // FRD
    Eigen::Vector3d rate_nb_b_radps = Eigen::Vector3d::Zero(); // FRD
};

// At `cur`, from the epochs before and after it (either may be null, not both: a single
// epoch gives zeros).
BodyMotion body_motion(const storage::TrajectoryEpochRow *prev, const storage::TrajectoryEpochRow &cur,
                       const storage::TrajectoryEpochRow *next);

} // namespace geotraj::client
