#include "service/adjust/process_noise.hpp"

#include "service/adjust/column_product.hpp"
#include "service/nav/attitude.hpp"

#include <cmath>

namespace geotraj::adjust {

BridgeVariance bridge_variance(const BridgeNoise &b) {
    const double T = b.gap_s;
    return {std::pow(0.5 * b.f_std_mps2 * T * T, 2), std::pow(b.f_std_mps2 * T, 2), std::pow(b.w_std_radps * T, 2)};
}

std::vector<Matrix9d> propagate_process_noise(const std::vector<NoiseSample> &samples, const AdjustConfig &config) {
    using Matrix15d = Eigen::Matrix<double, 15, 15>;
    std::vector<Matrix9d> out;
    out.reserve(samples.size());
    Matrix15d P = Matrix15d::Zero();
    const double tau = config.bias_correlation_time_s;
    const double q_ba = 2.0 * config.accel_bias_instability_mps2 * config.accel_bias_instability_mps2 / tau;
    const double q_bg = 2.0 * config.gyro_bias_instability_radps * config.gyro_bias_instability_radps / tau;
    Matrix15d Q = Matrix15d::Zero();
    // White noise resolved in n: C (s^2 I) C^T = s^2 I for isotropic sensor noise.
    Q.block<3, 3>(3, 3).diagonal().setConstant(config.vrw_mps_per_sqrt_s * config.vrw_mps_per_sqrt_s);
    Q.block<3, 3>(6, 6).diagonal().setConstant(config.arw_rad_per_sqrt_s * config.arw_rad_per_sqrt_s);
    Q.block<3, 3>(9, 9).diagonal().setConstant(q_ba);
    Q.block<3, 3>(12, 12).diagonal().setConstant(q_bg);

    for (std::size_t j = 0; j < samples.size(); ++j) {
        if (j > 0) {
            const double h = samples[j].t_s - samples[j - 1].t_s;
            const NoiseSample &s = samples[j - 1];
            Matrix15d F = Matrix15d::Zero();
            F.block<3, 3>(0, 3).setIdentity();
            F.block<3, 3>(3, 6) = -nav::skew(s.f_n);
            F.block<3, 3>(3, 9) = s.C_bn;
            F.block<3, 3>(6, 12) = s.C_bn;
            const Matrix15d Fh = F * h;
            Matrix15d Fh2, PhiQ, PhiQPhi, PhiP;
            column_product(Fh, Fh, Fh2);
            const Matrix15d Phi = Matrix15d::Identity() + Fh + 0.5 * Fh2;
            const Matrix15d Phi_t = Phi.transpose();
            column_product(Phi, Q, PhiQ);
            column_product(PhiQ, Phi_t, PhiQPhi);
            const Matrix15d Qd = 0.5 * h * (PhiQPhi + Q);
            column_product(Phi, P, PhiP);
            column_product(PhiP, Phi_t, P);
            P += Qd;
            P.block<3, 3>(0, 0).diagonal().array() += samples[j].bridged_pos_var_m2;
            P.block<3, 3>(3, 3).diagonal().array() += samples[j].bridged_vel_var_m2ps2;
            P.block<3, 3>(6, 6).diagonal().array() += samples[j].bridged_att_var_rad2;
        }
        out.push_back(P.topLeftCorner<9, 9>());
    }
    return out;
}

} // namespace geotraj::adjust
