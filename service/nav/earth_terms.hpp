// The earth quantities one strapdown step needs at its midpoint (position and velocity):
// radii of curvature, earth and transport rate, normal gravity, and their derivatives in
// latitude and height, from one sin/cos of latitude (Groves 2013 §2.4, §5.4; NIMA TR8350.2).
// Shared by the single step (mechanization.cpp) and the copies in lockstep (lockstep.cpp),
// which expand them about the nominal copy's.
#pragma once

#include <Eigen/Core>

namespace geotraj::nav {

struct EarthTerms {
    double lat = 0.0; // where they were evaluated, rad
    double h = 0.0;   // m
    double sin_lat = 0.0;
    double cos_lat = 1.0;
    double M_plus_h = 0.0;                             // M + h, m
    double N_plus_h = 0.0;                             // N + h, m
    double dM_dlat = 0.0;                              // dM/dlat, m/rad
    double dN_dlat = 0.0;                              // dN/dlat, m/rad
    double dgamma_dlat = 0.0;                          // d(gamma)/d(lat), m/s^2/rad
    double dgamma_dh = 0.0;                            // d(gamma)/dh, 1/s^2
    Eigen::Vector3d w_ie_n = Eigen::Vector3d::Zero();  // earth rate in n, rad/s (Groves eq. 5.41)
    Eigen::Vector3d w_en_n = Eigen::Vector3d::Zero();  // transport rate in n, rad/s (Groves eq. 5.44)
    Eigen::Vector3d gamma_n = Eigen::Vector3d::Zero(); // normal gravity (0, 0, gamma), m/s^2
};

// The terms at latitude lat (rad), height h (m) and velocity vel_n (NED, m/s).
EarthTerms earth_terms(double lat, double h, const Eigen::Vector3d &vel_n);

} // namespace geotraj::nav
