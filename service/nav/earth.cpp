#include "service/nav/earth.hpp"

#include "service/nav/wgs84.hpp"

#include <cmath>

namespace geotraj::nav {

Radii radii(double lat_rad) {
    const double s = std::sin(lat_rad);
    const double w2 = 1.0 - wgs84::kE2 * s * s;
    const double w = std::sqrt(w2);
    // Groves eq. 2.105, 2.106
    return {wgs84::kA * (1.0 - wgs84::kE2) / (w2 * w), wgs84::kA / w};
}

double normal_gravity(double lat_rad, double h_m) {
    using namespace wgs84;
    const double s2 = std::sin(lat_rad) * std::sin(lat_rad);
    // Somigliana: gamma_0 = gamma_e (1 + k sin^2 lat) / sqrt(1 - e^2 sin^2 lat)  (TR8350.2 eq. 4-1)
    const double gamma0 = kGammaE * (1.0 + kSomiglianaK * s2) / std::sqrt(1.0 - kE2 * s2);
    // gamma_h = gamma_0 [1 - 2/a (1 + f + m - 2 f sin^2 lat) h + 3 h^2 / a^2]  (TR8350.2 eq. 4-3)
    return gamma0 * (1.0 - 2.0 / kA * (1.0 + kF + kM - 2.0 * kF * s2) * h_m + 3.0 * h_m * h_m / (kA * kA));
}

Eigen::Vector3d geodetic_to_ecef(const Geodetic &pos) {
    const double sl = std::sin(pos.lat_rad), cl = std::cos(pos.lat_rad);
    const double N = radii(pos.lat_rad).N_m;
    // Groves eq. 2.112
    return {(N + pos.h_m) * cl * std::cos(pos.lon_rad), (N + pos.h_m) * cl * std::sin(pos.lon_rad),
            (N * (1.0 - wgs84::kE2) + pos.h_m) * sl};
}

Geodetic ecef_to_geodetic(const Eigen::Vector3d &x_e) {
    const double p = std::hypot(x_e.x(), x_e.y());
    Geodetic out;
    out.lon_rad = std::atan2(x_e.y(), x_e.x());
    // Start from the geocentric latitude corrected by (1-e^2); tan lat = (z + e^2 N sin lat) / p
    // (Groves eq. 2.113) converges with rate ~e^2, so 10 steps reach machine precision.
    double lat = std::atan2(x_e.z(), p * (1.0 - wgs84::kE2));
    for (int k = 0; k < 10; ++k) {
        const double N = radii(lat).N_m;
        lat = std::atan2(x_e.z() + wgs84::kE2 * N * std::sin(lat), p);
    }
    out.lat_rad = lat;
    // h = p cos lat + z sin lat - a sqrt(1 - e^2 sin^2 lat): well conditioned at all latitudes
    const double s = std::sin(lat);
    out.h_m = p * std::cos(lat) + x_e.z() * s - wgs84::kA * std::sqrt(1.0 - wgs84::kE2 * s * s);
    return out;
}

Eigen::Matrix3d C_ne(double lat_rad, double lon_rad) {
    const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
    const double so = std::sin(lon_rad), co = std::cos(lon_rad);
    Eigen::Matrix3d C;
    // Groves eq. 2.150 (transposed: columns are the N, E, D unit vectors in e)
    C << -sl * co, -so, -cl * co, //
        -sl * so, co, -cl * so,   //
        cl, 0.0, -sl;
    return C;
}

Eigen::Vector3d earth_rate_n(double lat_rad) {
    // Groves eq. 5.41
    return {wgs84::kOmegaIe * std::cos(lat_rad), 0.0, -wgs84::kOmegaIe * std::sin(lat_rad)};
}

Eigen::Vector3d transport_rate_n(double lat_rad, double h_m, const Eigen::Vector3d &vel_n) {
    const Radii r = radii(lat_rad);
    // Groves eq. 5.44
    return {vel_n.y() / (r.N_m + h_m), -vel_n.x() / (r.M_m + h_m), -vel_n.y() * std::tan(lat_rad) / (r.N_m + h_m)};
}

} // namespace geotraj::nav
