#include "service/nav/earth_terms.hpp"

#include "service/nav/wgs84.hpp"

#include <cmath>

namespace geotraj::nav {

EarthTerms earth_terms(double lat, double h, const Eigen::Vector3d &vel_n) {
    using namespace wgs84;
    const double sl = std::sin(lat), cl = std::cos(lat);
    const double s2 = sl * sl;
    const double w2 = 1.0 - kE2 * s2;
    const double inv_w = 1.0 / std::sqrt(w2);
    EarthTerms t;
    t.lat = lat;
    t.h = h;
    t.sin_lat = sl;
    t.cos_lat = cl;
    const double N = kA * inv_w;                      // Groves eq. 2.106
    const double M = N * (1.0 - kE2) * inv_w * inv_w; // Groves eq. 2.105
    t.M_plus_h = M + h;
    t.N_plus_h = N + h;
    // dN/dlat = N e^2 sin cos / w^2, dM/dlat = 3 M e^2 sin cos / w^2 (derivatives of eq. 2.105-2.106)
    t.dN_dlat = N * kE2 * sl * cl * inv_w * inv_w;
    t.dM_dlat = 3.0 * M * kE2 * sl * cl * inv_w * inv_w;
    t.w_ie_n = {kOmegaIe * cl, 0.0, -kOmegaIe * sl};
    // w_en^n = (v_e/(N+h), -v_n/(M+h), -v_e tan lat/(N+h))  (Groves eq. 5.44)
    const double inv_Nh = 1.0 / t.N_plus_h;
    t.w_en_n = {vel_n.y() * inv_Nh, -vel_n.x() / t.M_plus_h, -vel_n.y() * inv_Nh * sl / cl};
    // gamma = gamma_0(lat) H(lat, h), TR8350.2 eq. 4-1 and 4-3
    const double gamma0 = kGammaE * (1.0 + kSomiglianaK * s2) * inv_w;
    const double H = 1.0 - 2.0 / kA * (1.0 + kF + kM - 2.0 * kF * s2) * h + 3.0 * h * h / (kA * kA);
    t.gamma_n = {0.0, 0.0, gamma0 * H};
    // derivatives for the copies in lockstep (d sin^2/dlat = 2 sin cos)
    const double ds2 = 2.0 * sl * cl;
    const double dgamma0 =
        kGammaE * (kSomiglianaK * ds2 * inv_w + (1.0 + kSomiglianaK * s2) * 0.5 * kE2 * ds2 * inv_w * inv_w * inv_w);
    const double dH_dlat = 4.0 * kF * ds2 * h / kA;
    t.dgamma_dlat = dgamma0 * H + gamma0 * dH_dlat;
    t.dgamma_dh = gamma0 * (-2.0 / kA * (1.0 + kF + kM - 2.0 * kF * s2) + 6.0 * h / (kA * kA));
    return t;
}

} // namespace geotraj::nav
