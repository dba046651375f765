#include "service/adjust/unknowns.hpp"

#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"

#include <array>
#include <cmath>

namespace geotraj::adjust {

namespace {
constexpr std::array<const char *, 9> kStateNames = {"position north",
                                                     "position east",
                                                     "position down",
                                                     "velocity north",
                                                     "velocity east",
                                                     "velocity down",
                                                     "attitude north (roll/pitch)",
                                                     "attitude east (roll/pitch)",
                                                     "attitude down (heading)"};
}

std::string arc_state_name(int component) {
    if (component >= kArcStates) {
        return nav::imu_error_names(nav::ImuErrorSet::Full).at(static_cast<std::size_t>(component - kArcStates));
    }
    return kStateNames.at(static_cast<std::size_t>(component));
}

std::string shared_name(const UnknownLayout &layout, int shared_index) {
    const int m = layout.shared_param(shared_index);
    if (m >= 0) {
        return nav::imu_error_names(nav::ImuErrorSet::Full).at(static_cast<std::size_t>(m));
    }
    static const std::array<const char *, 3> kLever = {"lever_arm_x", "lever_arm_y", "lever_arm_z"};
    return kLever.at(static_cast<std::size_t>(shared_index - layout.shared_sensor_errors()));
}

double arc_state_step(int component) {
    if (component < 3) {
        return 1.0;
    }
    if (component < 6) {
        return 0.01;
    }
    return 1e-5;
}

double sensor_error_step(int parameter) {
    if (parameter < 3) {
        return 1e-4;
    }
    if (parameter < 6) {
        return 1e-7;
    }
    if (parameter < 12) {
        return 1e-4;
    }
    return 1e-7;
}

nav::NavState perturb_state(const nav::NavState &x, int component, double delta) {
    Vector9d dx = Vector9d::Zero();
    dx[component] = delta;
    return apply_state_correction(x, dx);
}

nav::NavState apply_state_correction(const nav::NavState &x, const Vector9d &dx) {
    nav::NavState y = x;
    const nav::Radii r = nav::radii(x.pos.lat_rad);
    // small NED offsets to geodetic (Groves eq. 2.119)
    y.pos.lat_rad += dx[0] / (r.M_m + x.pos.h_m);
    y.pos.lon_rad += dx[1] / ((r.N_m + x.pos.h_m) * std::cos(x.pos.lat_rad));
    y.pos.h_m -= dx[2];
    y.vel_n += dx.segment<3>(3);
    y.q_bn = (nav::rotvec_to_quat(dx.segment<3>(6)) * x.q_bn).normalized();
    return y;
}

Eigen::Vector3d position_difference_ned(const nav::Geodetic &a, const nav::Geodetic &b) {
    const nav::Radii r = nav::radii(b.lat_rad);
    // longitude difference wrapped, so that points either side of the antimeridian are close
    double dlon = a.lon_rad - b.lon_rad;
    if (dlon > M_PI) {
        dlon -= 2.0 * M_PI;
    } else if (dlon < -M_PI) {
        dlon += 2.0 * M_PI;
    }
    return {(a.lat_rad - b.lat_rad) * (r.M_m + b.h_m), dlon * (r.N_m + b.h_m) * std::cos(b.lat_rad), -(a.h_m - b.h_m)};
}

Vector9d state_difference(const nav::NavState &a, const nav::NavState &b) {
    Vector9d d;
    d.head<3>() = position_difference_ned(a.pos, b.pos);
    d.segment<3>(3) = a.vel_n - b.vel_n;
    d.tail<3>() = nav::quat_to_rotvec(a.q_bn * b.q_bn.conjugate());
    return d;
}

} // namespace geotraj::adjust
