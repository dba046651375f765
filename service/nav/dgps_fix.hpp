// One DGPS fix of the antenna phase centre, as geotraj.dgps_t carries it (in SI units and
// radians; the message has degrees).
#pragma once

#include "service/nav/earth.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace geotraj::nav {

struct DgpsFix {
    int64_t utime = 0;                                         // epoch, µs, GPS time scale
    Geodetic pos;                                              // antenna, WGS84 lat, lon (rad), h (m)
    Eigen::Vector3d std_ned_m = Eigen::Vector3d::Zero();       // position std along N, E, D, m
    bool has_velocity = false;                                 // vel_n and std_vel_ned_mps are valid
    Eigen::Vector3d vel_n = Eigen::Vector3d::Zero();           // antenna velocity w.r.t. the earth, NED, m/s
    Eigen::Vector3d std_vel_ned_mps = Eigen::Vector3d::Zero(); // velocity std, m/s
    int fix_type = 0;                                          // geotraj::dgps_t::FIX_* (4 = fixed ambiguities)
    int num_sats = 0;                                          // satellites used
};

} // namespace geotraj::nav
