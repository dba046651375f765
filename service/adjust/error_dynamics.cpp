#include "service/adjust/error_dynamics.hpp"

#include "service/adjust/column_product.hpp"
#include "service/nav/attitude.hpp"

#include <array>
#include <cmath>

namespace geotraj::adjust {

NoiseDensities noise_densities(const AdjustConfig &config) {
    const double tau = config.bias_correlation_time_s;
    const double tau_d = config.dgps_correlation_time_s;
    return {config.vrw_mps_per_sqrt_s * config.vrw_mps_per_sqrt_s,
            config.arw_rad_per_sqrt_s * config.arw_rad_per_sqrt_s,
            2.0 * config.accel_bias_instability_mps2 * config.accel_bias_instability_mps2 / tau,
            2.0 * config.gyro_bias_instability_radps * config.gyro_bias_instability_radps / tau,
            2.0 * config.dgps_correlated_std_m[0] * config.dgps_correlated_std_m[0] / tau_d,
            2.0 * config.dgps_correlated_std_m[1] * config.dgps_correlated_std_m[1] / tau_d};
}

ErrorTransition error_transition(const NominalStep &s, double dgps_tau_s) {
    ErrorMatrix F = ErrorMatrix::Zero();
    F.block<3, 3>(0, 3).setIdentity();
    F(5, 2) = 2.0 * s.gravity_mps2 / s.radius_m; // vertical gravity gradient (Groves eq. 14.63)
    F.block<3, 3>(3, 3) = -nav::skew(2.0 * s.w_ie_n + s.w_en_n);
    F.block<3, 3>(3, 6) = -nav::skew(s.f_n);
    F.block<3, 3>(3, 9) = -s.C_bn;
    F.block<3, 3>(6, 6) = -nav::skew(s.w_ie_n + s.w_en_n);
    F.block<3, 3>(6, 12) = -s.C_bn;
    F.block<3, 3>(3, 15) = -s.C_bn * s.f_b.asDiagonal();
    F.block<3, 3>(6, 18) = -s.C_bn * s.w_ib_b.asDiagonal();
    F.block<3, 3>(kDgpsErrorStates, kDgpsErrorStates).diagonal().setConstant(-1.0 / dgps_tau_s);
    const ErrorMatrix Fh = F * s.h_s;
    // The powers of F h by F's blocks: the sensor errors' rows of F are zero and the navigation states do not see the
    // DGPS errors, so that the navigation rows of (F h)^k are F_nn (F h)^(k-1)_n* (F_nn the first 9 x 9) and the DGPS
    // block stays diagonal. The third power is the first that carries a gyro bias into position (through the attitude
    // and the velocity), the coupling the truncation would cut first.
    constexpr int kNav = kSensorErrorStates;
    using NavRows = Eigen::Matrix<double, kNav, kDgpsErrorStates>;
    const NavRows F1 = Fh.topLeftCorner<kNav, kDgpsErrorStates>();
    const Eigen::Matrix<double, kNav, kNav> F_nn = Fh.topLeftCorner<kNav, kNav>();
    NavRows F2, F3;
    column_product(F_nn, F1, F2);
    column_product(F_nn, F2, F3);
    // Phi(u h) = exp(F u h) to third order in its power series (Groves 2013 eq. 3.33 carried one term further), the
    // DGPS errors' decay exactly
    auto transition_at = [&](double u) {
        ErrorMatrix Phi = ErrorMatrix::Identity();
        Phi.topLeftCorner<kNav, kDgpsErrorStates>() += u * F1 + (u * u / 2.0) * F2 + (u * u * u / 6.0) * F3;
        Phi.bottomRightCorner<3, 3>().diagonal().setConstant(std::exp(-u * s.h_s / dgps_tau_s));
        return Phi;
    };
    ErrorTransition t;
    t.Phi = transition_at(1.0);
    // Q_g = int_0^h Phi(s) G_g G_g^T Phi(s)^T ds (Van Loan 1978 eq. 1.3) by Simpson's rule, exact where the integrand
    // is a cubic in s (a white noise through up to one integration; a trapezoid is exact only for lines, and over a
    // second of 0.25-s steps puts 3 % too much VRW noise in the position). The IMU groups drive three states each and
    // reach the first 15 (navigation and biases): Phi G G^T Phi^T with G G^T the identity on the group's states.
    const ErrorMatrix Phi_half = transition_at(0.5);
    constexpr std::array<int, 4> first_row = {3, 6, 9, 12};
    for (int g = 0; g <= kGyroBiasWalk; ++g) {
        const int r = first_row[static_cast<std::size_t>(g)];
        const Eigen::Matrix<double, kDrivenStates, 3> end = t.Phi.block<kDrivenStates, 3>(0, r);
        const Eigen::Matrix<double, kDrivenStates, 3> mid = Phi_half.block<kDrivenStates, 3>(0, r);
        DrivenMatrix &Q = t.Q.imu[static_cast<std::size_t>(g)];
        DrivenMatrix at_mid;
        column_product(end, end.transpose(), Q);
        column_product(mid, mid.transpose(), at_mid);
        Q = (s.h_s / 6.0) * (Q + 4.0 * at_mid);
        Q.block<3, 3>(r, r).diagonal().array() += s.h_s / 6.0;
    }
    // The DGPS error walks drive their own states, which decay and couple to nothing: int_0^h exp(-2 s / tau) ds.
    const double d = t.Phi(kDgpsErrorStates, kDgpsErrorStates), per_density = 0.5 * dgps_tau_s * (1.0 - d * d);
    t.Q.dgps[0].topLeftCorner<2, 2>().diagonal().setConstant(per_density);
    t.Q.dgps[1](2, 2) = per_density;
    return t;
}

} // namespace geotraj::adjust
