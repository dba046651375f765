#include "service/sim/reference_trajectory.hpp"

#include "service/nav/time.hpp"
#include "service/nav/wgs84.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace geotraj::sim {

ReferenceTrajectory::ReferenceTrajectory(const FlightPlan &plan) : plan_(plan), path_(build_flight_path(plan)) {
    const nav::Radii r0 = nav::radii(plan.lat0_rad);
    M0h_m_ = r0.M_m + plan.h0_m;
    N0hcos_m_ = (r0.N_m + plan.h0_m) * std::cos(plan.lat0_rad);
}

namespace {

void check_time(double t_s, double end_s) {
    if (!(t_s >= -1e-9 && t_s <= end_s + 1e-9)) {
        throw std::out_of_range("reference trajectory: t = " + std::to_string(t_s) + " s is outside the flight [0, " +
                                std::to_string(end_s) + "] s");
    }
}

// The height and its first two time derivatives at t_s (FlightPlan::height_changes).
struct Height {
    double h_m = 0.0, hdot_mps = 0.0, hddot_mps2 = 0.0;
};

Height height_at(const FlightPlan &plan, double t_s) {
    Height h{plan.h0_m, 0.0, 0.0};
    for (const HeightChange &c : plan.height_changes) {
        const double u = (t_s - c.start_s) / c.duration_s;
        if (u >= 1.0) {
            h.h_m += c.dh_m;
        } else if (u > 0.0) {
            // S = 10u^3 - 15u^4 + 6u^5, S' = 30u^2 (1 - u)^2, S'' = 60u (1 - u)(1 - 2u)
            h.h_m += c.dh_m * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
            h.hdot_mps = c.dh_m * 30.0 * u * u * (1.0 - u) * (1.0 - u) / c.duration_s;
            h.hddot_mps2 = c.dh_m * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (c.duration_s * c.duration_s);
        }
    }
    return h;
}

} // namespace

TrueState ReferenceTrajectory::at(double t_s) const {
    check_time(t_s, path_.end_s);
    const double t = std::min(std::max(t_s, 0.0), path_.end_s);
    const FlightSegment &seg = segment_at(path_, t);
    return evaluate(seg, t - seg.t0_s, true);
}

ImuRates ReferenceTrajectory::rates_at(double t_s) const {
    check_time(t_s, path_.end_s);
    const double t = std::min(std::max(t_s, 0.0), path_.end_s);
    const FlightSegment &seg = segment_at(path_, t);
    const TrueState s = evaluate(seg, t - seg.t0_s, false);
    return {s.w_ib_b, s.f_b};
}

ImuRates ReferenceTrajectory::rates_on(const FlightSegment &seg, double tau_s) const {
    check_time(seg.t0_s + tau_s, path_.end_s);
    const TrueState s = evaluate(seg, tau_s, false);
    return {s.w_ib_b, s.f_b};
}

