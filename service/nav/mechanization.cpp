#include "service/nav/mechanization.hpp"

#include "service/nav/attitude.hpp"
#include "service/nav/earth_terms.hpp"

#include <cmath>
#include <stdexcept>

namespace geotraj::nav {

namespace {

// The part of a two-sample step that depends only on the body-frame increments (this
// sample's and the previous one's), not on the navigation state.
struct BodyIncrement {
    Eigen::Quaterniond q_bb; // rotation of the body over the interval, b(k) -> b(k-1)
    Eigen::Vector3d v_total; // u + 1/2 dth x u + 1/6 dth x (dth x u) + scul
    Eigen::Vector3d v_zeta;  // 1/2 u + 1/3 dth x u  (multiplied by the n-frame rotation)
};

// Coning: phi = dth_k + dth_(k-1) x dth_k / 12 (two-sample, Savage 1998 eq. 7.1.1.1-1;
// Titterton & Weston eq. 11.27). Velocity-increment rotation and sculling (Savage 1998
// eq. 7.2.2.2-13; Titterton & Weston eq. 11.38), kept to second order in the body and n-frame
// rotations so that a stationary IMU stays put over hours:
//   dv_f = C0 v_total - zeta x (C0 v_zeta),   C0 = C_bn(k-1), u = dvel_k,
//   scul = (dth_(k-1) x u + dvel_(k-1) x dth_k) / 12;
// the omitted 1/6 zeta x (zeta x C0 u) is below 1e-11 m/s^2.
BodyIncrement body_increment(const ImuSample &in, const Eigen::Vector3d &prev_dtheta_b,
                             const Eigen::Vector3d &prev_dvel_b) {
    const Eigen::Vector3d &u = in.dvel_b;
    const Eigen::Vector3d &dth = in.dtheta_b;
    const Eigen::Vector3d w1 = dth.cross(u);
    const Eigen::Vector3d scul = (prev_dtheta_b.cross(u) + prev_dvel_b.cross(dth)) / 12.0;
    BodyIncrement b;
    b.q_bb = rotvec_to_quat(dth + prev_dtheta_b.cross(dth) / 12.0);
    b.v_total = u + 0.5 * w1 + dth.cross(w1) / 6.0 + scul;
    b.v_zeta = 0.5 * u + w1 / 3.0;
    return b;
}

// Attitude update (Groves eq. 5.73-5.76 in quaternion form; Titterton & Weston eq. 11.32):
// q_bn(k) = q(-zeta) * q_bn(k-1) * q_bb, zeta = (w_ie + w_en) dt the n-frame rotation.
Eigen::Quaterniond attitude_update(const Eigen::Quaterniond &q_bn, const Eigen::Quaterniond &q_bb,
                                   const Eigen::Vector3d &zeta_n) {
    Eigen::Quaterniond q = rotvec_to_quat(-zeta_n) * q_bn * q_bb;
    // Renormalize to first order, q / |q| ~ q (3 - |q|^2) / 2: the products of unit
    // quaternions leave |q| - 1 at rounding level, where this is exact to 1e-32.
    q.coeffs() *= 0.5 * (3.0 - q.squaredNorm());
    return q;
}

// Two-sample mechanization step with the body increment already formed.
void step_two_sample(InsState &s, const ImuSample &in, const BodyIncrement &b) {
    const double dt = in.dt_s;
    const NavState &x0 = s.nav;

    // Midpoint of the interval, extrapolated from the last two states (midpoint rule,
    // Groves §5.5.3); on the very first sample the state itself stands for the midpoint.
    Eigen::Vector3d vel_mid = x0.vel_n;
    double lat_mid = x0.pos.lat_rad;
    double h_mid = x0.pos.h_m;
    if (s.samples > 0) {
        vel_mid += 0.5 * (x0.vel_n - s.nav_prev.vel_n);
        lat_mid += 0.5 * (x0.pos.lat_rad - s.nav_prev.pos.lat_rad);
        h_mid += 0.5 * (x0.pos.h_m - s.nav_prev.pos.h_m);
    }
    const EarthTerms tm = earth_terms(lat_mid, h_mid, vel_mid);

    // Rotation of the n-frame over the interval, zeta = (w_ie + w_en) dt (Groves eq. 5.74).
    const Eigen::Vector3d zeta = (tm.w_ie_n + tm.w_en_n) * dt;

    // Specific-force velocity increment in n (see body_increment), then gravity and
    // Coriolis at the midpoint (the paper's eq. 2b).
    const Eigen::Matrix3d C0 = x0.q_bn.toRotationMatrix();
    const Eigen::Vector3d dv_f = C0 * b.v_total - zeta.cross(C0 * b.v_zeta);
    const Eigen::Vector3d dv_g = (tm.gamma_n - (2.0 * tm.w_ie_n + tm.w_en_n).cross(vel_mid)) * dt;

    NavState x1;
    x1.utime = in.utime;
    x1.vel_n = x0.vel_n + dv_f + dv_g;
    x1.q_bn = attitude_update(x0.q_bn, b.q_bb, zeta);

    // Position by the trapezoid of the velocities (the paper's eq. 2a, midpoint rule).
    const Eigen::Vector3d v_avg = 0.5 * (x0.vel_n + x1.vel_n);
    x1.pos.h_m = x0.pos.h_m - v_avg.z() * dt;
    x1.pos.lat_rad = x0.pos.lat_rad + v_avg.x() * dt / tm.M_plus_h;
    x1.pos.lon_rad = x0.pos.lon_rad + v_avg.y() * dt / (tm.N_plus_h * tm.cos_lat);

    s.nav_prev = x0;
    s.nav = x1;
}

// The paper's eq. (5)-(6): from x_(i-2) = s.nav_prev and x_(i-1) = s.nav to x_i.
void step_paper(InsState &s, const ImuSample &in) {
    const NavState &xm2 = s.nav_prev;                                    // i-2
    const NavState &xm1 = s.nav;                                         // i-1
    const double dt2 = static_cast<double>(in.utime - xm2.utime) * 1e-6; // t_i - t_(i-2)
    const EarthTerms tm2 = earth_terms(xm2.pos.lat_rad, xm2.pos.h_m, xm2.vel_n);
    const EarthTerms tm1 = earth_terms(xm1.pos.lat_rad, xm1.pos.h_m, xm1.vel_n);

    NavState xi;
    xi.utime = in.utime;
    // Attitude over the last interval, n-frame rotation from the earth terms at i-1.
    const Eigen::Vector3d zeta = (tm1.w_ie_n + tm1.w_en_n) * in.dt_s;
    xi.q_bn = attitude_update(xm1.q_bn, rotvec_to_quat(in.dtheta_b + s.prev_dtheta_b.cross(in.dtheta_b) / 12.0), zeta);

    // eq. (5): Simpson's rule on C_b^n f^b over (t_(i-2), t_i]
    const Eigen::Vector3d &dv1 = s.prev_dvel_b; // Delta v_(i-1)
    const Eigen::Vector3d &dv2 = in.dvel_b;     // Delta v_i
    const Eigen::Vector3d simpson =
        (xm2.q_bn * (3.0 * dv1 - dv2) + 4.0 * (xm1.q_bn * (dv1 + dv2)) + xi.q_bn * (3.0 * dv2 - dv1)) / 6.0;
    const Eigen::Vector3d f_m2 = tm2.gamma_n - (2.0 * tm2.w_ie_n + tm2.w_en_n).cross(xm2.vel_n);
    xi.vel_n = xm2.vel_n + simpson + f_m2 * dt2;

    // eq. (6a)-(6c): midpoint rule with the velocity at i-1
    xi.pos.lat_rad = xm2.pos.lat_rad + xm1.vel_n.x() * dt2 / tm1.M_plus_h;
    xi.pos.lon_rad = xm2.pos.lon_rad + xm1.vel_n.y() * dt2 / (tm1.N_plus_h * tm1.cos_lat);
    xi.pos.h_m = xm2.pos.h_m - xm1.vel_n.z() * dt2;

    s.nav_prev = xm1;
    s.nav = xi;
}

void check_interval(const ImuSample &sample) {
    if (!(sample.dt_s > 0.0)) {
        throw std::invalid_argument("mechanize: IMU sample interval must be positive");
    }
}

// Remembers the sample's increments for the next step's coning and sculling terms.
void finish(InsState &s, const ImuSample &corrected) {
    s.prev_dtheta_b = corrected.dtheta_b;
    s.prev_dvel_b = corrected.dvel_b;
    ++s.samples;
}

void advance(InsState &s, const ImuSample &corrected, Scheme scheme) {
    check_interval(corrected);
    // The paper's two-step scheme needs x_(i-2): its first step is a two-sample step.
    if (scheme == Scheme::PaperSimpson && s.samples > 0) {
        step_paper(s, corrected);
    } else {
        step_two_sample(s, corrected, body_increment(corrected, s.prev_dtheta_b, s.prev_dvel_b));
    }
    finish(s, corrected);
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

} // namespace geotraj::nav
