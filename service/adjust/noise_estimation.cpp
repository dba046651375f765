#include "service/adjust/noise_estimation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace geotraj::adjust {

namespace {

constexpr int kComponents = kNoiseGroups + kDgpsGroups;
using Params = Eigen::Matrix<double, kComponents, 1>;
using ParamMatrix = Eigen::Matrix<double, kComponents, kComponents>;

// The states the IMU noise drives: position, velocity, attitude and the biases (the scale
// factors are constants). The DGPS error walks drive only the DGPS error states, so the
// process noise is block diagonal in the two sets and each is scored on its own block.
constexpr int kDriven = 15;
using DrivenMatrix = Eigen::Matrix<double, kDriven, kDriven>;

const double kPriorSigma = std::log(1000.0);
constexpr int kMaxIterations = 40;
// Converged when every component's expected change is below this (in ln theta).
constexpr double kTolerance = 0.01;
// The largest change of one component in one step (in ln theta).
constexpr double kMaxStep = 3.0;
// The step of the curvature's differences (in ln theta).
constexpr double kDifferenceStep = 0.05;

NoiseModel to_model(const Params &phi) {
    NoiseModel m;
    for (int g = 0; g < kNoiseGroups; ++g) {
        m.q[static_cast<std::size_t>(g)] = std::exp(phi[g]);
    }
    for (int g = 0; g < kDgpsGroups; ++g) {
        m.r[static_cast<std::size_t>(g)] = std::exp(phi[kNoiseGroups + g]);
    }
    return m;
}

Params to_params(const NoiseModel &m) {
    Params phi;
    for (int g = 0; g < kNoiseGroups; ++g) {
        phi[g] = std::log(m.q[static_cast<std::size_t>(g)]);
    }
    for (int g = 0; g < kDgpsGroups; ++g) {
        phi[kNoiseGroups + g] = std::log(m.r[static_cast<std::size_t>(g)]);
    }
    return phi;
}

// ln L and its gradient in phi, from filtered and smoothed nodes with model m.
struct Score {
    double log_likelihood = 0.0;
    Params gradient = Params::Zero();
    std::array<int64_t, kDgpsGroups> r_count{};
};

Score score(const std::vector<Node> &nodes, const NoiseModel &m, double log_likelihood, double dgps_tau_s) {
    Score s;
    s.log_likelihood = log_likelihood;
    {
        // the DGPS errors' prior at the first node is their stationary variance, q tau / 2:
        // in phi = ln q, 1/2 (E[e0^2] / var - 1) per state
        const Node &n = nodes.front();
        const Eigen::Vector3d var = dgps_prior_variance(m.q, dgps_tau_s);
        for (int i = 0; i < 3; ++i) {
            const int j = kDgpsErrorStates + i;
            const double e2 = n.z_s[j] * n.z_s[j] + n.P_s(j, j);
            s.gradient[i < 2 ? kDgpsHorizontalWalk : kDgpsVerticalWalk] += 0.5 * (e2 / var[i] - 1.0);
        }
    }
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const Node &n = nodes[k];
        for (const Observation &o : n.obs) {
            if (o.rejected) {
                continue;
            }
            const Eigen::VectorXd e = o.y.head(o.dim) - o.H.topRows(o.dim) * n.z_s;
            for (int i = 0; i < o.dim; ++i) {
                const double c = o.H.row(i).dot(n.P_s * o.H.row(i).transpose());
                const int g = dgps_group(i, o.fixed);
                if (g >= kHorizontalNotFixed) {
                    continue; // held (noise_model.hpp)
                }
                const double r = m.r[static_cast<std::size_t>(g)];
                // in phi = ln r: r d/dr
                s.gradient[kNoiseGroups + g] += 0.5 * ((e[i] * e[i] + c) / (r * o.var[i]) - 1.0);
                ++s.r_count[static_cast<std::size_t>(g)];
            }
        }
        if (k == 0 || n.kind != NodeKind::Step) {
            continue; // joins carry no noise, a break's prior is not a noise
        }
        const Node &prev = nodes[k - 1];
        const ErrorVector w = n.z_s - n.Phi * prev.z_s - n.shift;
        // E restricted to the driven states: the IMU block (the first 15 rows) and the DGPS
        // errors' diagonal
        const Eigen::Matrix<double, kDriven, kErrorStates> Phi_top = n.Phi.topRows<kDriven>();
        const Eigen::Matrix<double, kDriven, kErrorStates> PG_top = n.P_s.topRows<kDriven>() * prev.G.transpose();
        const DrivenMatrix cross = PG_top * Phi_top.transpose();
        const DrivenMatrix E_imu = w.head<kDriven>() * w.head<kDriven>().transpose() +
                                   n.P_s.topLeftCorner<kDriven, kDriven>() - cross - cross.transpose() +
                                   Phi_top * prev.P_s * Phi_top.transpose();
        const ErrorMatrix Q = process_noise(n, m.q);
        const Eigen::LLT<DrivenMatrix> llt(Q.topLeftCorner<kDriven, kDriven>());
        if (llt.info() == Eigen::Success) {
            const DrivenMatrix W = llt.solve(DrivenMatrix::Identity());
            for (int g = 0; g <= kGyroBiasWalk; ++g) {
                const auto gu = static_cast<std::size_t>(g);
                const DrivenMatrix WU = W * n.Q[gu].topLeftCorner<kDriven, kDriven>();
                // in phi = ln q: q d/dq
                s.gradient[g] += 0.5 * m.q[gu] * ((WU * W).cwiseProduct(E_imu).sum() - WU.trace());
            }
        }
        // the DGPS error states, each axis on its own (diagonal noise)
        for (int i = 0; i < 3; ++i) {
            const int j = kDgpsErrorStates + i;
            const auto gu = static_cast<std::size_t>(i < 2 ? kDgpsHorizontalWalk : kDgpsVerticalWalk);
            const double Qj = Q(j, j), Uj = n.Q[gu](j, j), d = n.Phi(j, j);
            // E_jj = w_j^2 + P_s(j,j) - 2 d (P_s G^T)_jj + d^2 P_s,prev(j,j) (Phi is diagonal there)
            const double Ejj =
                w[j] * w[j] + n.P_s(j, j) - 2.0 * d * n.P_s.row(j).dot(prev.G.row(j)) + d * d * prev.P_s(j, j);
            if (Qj > 0.0) {
                s.gradient[gu] += 0.5 * m.q[gu] * (Uj * Ejj / (Qj * Qj) - Uj / Qj);
            }
        }
    }
    return s;
}

} // namespace