TrueState ReferenceTrajectory::evaluate(const FlightSegment &seg, double tau_s, bool full) const {
    const PlanarState p = planar_state_at(seg, tau_s);
    const double V = p.speed_mps, Vdot = p.speed_rate_mps2;
    const double psi = p.psi_rad, psidot = p.psi_rate_radps, psiddot = p.psi_acc_radps2;
    const double cpsi = std::cos(psi), spsi = std::sin(psi);

    // Planar velocity and acceleration: d/dt V (cos psi, sin psi).
    const double ndot = V * cpsi, edot = V * spsi;
    const double nddot = Vdot * cpsi - V * psidot * spsi;
    const double eddot = Vdot * spsi + V * psidot * cpsi;

    // The geodetic mapping and its time derivatives (linear in n, e with constant factors).
    const Height height = height_at(plan_, seg.t0_s + tau_s);
    const double h = height.h_m, hdot = height.hdot_mps, hddot = height.hddot_mps2;
    const double lat = plan_.lat0_rad + p.ne_m.x() / M0h_m_;
    const double lon = plan_.lon0_rad + p.ne_m.y() / N0hcos_m_;
    const double latdot = ndot / M0h_m_, londot = edot / N0hcos_m_;
    const double latddot = nddot / M0h_m_, londdot = eddot / N0hcos_m_;

    // Radii and their latitude derivatives: with w2 = 1 - e^2 sin^2 lat,
    // dM/dlat = 3 a (1-e^2) e^2 sin cos / w2^(5/2), dN/dlat = a e^2 sin cos / w2^(3/2)
    // (differentiating Groves eq. 2.105, 2.106).
    const double sl = std::sin(lat), cl = std::cos(lat);
    const double w2 = 1.0 - nav::wgs84::kE2 * sl * sl;
    const double w = std::sqrt(w2);
    const double N = nav::wgs84::kA / w;
    const double M = nav::wgs84::kA * (1.0 - nav::wgs84::kE2) / (w2 * w);
    const double dN = nav::wgs84::kA * nav::wgs84::kE2 * sl * cl / (w2 * w);
    const double dM = 3.0 * nav::wgs84::kA * (1.0 - nav::wgs84::kE2) * nav::wgs84::kE2 * sl * cl / (w2 * w2 * w);

    // v^n = (latdot (M+h), londot (N+h) cos lat, -hdot)  (Groves eq. 2.111 solved for v)
    const Eigen::Vector3d vel_n(latdot * (M + h), londot * (N + h) * cl, -hdot);
    // its derivative by the chain rule, dM/dt = dM/dlat latdot, d cos lat/dt = -sin lat latdot
    const Eigen::Vector3d acc_n(latddot * (M + h) + latdot * (latdot * dM + hdot),
                                londdot * (N + h) * cl + londot * ((latdot * dN + hdot) * cl - latdot * (N + h) * sl),
                                -hddot);

    // Coordinated turn: roll = atan(x), x = V psidot / g0; rolldot = xdot / (1 + x^2).
    const double x = V * psidot / kStandardGravity;
    const double xdot = (Vdot * psidot + V * psiddot) / kStandardGravity;
    // The pitch follows the flight-path angle, tan(pitch) = hdot / V, so that
    // pitchdot = (hddot V - hdot Vdot) / (V^2 + hdot^2); level (and at rest) it is zero.
    const double pitch = V > 0.0 ? std::atan2(hdot, V) : 0.0;
    const double pitchdot = V > 0.0 ? (hddot * V - hdot * Vdot) / (V * V + hdot * hdot) : 0.0;
    const double roll = std::atan(x), yaw = psi;
    const double rolldot = xdot / (1.0 + x * x), yawdot = psidot;

    const double sr = std::sin(roll), cr = std::cos(roll);
    const double sp = std::sin(pitch), cp = std::cos(pitch);
    // w_nb^b from the ZYX Euler rates (Titterton & Weston eq. 3.52, inverted):
    // (rolldot - yawdot sin p, pitchdot cos r + yawdot sin r cos p, -pitchdot sin r + yawdot cos r cos p)
    const Eigen::Vector3d w_nb_b(rolldot - yawdot * sp, pitchdot * cr + yawdot * sr * cp,
                                 -pitchdot * sr + yawdot * cr * cp);
    const nav::Euler euler{roll, pitch, yaw};
    const Eigen::Matrix3d C_bn = nav::euler_to_dcm(euler);

    // Earth rate (Groves eq. 5.41) and transport rate, the latter from the geodetic rates,
    // w_en^n = (londot cos lat, -latdot, -londot sin lat), which equals Groves eq. 5.44 with
    // the true velocity above.
    const Eigen::Vector3d w_ie_n(nav::wgs84::kOmegaIe * cl, 0.0, -nav::wgs84::kOmegaIe * sl);
    const Eigen::Vector3d w_en_n(londot * cl, -latdot, -londot * sl);
    const Eigen::Vector3d g_n(0.0, 0.0, nav::normal_gravity(lat, h));

    TrueState s;
    // w_ib^b = w_nb^b + C_nb (w_ie^n + w_en^n): angular rates add along the frame chain
    // i -> e -> n -> b, each resolved in b.
    s.w_ib_b = w_nb_b + C_bn.transpose() * (w_ie_n + w_en_n);
    // f^b = C_nb (vdot^n + (2 w_ie^n + w_en^n) x v^n - g^n): the velocity equation
    // (Groves eq. 5.54; the paper's eq. 2b with normal gravity) solved for f.
    s.f_b = C_bn.transpose() * (acc_n + (2.0 * w_ie_n + w_en_n).cross(vel_n) - g_n);
    if (!full) {
        return s;
    }
    s.t_s = seg.t0_s + tau_s;
    s.pos = {lat, lon, h};
    s.vel_n = vel_n;
    s.accel_n = acc_n;
    s.euler = {roll, pitch, nav::wrap_pi(yaw)};
    s.euler_rate_radps = {rolldot, pitchdot, yawdot};
    s.q_bn = nav::euler_to_quat(euler);
    s.C_bn = C_bn;
    s.w_nb_b = w_nb_b;
    s.ne_m = p.ne_m;
    s.heading_rad = psi;
    s.speed_mps = V;
    return s;
}

nav::NavState truth_state(const ReferenceTrajectory &traj, double t_s, int64_t t0_utime) {
    const TrueState s = traj.at(t_s);
    nav::NavState n;
    n.utime = t0_utime + nav::s_to_utime(t_s);
    n.pos = s.pos;
    n.vel_n = s.vel_n;
    n.q_bn = s.q_bn;
    return n;
}

} // namespace geotraj::sim
