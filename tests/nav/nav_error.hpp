// Errors of a navigation state against truth in the units a user reads: metres N/E/D,
// m/s, and the rotation angle between the attitudes.
#pragma once

#include "service/nav/earth.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

namespace geotraj::test {

struct NavError {
    Eigen::Vector3d pos_ned_m;
    Eigen::Vector3d vel_ned_mps;
    double att_rad;
};

inline NavError nav_error(const nav::NavState &est, const nav::NavState &truth) {
    const nav::Radii r = nav::radii(truth.pos.lat_rad);
    NavError e;
    // small differences of geodetic coordinates to metres (Groves eq. 2.119)
    e.pos_ned_m = {(est.pos.lat_rad - truth.pos.lat_rad) * (r.M_m + truth.pos.h_m),
                   (est.pos.lon_rad - truth.pos.lon_rad) * (r.N_m + truth.pos.h_m) * std::cos(truth.pos.lat_rad),
                   -(est.pos.h_m - truth.pos.h_m)};
    e.vel_ned_mps = est.vel_n - truth.vel_n;
    e.att_rad = est.q_bn.angularDistance(truth.q_bn);
    return e;
}

} // namespace geotraj::test
