#include "service/adjust/error_dynamics.hpp"

#include "service/nav/attitude.hpp"

namespace geotraj::adjust {

NoiseDensities noise_densities(const AdjustConfig &config) {
    const double tau = config.bias_correlation_time_s;
    return {config.vrw_mps_per_sqrt_s * config.vrw_mps_per_sqrt_s,
            config.arw_rad_per_sqrt_s * config.arw_rad_per_sqrt_s,
            2.0 * config.accel_bias_instability_mps2 * config.accel_bias_instability_mps2 / tau,
            2.0 * config.gyro_bias_instability_radps * config.gyro_bias_instability_radps / tau};
}

ErrorTransition error_transition(const NominalStep &s) {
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
    const ErrorMatrix Fh = F * s.h_s;
    ErrorTransition t;
    t.Phi = ErrorMatrix::Identity() + Fh + 0.5 * Fh * Fh;
    constexpr std::array<int, kNoiseGroups> first_row = {3, 6, 9, 12};
    for (int g = 0; g < kNoiseGroups; ++g) {
        const int r = first_row[static_cast<std::size_t>(g)];
        // Phi G G^T Phi^T with G G^T the identity on the group's three states
        const Eigen::Matrix<double, kErrorStates, 3> PhiG = t.Phi.middleCols<3>(r);
        ErrorMatrix Q = PhiG * PhiG.transpose();
        Q.block<3, 3>(r, r) += Eigen::Matrix3d::Identity();
        t.Q[static_cast<std::size_t>(g)] = 0.5 * s.h_s * Q;
    }
    return t;
}

} // namespace geotraj::adjust
