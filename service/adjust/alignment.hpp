// Initial values of the INS "of sufficient accuracy from a separate algorithm" (paper §1.3):
//  * position and velocity from DGPS (interpolated to the wanted time; velocity from the
//    DGPS velocity when given, else from the positions' central difference), moved from the
//    antenna to the IMU centre with the lever arm;
//  * attitude by static leveling and gyrocompassing when the platform stands still at the time
//    (a static period of static_periods.hpp, from the IMU and the DGPS together, with at
//    least 10 s of IMU data from the time on): roll and pitch from the mean specific force,
//    heading from the mean earth rate in the levelled frame (Groves §5.6.2, eq. 5.101-5.103).
//    Gyrocompassing needs gyros far better than the earth rate (15 deg/h). Whether they are is
//    read from the data: the mean rate at rest must be the earth rate (shows_earth_rate,
//    rest_rates.hpp). Otherwise (MEMS) the
//    heading is that of the first motion, the DGPS track where the speed first exceeds 1 m/s
//    after the static period, and the adjustment corrects the rest;
//  * otherwise attitude from the flight path: heading from the DGPS track, pitch from the
//    climb angle, roll from the turn rate of a coordinated turn, tan(roll) = V dpsi/dt / g.
//    Wind (crab angle) and angle of attack make these off by a few degrees; the adjustment
//    corrects that.
#pragma once

#include "service/adjust/problem.hpp"
#include "service/adjust/static_periods.hpp"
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
// data the time lies in: none from across a break), the IMU samples and the static periods.
Alignment align_at(const std::vector<nav::ImuSample> &imu, std::span<const nav::DgpsFix> dgps,
                   const std::vector<TimeSpan> &static_periods, int64_t t_utime, const Eigen::Vector3d &lever_arm_b);

} // namespace geotraj::adjust
