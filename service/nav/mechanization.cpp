#include "service/nav/mechanization.hpp"

#include "service/nav/attitude.hpp"
#include "service/nav/wgs84.hpp"

#include <cmath>
#include <stdexcept>

namespace geotraj::nav {

namespace {

// Earth quantities at one position and velocity, computed with one sin/cos of latitude.
struct EarthTerms {
    double M_plus_h;            // M + h, m
    double N_plus_h;            // N + h, m
    double cos_lat;
    Eigen::Vector3d w_ie_n;     // earth rate in n, rad/s (Groves eq. 5.41)
    Eigen::Vector3d w_en_n;     // transport rate in n, rad/s (Groves eq. 5.44)
    Eigen::Vector3d gamma_n;    // normal gravity (0, 0, gamma), m/s^2 (TR8350.2 eq. 4-1, 4-3)
};

EarthTerms earth_terms(double lat, double h, const Eigen::Vector3d &vel_n) {
    const double sl = std::sin(lat), cl = std::cos(lat);
    const double s2 = sl * sl;
    const double w2 = 1.0 - wgs84::kE2 * s2;
    const double w = std::sqrt(w2);
    EarthTerms t;
    const double N = wgs84::kA / w;                       // Groves eq. 2.106
    const double M = N * (1.0 - wgs84::kE2) / w2;         // Groves eq. 2.105
    t.M_plus_h = M + h;
    t.N_plus_h = N + h;
    t.cos_lat = cl;
    t.w_ie_n = {wgs84::kOmegaIe * cl, 0.0, -wgs84::kOmegaIe * sl};
    t.w_en_n = {vel_n.y() / t.N_plus_h, -vel_n.x() / t.M_plus_h, -vel_n.y() * sl / (cl * t.N_plus_h)};
    const double gamma0 = wgs84::kGammaE * (1.0 + wgs84::kSomiglianaK * s2) / w;
    const double gamma =
        gamma0 * (1.0 - 2.0 / wgs84::kA * (1.0 + wgs84::kF + wgs84::kM - 2.0 * wgs84::kF * s2) * h +
                  3.0 * h * h / (wgs84::kA * wgs84::kA));
    t.gamma_n = {0.0, 0.0, gamma};
    return t;
}

// Attitude update shared by both schemes (Groves eq. 5.73-5.76 in quaternion form;
// Titterton & Weston eq. 11.32): q_bn(k) = q(-zeta) * q_bn(k-1) * q(dtheta + coning),
// coning = dtheta_(k-1) x dtheta_k / 12 (two-sample, Savage 1998 eq. 7.1.1.1-1).
Eigen::Quaterniond attitude_update(const Eigen::Quaterniond &q_bn, const Eigen::Vector3d &dtheta_b,
                                   const Eigen::Vector3d &prev_dtheta_b, const Eigen::Vector3d &zeta_n) {
    const Eigen::Vector3d phi_b = dtheta_b + prev_dtheta_b.cross(dtheta_b) / 12.0;
    Eigen::Quaterniond q = rotvec_to_quat(-zeta_n) * q_bn * rotvec_to_quat(phi_b);
    q.normalize();
    return q;
}

// Two-sample mechanization step.
void step_two_sample(InsState &s, const ImuSample &in) {
    const double dt = in.dt_s;
    const NavState &x0 = s.nav;

    // Midpoint of the interval: velocity extrapolated from the last two states, position
    // advanced by half a step with it (midpoint rule, Groves §5.5.3).
    Eigen::Vector3d vel_mid = x0.vel_n;
    if (s.samples > 0) {
        vel_mid += 0.5 * (x0.vel_n - s.nav_prev.vel_n);
    }
    const EarthTerms t0 = earth_terms(x0.pos.lat_rad, x0.pos.h_m, x0.vel_n);
    const double h_mid = x0.pos.h_m - 0.5 * dt * vel_mid.z();
    const double lat_mid = x0.pos.lat_rad + 0.5 * dt * vel_mid.x() / t0.M_plus_h;
    const EarthTerms tm = earth_terms(lat_mid, h_mid, vel_mid);

    // Rotation of the n-frame over the interval, zeta = (w_ie + w_en) dt (Groves eq. 5.74).
    const Eigen::Vector3d zeta = (tm.w_ie_n + tm.w_en_n) * dt;

    // Velocity: specific-force increment transformed to n with rotation and sculling
    // corrections (Savage 1998 eq. 7.2.2.2-13; Titterton & Weston eq. 11.38), to second order in
    // the body and n-frame rotations over the interval:
    //   dv_f = C0 (u + 1/2 dth x u + 1/6 dth x (dth x u) + scul) - zeta x (1/2 C0 u + 1/3 C0 (dth x u))
    //          + 1/6 zeta x (zeta x C0 u),   C0 = C_bn(k-1), u = dvel_k
    //   scul = (dth_(k-1) x u + dvel_(k-1) x dth_k) / 12   (two-sample sculling)
    const Eigen::Matrix3d C0 = x0.q_bn.toRotationMatrix();
    const Eigen::Vector3d &u = in.dvel_b;
    const Eigen::Vector3d &dth = in.dtheta_b;
    const Eigen::Vector3d w1 = dth.cross(u);
    const Eigen::Vector3d scul = (s.prev_dtheta_b.cross(u) + s.prev_dvel_b.cross(dth)) / 12.0;
    const Eigen::Vector3d p = C0 * u;
    const Eigen::Vector3d r = C0 * w1;
    const Eigen::Vector3d body_terms = C0 * (0.5 * w1 + dth.cross(w1) / 6.0 + scul);
    const Eigen::Vector3d dv_f = p + body_terms - zeta.cross(0.5 * p + r / 3.0) + zeta.cross(zeta.cross(p)) / 6.0;
    // Gravity and Coriolis at the midpoint (the paper's eq. 2b).
    const Eigen::Vector3d dv_g = (tm.gamma_n - (2.0 * tm.w_ie_n + tm.w_en_n).cross(vel_mid)) * dt;

    NavState x1;
    x1.utime = in.utime;
    x1.vel_n = x0.vel_n + dv_f + dv_g;
    x1.q_bn = attitude_update(x0.q_bn, dth, s.prev_dtheta_b, zeta);

    // Position by the trapezoid of the velocities (the paper's eq. 2a, midpoint rule).
    const Eigen::Vector3d v_avg = 0.5 * (x0.vel_n + x1.vel_n);
    x1.pos.h_m = x0.pos.h_m - v_avg.z() * dt;
    x1.pos.lat_rad = x0.pos.lat_rad + v_avg.x() * dt / tm.M_plus_h;
    x1.pos.lon_rad = x0.pos.lon_rad + v_avg.y() * dt / (tm.N_plus_h * std::cos(lat_mid));

    s.nav_prev = x0;
    s.nav = x1;
}

// The paper's eq. (5)-(6): from x_(i-2) = s.nav_prev and x_(i-1) = s.nav to x_i.
void step_paper(InsState &s, const ImuSample &in) {
    const NavState &xm2 = s.nav_prev; // i-2
    const NavState &xm1 = s.nav;      // i-1
    const double dt2 = static_cast<double>(in.utime - xm2.utime) * 1e-6; // t_i - t_(i-2)
    const EarthTerms tm2 = earth_terms(xm2.pos.lat_rad, xm2.pos.h_m, xm2.vel_n);
    const EarthTerms tm1 = earth_terms(xm1.pos.lat_rad, xm1.pos.h_m, xm1.vel_n);

    NavState xi;
    xi.utime = in.utime;
    // Attitude over the last interval, n-frame rotation from the earth terms at i-1.
    const Eigen::Vector3d zeta = (tm1.w_ie_n + tm1.w_en_n) * in.dt_s;
    xi.q_bn = attitude_update(xm1.q_bn, in.dtheta_b, s.prev_dtheta_b, zeta);

    // eq. (5): Simpson's rule on C_b^n f^b over (t_(i-2), t_i]
    const Eigen::Vector3d &dv1 = s.prev_dvel_b; // Delta v_(i-1)
    const Eigen::Vector3d &dv2 = in.dvel_b;     // Delta v_i
    const Eigen::Vector3d simpson = (xm2.q_bn * (3.0 * dv1 - dv2) + 4.0 * (xm1.q_bn * (dv1 + dv2)) +
                                     xi.q_bn * (3.0 * dv2 - dv1)) /
                                    6.0;
    const Eigen::Vector3d f_m2 = tm2.gamma_n - (2.0 * tm2.w_ie_n + tm2.w_en_n).cross(xm2.vel_n);
    xi.vel_n = xm2.vel_n + simpson + f_m2 * dt2;

    // eq. (6a)-(6c): midpoint rule with the velocity at i-1
    xi.pos.lat_rad = xm2.pos.lat_rad + xm1.vel_n.x() * dt2 / tm1.M_plus_h;
    xi.pos.lon_rad = xm2.pos.lon_rad + xm1.vel_n.y() * dt2 / (tm1.N_plus_h * tm1.cos_lat);
    xi.pos.h_m = xm2.pos.h_m - xm1.vel_n.z() * dt2;

    s.nav_prev = xm1;
    s.nav = xi;
}

void advance(InsState &s, const ImuSample &corrected, Scheme scheme) {
    if (!(corrected.dt_s > 0.0)) {
        throw std::invalid_argument("mechanize: IMU sample interval must be positive");
    }
    // The paper's two-step scheme needs x_(i-2): its first step is a two-sample step.
    if (scheme == Scheme::PaperSimpson && s.samples > 0) {
        step_paper(s, corrected);
    } else {
        step_two_sample(s, corrected);
    }
    s.prev_dtheta_b = corrected.dtheta_b;
    s.prev_dvel_b = corrected.dvel_b;
    ++s.samples;
}

} // namespace

InsState ins_start(const NavState &initial) {
    InsState s;
    s.nav = initial;
    s.nav.q_bn.normalize();
    s.nav_prev = s.nav;
    return s;
}

void mechanize(InsState &s, const ImuSample &sample, Scheme scheme) { advance(s, sample, scheme); }

void mechanize(InsState &s, const ImuSample &raw, const ImuErrors &errors, Scheme scheme) {
    advance(s, remove_imu_errors(raw, errors), scheme);
}

void mechanize_lockstep(std::span<InsState> states, std::span<const ImuErrors> errors, const ImuSample &raw,
                        Scheme scheme) {
    if (states.size() != errors.size()) {
        throw std::invalid_argument("mechanize_lockstep: one ImuErrors per state is required");
    }
    for (std::size_t k = 0; k < states.size(); ++k) {
        advance(states[k], remove_imu_errors(raw, errors[k]), scheme);
    }
}

} // namespace geotraj::nav
