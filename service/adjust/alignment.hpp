// Initial values of the INS "of sufficient accuracy from a separate algorithm" (paper §1.3):
//  * position and velocity from DGPS (interpolated to the wanted time; velocity from the
//    DGPS velocity when given, else from the positions' central difference), moved from the
//    antenna to the IMU centre with the lever arm;
//  * attitude by static leveling and gyrocompassing when the platform stands still (DGPS
//    speed below 0.2 m/s for at least 10 s of IMU data around the time): roll and pitch from the
//    mean specific force, heading from the mean earth rate in the levelled frame (Groves
//    §5.6.2, eq. 5.101-5.103). Gyrocompassing needs gyros far better than the earth rate
//    (15 deg/h): navigation grade gives heading within a fraction of a degree, a MEMS IMU
//    gives an arbitrary heading that the adjustment must then correct;
//  * otherwise attitude from the flight path: heading from the DGPS track, pitch from the
//    climb angle, roll from the turn rate of a coordinated turn, tan(roll) = V dpsi/dt / g.
//    Wind (crab angle) and angle of attack make these off by a few degrees; the adjustment
//    corrects that.
#pragma once

#include "service/adjust/problem.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

#include <span>
#include <string>
#include <vector>

namespace geotraj::adjust {

struct Alignment {
    nav::NavState state;
    std::string method; // "static leveling and gyrocompassing" or "flight path"
};

// The initial state at time t_utime from the DGPS fixes `dgps` (those of the stretch of IMU
// data the time lies in: none from across a break) and the IMU samples.
Alignment align_at(const std::vector<nav::ImuSample> &imu, std::span<const nav::DgpsFix> dgps, int64_t t_utime,
                   const Eigen::Vector3d &lever_arm_b);

} // namespace geotraj::adjust