NoiseEstimate estimate_noise_model(std::vector<Node> &nodes, const FilterSettings &settings, const NoiseModel &start,
                                   const NoiseModel &centre) {
    FilterSettings fs = settings;
    const Params phi0 = to_params(centre);
    const double prior_w = 1.0 / (kPriorSigma * kPriorSigma);
    // objective f = -ln L - ln prior (to be minimized) and its gradient at phi
    auto evaluate = [&](const Params &phi, double &f, Params &grad, Score &sc) {
        const NoiseModel m = to_model(phi);
        fs.q = m.q;
        fs.r = m.r;
        const double ll = filter_nodes(nodes, fs);
        smooth_nodes(nodes);
        sc = score(nodes, m, ll, fs.dgps_tau_s);
        f = -ll + 0.5 * prior_w * (phi - phi0).squaredNorm();
        grad = -sc.gradient + prior_w * (phi - phi0);
    };
    NoiseEstimate out;
    Params phi = to_params(start), grad;
    double f = 0.0;
    Score sc;
    evaluate(phi, f, grad, sc);
    // The curvature by differences of the exact gradient (the complete-data information would
    // overstate it by the information the states do not carry), made positive definite.
    auto inverse_hessian = [&](const Params &at, const Params &grad_at) {
        ParamMatrix H;
        for (int j = 0; j < kComponents; ++j) {
            if (j >= kNoiseGroups && sc.r_count[static_cast<std::size_t>(j - kNoiseGroups)] == 0) {
                // a DGPS group without observations: only its prior curves the objective
                H.col(j) = prior_w * Params::Unit(j);
                continue;
            }
            Params p = at, g;
            double fj = 0.0;
            Score sj;
            p[j] += kDifferenceStep;
            evaluate(p, fj, g, sj);
            H.col(j) = (g - grad_at) / kDifferenceStep;
        }
        const Eigen::SelfAdjointEigenSolver<ParamMatrix> es(0.5 * (H + H.transpose()));
        const Params ev = es.eigenvalues().cwiseMax(prior_w);
        return ParamMatrix(es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose());
    };
    ParamMatrix H_inv = inverse_hessian(phi, grad);
    evaluate(phi, f, grad, sc);
    for (out.iterations = 1; out.iterations <= kMaxIterations; ++out.iterations) {
        Params step = -H_inv * grad;
        const double longest = step.cwiseAbs().maxCoeff();
        if (longest > kMaxStep) {
            step *= kMaxStep / longest;
        }
        // backtracking until the Armijo condition holds
        double alpha = 1.0, f_new = 0.0;
        Params phi_new, grad_new;
        Score sc_new;
        bool accepted = false;
        for (int trial = 0; trial < 12; ++trial) {
            phi_new = phi + alpha * step;
            evaluate(phi_new, f_new, grad_new, sc_new);
            if (f_new <= f + 1e-4 * alpha * grad.dot(step)) {
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if (!accepted) {
            evaluate(phi, f, grad, sc); // back to the best point; no step lowers the objective
            out.converged = (H_inv.diagonal().cwiseSqrt().cwiseProduct(grad.cwiseAbs()).maxCoeff()) < 10 * kTolerance;
            break;
        }
        const Params s = phi_new - phi, y = grad_new - grad;
        phi = phi_new;
        f = f_new;
        grad = grad_new;
        sc = sc_new;
        if (s.dot(y) > 1e-12) {
            // BFGS update of the inverse Hessian (Nocedal & Wright eq. 6.17)
            const double rho = 1.0 / s.dot(y);
            const ParamMatrix I = ParamMatrix::Identity();
            H_inv = (I - rho * s * y.transpose()) * H_inv * (I - rho * y * s.transpose()) + rho * s * s.transpose();
        }
        if ((H_inv * grad).cwiseAbs().maxCoeff() < kTolerance && s.cwiseAbs().maxCoeff() < kTolerance) {
            out.converged = true;
            break;
        }
    }
    out.iterations = std::min(out.iterations, kMaxIterations);
    H_inv = inverse_hessian(phi, grad);
    evaluate(phi, f, grad, sc); // leaves the nodes at the estimate
    out.model = to_model(phi);
    for (int g = 0; g < kComponents; ++g) {
        const double sd = std::sqrt(std::max(H_inv(g, g), 0.0));
        if (g < kNoiseGroups) {
            out.std.q[static_cast<std::size_t>(g)] = out.model.q[static_cast<std::size_t>(g)] * sd;
        } else {
            out.std.r[static_cast<std::size_t>(g - kNoiseGroups)] =
                out.model.r[static_cast<std::size_t>(g - kNoiseGroups)] * sd;
        }
    }
    out.std.r_count = sc.r_count;
    return out;
}

} // namespace geotraj::adjust
