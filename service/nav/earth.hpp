// The WGS84 earth model: radii of curvature, normal gravity, geodetic <-> ECEF,
// the NED <-> ECEF rotation, and the earth and transport rates in the n-frame.
// Frames: n = local North-East-Down, e = ECEF (Jekeli 2001 ch. 1; Groves 2013 ch. 2).
#pragma once

#include <Eigen/Core>

namespace geotraj::nav {

// Geodetic position: latitude and longitude in rad, ellipsoidal height in m (WGS84).
struct Geodetic {
    double lat_rad = 0.0;
    double lon_rad = 0.0;
    double h_m = 0.0;
};

// Meridian radius M and prime-vertical radius N at a latitude, m.
struct Radii {
    double M_m = 0.0;
    double N_m = 0.0;
};

// M = a(1-e^2)/(1-e^2 sin^2 lat)^(3/2), N = a/(1-e^2 sin^2 lat)^(1/2)  (Groves eq. 2.105, 2.106)
Radii radii(double lat_rad);

// Normal gravity magnitude at latitude and ellipsoidal height, m/s^2: Somigliana on the
// ellipsoid with the second-order height correction (NIMA TR8350.2 eq. 4-1 and 4-3).
// Its direction is taken along the ellipsoid normal (+Down); the neglected north component
// is below 1e-5 m/s^2 at flight heights (Jekeli 2001 eq. 6.161).
double normal_gravity(double lat_rad, double h_m);

// x^e = ((N+h)cos lat cos lon, (N+h)cos lat sin lon, (N(1-e^2)+h) sin lat)  (Groves eq. 2.112)
Eigen::Vector3d geodetic_to_ecef(const Geodetic &pos);

// Inverse of geodetic_to_ecef by fixed-point iteration on latitude (Groves eq. 2.113-2.115
// iterated to convergence); valid everywhere except the earth's centre.
Geodetic ecef_to_geodetic(const Eigen::Vector3d &x_e);

// C_n^e, the rotation from local NED to ECEF at a latitude and longitude (Groves eq. 2.150).
Eigen::Matrix3d C_ne(double lat_rad, double lon_rad);

// w_ie^n = w_ie (cos lat, 0, -sin lat), rad/s  (Groves eq. 5.41)
Eigen::Vector3d earth_rate_n(double lat_rad);

// w_en^n = (v_e/(N+h), -v_n/(M+h), -v_e tan lat/(N+h)), rad/s  (Groves eq. 5.44)
Eigen::Vector3d transport_rate_n(double lat_rad, double h_m, const Eigen::Vector3d &vel_n);

} // namespace geotraj::nav
