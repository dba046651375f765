#include "service/adjust/error_dynamics.hpp"

#include "service/nav/attitude.hpp"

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
    ErrorTransition t;
    t.Phi = ErrorMatrix::Identity() + Fh;
    // (F h)^2 by F's blocks: the sensor errors' rows of F are zero and the navigation states do
    // not see the DGPS errors, so the navigation rows are F_nn F_n* (F_nn its first 9 x 9) and
    // the DGPS block is the square of its diagonal
    constexpr int kNav = kSensorErrorStates;
    t.Phi.topLeftCorner<kNav, kDgpsErrorStates>().noalias() +=
        0.5 * Fh.topLeftCorner<kNav, kNav>() * Fh.topLeftCorner<kNav, kDgpsErrorStates>();
    t.Phi.bottomRightCorner<3, 3>().diagonal().array() +=
        0.5 * Fh(kDgpsErrorStates, kDgpsErrorStates) * Fh(kDgpsErrorStates, kDgpsErrorStates);
    // The IMU groups drive three states each and reach the first 15 (navigation and biases):
    // Phi G G^T Phi^T with G G^T the identity on the group's states.
    constexpr std::array<int, 4> first_row = {3, 6, 9, 12};
    for (int g = 0; g <= kGyroBiasWalk; ++g) {
        const int r = first_row[static_cast<std::size_t>(g)];
        const Eigen::Matrix<double, kDrivenStates, 3> PhiG = t.Phi.block<kDrivenStates, 3>(0, r);
        DrivenMatrix &Q = t.Q.imu[static_cast<std::size_t>(g)];
        Q.noalias() = 0.5 * s.h_s * PhiG * PhiG.transpose();
        Q.block<3, 3>(r, r).diagonal().array() += 0.5 * s.h_s;
    }
    // The DGPS error walks drive their own states, which decay and couple to nothing.
    const double d = t.Phi(kDgpsErrorStates, kDgpsErrorStates), per_density = 0.5 * s.h_s * (d * d + 1.0);
    t.Q.dgps[0].topLeftCorner<2, 2>().diagonal().setConstant(per_density);
    t.Q.dgps[1](2, 2) = per_density;
    return t;
}

} // namespace geotraj::adjust
