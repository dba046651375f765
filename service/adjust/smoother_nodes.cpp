#include "service/adjust/smoother_nodes.hpp"

#include "service/adjust/adjust_error.hpp"

#include <Eigen/Cholesky>

namespace geotraj::adjust {

ErrorVector state_units() {
    ErrorVector u;
    u << 1, 1, 1, 1e-2, 1e-2, 1e-2, 1e-5, 1e-5, 1e-5, 1e-4, 1e-4, 1e-4, 1e-7, 1e-7, 1e-7, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4,
        1e-4, 1e-2, 1e-2, 1e-2;
    return u;
}

int dgps_group(int component, bool fixed) {
    if (component > 2) {
        return kVelocity;
    }
    if (fixed) {
        return component < 2 ? kHorizontal : kVertical;
    }
    return component < 2 ? kHorizontalNotFixed : kVerticalNotFixed;
}

int variance_group(const Observation &o, int component) {
    return o.zero_velocity ? kZeroVelocity : dgps_group(component, o.fixed);
}

ErrorMatrix combined_noise(const std::array<ErrorMatrix, kNoiseGroups> &Q, const ErrorMatrix &Q_fixed,
                           const NoiseDensities &q) {
    ErrorMatrix sum = Q_fixed;
    for (int g = 0; g < kNoiseGroups; ++g) {
        sum += q[static_cast<std::size_t>(g)] * Q[static_cast<std::size_t>(g)];
    }
    return sum;
}

ErrorMatrix process_noise(const Node &n, const NoiseDensities &q) {
    ErrorMatrix sum = ErrorMatrix::Zero();
    auto driven = sum.topLeftCorner<kDrivenStates, kDrivenStates>();
    driven = n.Q.fixed;
    for (int g = kVrw; g <= kGyroBiasWalk; ++g) {
        driven += q[static_cast<std::size_t>(g)] * n.Q.imu[static_cast<std::size_t>(g)];
    }
    sum.bottomRightCorner<3, 3>() = q[kDgpsHorizontalWalk] * n.Q.dgps[0] + q[kDgpsVerticalWalk] * n.Q.dgps[1];
    return sum;
}

ErrorMatrix symmetric(const ErrorMatrix &P) { return 0.5 * (P + P.transpose()); }

Eigen::Vector3d dgps_prior_variance(const NoiseDensities &q, double tau_s) {
    const double unit = state_units()[kDgpsErrorStates];
    const double h = q[kDgpsHorizontalWalk] * tau_s / 2.0, v = q[kDgpsVerticalWalk] * tau_s / 2.0;
    // a held (zero) process keeps a std of 1e-3 of the unit, as held sensor errors do
    return Eigen::Vector3d(h, h, v).cwiseMax(1e-6 * unit * unit) / (unit * unit);
}

double filter_nodes(std::vector<Node> &nodes, const FilterSettings &fs) {
    double log_likelihood = 0.0;
    ErrorVector z = fs.prior_z;
    ErrorMatrix P = fs.prior_P;
    P.block<3, kErrorStates>(kDgpsErrorStates, 0).setZero();
    P.block<kErrorStates, 3>(0, kDgpsErrorStates).setZero();
    P.block<3, 3>(kDgpsErrorStates, kDgpsErrorStates).diagonal() = dgps_prior_variance(fs.q, fs.dgps_tau_s);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        Node &n = nodes[k];
        if (k > 0) {
            z = n.Phi * z + n.shift;
            P = symmetric(n.Phi * P * n.Phi.transpose() + process_noise(n, fs.q));
        }
        n.z_p = z;
        n.P_p = P;
        for (Observation &o : n.obs) {
            if (o.zero_velocity && !fs.use_zero_velocity) {
                o.rejected = false;
                continue;
            }
            const int d = o.dim;
            const Eigen::MatrixXd H = o.H.topRows(d);
            Eigen::VectorXd var(d);
            for (int i = 0; i < d; ++i) {
                var[i] = o.var[i] * fs.r[static_cast<std::size_t>(variance_group(o, i))];
            }
            const Eigen::MatrixXd PHt = P * H.transpose();
            Eigen::MatrixXd S = H * PHt;
            S.diagonal() += var;
            const Eigen::VectorXd nu = o.y.head(d) - H * z;
            const Eigen::LLT<Eigen::MatrixXd> llt(S);
            if (llt.info() != Eigen::Success) {
                throw AdjustError("the smoother's innovation covariance is not positive definite");
            }
            o.T = nu.dot(llt.solve(nu));
            const double crit = d == 3 ? fs.crit3 : fs.crit6;
            o.rejected = crit > 0.0 && o.T > crit;
            if (o.rejected) {
                continue;
            }
            log_likelihood -= 0.5 * (2.0 * llt.matrixLLT().diagonal().array().log().sum() + o.T);
            const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();
            z += K * nu;
            // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T
            const ErrorMatrix IKH = ErrorMatrix::Identity() - K * H;
            P = symmetric(IKH * P * IKH.transpose() + K * var.asDiagonal() * K.transpose());
        }
        n.z_f = z;
        n.P_f = P;
    }
    return log_likelihood;
}

void smooth_nodes(std::vector<Node> &nodes) {
    Node &last = nodes.back();
    last.z_s = last.z_f;
    last.P_s = last.P_f;
    for (std::size_t k = nodes.size() - 1; k-- > 0;) {
        Node &n = nodes[k];
        const Node &next = nodes[k + 1];
        const Eigen::LDLT<ErrorMatrix> ldlt(next.P_p);
        // G = P_f(k) Phi^T P_p(k+1)^-1, from G^T = P_p(k+1)^-1 Phi P_f(k)
        const ErrorMatrix G = ldlt.solve(next.Phi * n.P_f).transpose();
        n.z_s = n.z_f + G * (next.z_s - next.z_p);
        n.P_s = symmetric(n.P_f + G * (next.P_s - next.P_p) * G.transpose());
    }
}

} // namespace geotraj::adjust
