#include "service/nav/attitude.hpp"

#include <cmath>
#include <numbers>

namespace geotraj::nav {

Eigen::Matrix3d euler_to_dcm(const Euler &e) {
    const double sr = std::sin(e.roll_rad), cr = std::cos(e.roll_rad);
    const double sp = std::sin(e.pitch_rad), cp = std::cos(e.pitch_rad);
    const double sy = std::sin(e.yaw_rad), cy = std::cos(e.yaw_rad);
    Eigen::Matrix3d C;
    // Titterton & Weston eq. 3.47 (transposed to C_b^n)
    C << cp * cy, -cr * sy + sr * sp * cy, sr * sy + cr * sp * cy, //
        cp * sy, cr * cy + sr * sp * sy, -sr * cy + cr * sp * sy,  //
        -sp, sr * cp, cr * cp;
    return C;
}

Euler dcm_to_euler(const Eigen::Matrix3d &C_bn) {
    // Titterton & Weston eq. 3.66
    Euler e;
    e.pitch_rad = std::atan2(-C_bn(2, 0), std::hypot(C_bn(2, 1), C_bn(2, 2)));
    e.roll_rad = std::atan2(C_bn(2, 1), C_bn(2, 2));
    e.yaw_rad = std::atan2(C_bn(1, 0), C_bn(0, 0));
    return e;
}

Eigen::Quaterniond euler_to_quat(const Euler &e) {
    // Product of the three elementary rotations, q = q_z(yaw) q_y(pitch) q_x(roll)
    // (Groves eq. 2.39).
    const double hr = 0.5 * e.roll_rad, hp = 0.5 * e.pitch_rad, hy = 0.5 * e.yaw_rad;
    const double sr = std::sin(hr), cr = std::cos(hr);
    const double sp = std::sin(hp), cp = std::cos(hp);
    const double sy = std::sin(hy), cy = std::cos(hy);
    return Eigen::Quaterniond(cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                              cr * cp * sy - sr * sp * cy);
}

Euler quat_to_euler(const Eigen::Quaterniond &q_bn) { return dcm_to_euler(q_bn.toRotationMatrix()); }

Eigen::Quaterniond rotvec_to_quat(const Eigen::Vector3d &phi) {
    const double a2 = phi.squaredNorm();
    double c, s_over_a; // cos(a/2) and sin(a/2)/a
    if (a2 < 1e-6) {
        // Taylor series; the first omitted terms are below 1e-22 for |phi| < 1e-3.
        c = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
        s_over_a = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
    } else {
        const double a = std::sqrt(a2);
        c = std::cos(0.5 * a);
        s_over_a = std::sin(0.5 * a) / a;
    }
    return Eigen::Quaterniond(c, s_over_a * phi.x(), s_over_a * phi.y(), s_over_a * phi.z());
}

Eigen::Vector3d quat_to_rotvec(const Eigen::Quaterniond &q_in) {
    // Choose the representative with w >= 0 so the angle is in [0, pi].
    const Eigen::Quaterniond q = q_in.w() < 0.0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
    const double s = q.vec().norm();
    if (s < 1e-3) {
        // angle = 2 atan(x), x = s / w: the series 2 (x - x^3/3 + x^5/5) is exact to 1e-18 here
        const double x2 = s * s / (q.w() * q.w());
        return (2.0 / q.w()) * (1.0 - x2 / 3.0 + x2 * x2 / 5.0) * q.vec();
    }
    const double angle = 2.0 * std::atan2(s, q.w());
    return (angle / s) * q.vec();
}

Eigen::Matrix3d skew(const Eigen::Vector3d &v) {
    Eigen::Matrix3d m;
    m << 0.0, -v.z(), v.y(), //
        v.z(), 0.0, -v.x(),  //
        -v.y(), v.x(), 0.0;
    return m;
}

double wrap_pi(double angle_rad) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    double a = std::fmod(angle_rad + std::numbers::pi, kTwoPi);
    if (a <= 0.0) {
        a += kTwoPi;
    }
    return a - std::numbers::pi;
}

} // namespace geotraj::nav
