#include "service/adjust/noise_estimation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace geotraj::adjust {

namespace {

constexpr int kComponents = kNoiseGroups + kDgpsGroups;
using Params = NoiseGradient;
using ParamMatrix = Eigen::Matrix<double, kComponents, kComponents>;

const double kPriorSigma = std::log(1000.0);
const double kPriorWeight = 1.0 / (kPriorSigma * kPriorSigma);
constexpr int kMaxIterations = 40;
// Converged when no component's last and next expected change exceeds kStdFraction of its
// std, or kTolerance (in ln theta) where that is larger.
constexpr double kStdFraction = 0.1;
constexpr double kTolerance = 0.01;
// The largest change of one component in one step (in ln theta).
constexpr double kMaxStep = 3.0;
// The step of the curvature's differences (in ln theta).
constexpr double kDifferenceStep = 0.05;

// The objective to be minimized, f = -ln L - ln prior (noise_estimation.hpp), over the
// components `mask` frees (1; 0 where held).
double objective(double log_likelihood, const Params &phi, const Params &phi0, const Params &mask) {
    return -log_likelihood + 0.5 * kPriorWeight * (phi - phi0).cwiseProduct(mask).squaredNorm();
}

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

// One innovation's step of score()'s backward pass, observation o of D rows (ObservationShapes):
//   u = S^-1 nu - K^T r,  M = S^-1 + K^T N K,  the DGPS factors' terms,
//   N <- N + H^T M H - H^T (N K)^T - (N K) H,  r <- r + H^T u,
// N's change as Y + Y^T with Y = H^T (M H / 2 - (N K)^T): one product of the state dimension.
template <int D>
void back_step(const Innovation &in, const Observation &o, ErrorVector &r, ErrorMatrix &N, NoiseScore &s) {
    using Shapes = ObservationShapes<D>;
    const int d = o.dim;
    const typename Shapes::ByState H = o.H.topRows(d);
    const typename Shapes::StateBy K = in.K;
    const typename Shapes::StateBy NK = N.lazyProduct(K);
    const typename Shapes::Square M = in.S_inv + K.transpose().lazyProduct(NK);
    const typename Shapes::Vector u = in.S_inv * in.nu - K.transpose() * r;
    for (int i = 0; i < d; ++i) {
        const int g = variance_group(o, i);
        if (g >= kHorizontalNotFixed) {
            continue; // held (noise_model.hpp): not-fixed fixes, zero-velocity updates
        }
        s.gradient[kNoiseGroups + g] += 0.5 * in.var[i] * (u[i] * u[i] - M(i, i));
        ++s.r_count[static_cast<std::size_t>(g)];
    }
    const typename Shapes::ByState Z = 0.5 * M.lazyProduct(H) - NK.transpose();
    const ErrorMatrix Y = H.transpose().lazyProduct(Z);
    N += Y + Y.transpose();
    r += H.transpose() * u;
}

// ln L of the filter's innovations and its gradient in phi (noise_estimation.hpp), by one
// backward pass over the innovations: the disturbance smoother (de Jong 1989; Koopman 1993;
// Durbin & Koopman 2012 §4.5) in the form of the fast state smoother's recursions (Durbin &
// Koopman eq. 4.44 and 4.69), which carries r_k = P_p^-1 (z_s - z_p) and
// N_k = P_p^-1 (P_p - P_s) P_p^-1 back without a factorization of P_p or the smoothed moments:
// at each observation (the filter's sequential updates, gain K, L = I - K H)
//   u = S^-1 nu - K^T r,   r <- H^T u + r,   N <- H^T (S^-1 + K^T N K) H + L^T N L,
// where u and K^T N K (taken before the update) give the smoothed residual e = R u and
// Var(e | all) = R - R (S^-1 + K^T N K) R; across a transition r <- Phi^T r, N <- Phi^T N Phi.
// In phi = ln theta, with U_g a group's noise per unit density over the interval to node k,
//   d ln L / d phi_qg = 1/2 q_g sum_k [r_k^T U_gk r_k - tr(U_gk N_k)],
//   d ln L / d phi_rg = 1/2 sum_i [(e_i^2 + Var(e_i)) / R_i - 1] = 1/2 sum_i R_i [u_i^2 - (S^-1 + K^T N K)_ii]:
// no inverse of Q and no difference of smoothed moments (with those the score of a small walk
// is lost in the rounding). Leaves the nodes filtered, not smoothed.
NoiseScore score(std::vector<Node> &nodes, const FilterSettings &fs, std::vector<Innovation> &innovations) {
    NoiseScore s;
    s.log_likelihood = filter_nodes(nodes, fs, innovations);
    ErrorVector r = ErrorVector::Zero();
    ErrorMatrix N = ErrorMatrix::Zero();
    std::size_t next = innovations.size();
    for (std::size_t k = nodes.size(); k-- > 0;) {
        const Node &n = nodes[k];
        for (; next > 0 && innovations[next - 1].node == k; --next) {
            const Innovation &in = innovations[next - 1];
            const Observation &o = n.obs[in.obs];
            with_observation_shape(o.dim, [&](auto rows) { back_step<decltype(rows)::value>(in, o, r, N, s); });
        }
        if (k == 0) {
            // the DGPS errors' prior at the first node is their stationary variance, q tau / 2:
            // in phi = ln q, 1/2 (E[e0^2] / var - 1) per state, with z_s = z_p + P_p r and
            // P_s = P_p - P_p N P_p
            const Eigen::Vector3d var = dgps_prior_variance(fs.q, fs.dgps_tau_s);
            for (int i = 0; i < 3; ++i) {
                const int j = kDgpsErrorStates + i;
                const double z_s = n.z_p[j] + n.P_p.row(j).dot(r);
                const double P_s = n.P_p(j, j) - n.P_p.row(j).dot(N * n.P_p.col(j));
                s.gradient[i < 2 ? kDgpsHorizontalWalk : kDgpsVerticalWalk] += 0.5 * ((z_s * z_s + P_s) / var[i] - 1.0);
            }
            break;
        }
        // every interval's noise groups, a break's too: the biases walk and the DGPS errors decay
        // over the gap with their groups' densities (its prior of fresh navigation states is Q_fixed,
        // no group's); a join's are zero. Each group's U only in the states it drives (IntervalNoise).
        const auto r_driven = r.head<kDrivenStates>();
        const auto N_driven = N.topLeftCorner<kDrivenStates, kDrivenStates>();
        for (int g = kVrw; g <= kGyroBiasWalk; ++g) {
            const auto gu = static_cast<std::size_t>(g);
            const DrivenMatrix &U = n.Q.imu[gu];
            s.gradient[g] += 0.5 * fs.q[gu] * (r_driven.dot(U * r_driven) - U.cwiseProduct(N_driven).sum());
        }
        const auto r_dgps = r.tail<3>();
        const auto N_dgps = N.bottomRightCorner<3, 3>();
        for (int g = kDgpsHorizontalWalk; g <= kDgpsVerticalWalk; ++g) {
            const auto gu = static_cast<std::size_t>(g);
            const Eigen::Matrix3d &U = n.Q.dgps[gu - kDgpsHorizontalWalk];
            s.gradient[g] += 0.5 * fs.q[gu] * (r_dgps.dot(U * r_dgps) - U.cwiseProduct(N_dgps).sum());
        }
        r = transposed_transition_product(n.Phi, r);
        N = back_propagated_information(n.Phi, N);
    }
    return s;
}

// Components held where they start (the other free): their step, gradient and curvature do not
// count.
using FreeMask = std::array<bool, kComponents>;

// The estimate from `start` over the free components, in at most max_iterations steps. H_start,
// when given, is the first inverse curvature (otherwise taken by differences at the start); the
// std come from the inverse curvature at the end (H_start's or the one by differences, updated
// by the quasi-Newton steps).
struct Run {
    NoiseEstimate estimate;
    double log_likelihood = 0.0;
    ParamMatrix H_inv = ParamMatrix::Zero();
};

Run estimate_free(std::vector<Node> &nodes, const FilterSettings &settings, const NoiseModel &start,
                  const NoiseModel &centre, const FreeMask &free, const ParamMatrix *H_start,
                  int max_iterations = kMaxIterations) {
    FilterSettings fs = settings;
    const Params phi0 = to_params(centre);
    Params mask;
    for (int j = 0; j < kComponents; ++j) {
        mask[j] = free[static_cast<std::size_t>(j)] ? 1.0 : 0.0;
    }
    // objective f = -ln L - ln prior (to be minimized) and its gradient at phi (zero in the held
    // components)
    std::vector<Innovation> innovations;
    auto evaluate = [&](const Params &phi, double &f, Params &grad, NoiseScore &sc) {
        const NoiseModel m = to_model(phi);
        fs.q = m.q;
        fs.r = m.r;
        sc = score(nodes, fs, innovations);
        f = objective(sc.log_likelihood, phi, phi0, mask);
        grad = (-sc.gradient + kPriorWeight * (phi - phi0)).cwiseProduct(mask);
    };
    Run out;
    Params phi = to_params(start), grad;
    double f = 0.0;
    NoiseScore sc;
    evaluate(phi, f, grad, sc);
    // The curvature by differences of the exact gradient (the complete-data information would
    // overstate it by the information the states do not carry), made positive definite; zero in
    // the held components.
    auto inverse_hessian = [&](const Params &at, const Params &grad_at) {
        ParamMatrix H = ParamMatrix::Identity() * kPriorWeight;
        for (int j = 0; j < kComponents; ++j) {
            const bool unobserved = j >= kNoiseGroups && sc.r_count[static_cast<std::size_t>(j - kNoiseGroups)] == 0;
            if (mask[j] == 0.0 || unobserved) {
                continue; // a held component, or a DGPS group without observations (only its prior curves f)
            }
            Params p = at, g;
            double fj = 0.0;
            NoiseScore sj;
            p[j] += kDifferenceStep;
            evaluate(p, fj, g, sj);
            H.col(j) = (g - grad_at) / kDifferenceStep;
        }
        for (int j = 0; j < kComponents; ++j) {
            if (mask[j] == 0.0) {
                H.row(j).setZero();
                H.col(j).setZero();
                H(j, j) = kPriorWeight;
            }
        }
        const Eigen::SelfAdjointEigenSolver<ParamMatrix> es(0.5 * (H + H.transpose()));
        const Params ev = es.eigenvalues().cwiseMax(kPriorWeight);
        const ParamMatrix inv = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
        return ParamMatrix(mask.asDiagonal() * inv * mask.asDiagonal());
    };
    ParamMatrix H_inv;
    if (H_start != nullptr) {
        H_inv = mask.asDiagonal() * *H_start * mask.asDiagonal();
    } else {
        // leaves the nodes elsewhere: the steps below evaluate anew (without steps, the caller must)
        H_inv = inverse_hessian(phi, grad);
    }
    NoiseEstimate &est = out.estimate;
    for (est.iterations = 1; est.iterations <= max_iterations; ++est.iterations) {
        Params step = -H_inv * grad;
        const double longest = step.cwiseAbs().maxCoeff();
        if (longest > kMaxStep) {
            step *= kMaxStep / longest;
        }
        // backtracking until the Armijo condition holds
        double alpha = 1.0, f_new = 0.0;
        Params phi_new, grad_new;
        NoiseScore sc_new;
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
            // converged when no component's gradient is worth a tenth of its std
            est.converged = (H_inv.diagonal().cwiseSqrt().cwiseProduct(grad.cwiseAbs()).maxCoeff()) < kStdFraction;
            break;
        }
        const Params s = phi_new - phi, y = grad_new - grad;
        phi = phi_new;
        f = f_new;
        grad = grad_new;
        sc = sc_new;
        if (s.dot(y) > 1e-12) {
            // BFGS update of the inverse Hessian (Nocedal & Wright eq. 6.17); the held rows and
            // columns stay zero (s is zero there)
            const double rho = 1.0 / s.dot(y);
            const ParamMatrix I = ParamMatrix::Identity();
            H_inv = (I - rho * s * y.transpose()) * H_inv * (I - rho * y * s.transpose()) + rho * s * s.transpose();
        }
        // converged when each component's last step and next expected one are below a tenth of
        // its std (the inverse curvature's; at least kTolerance): the step test in the scale of
        // the variables (Dennis & Schnabel 1983 §7.2), here the scale the data give them; closer
        // than that they do not tell the estimates apart, and a component the flight barely
        // shows would creep on for many steps
        const Eigen::Array<double, kComponents, 1> tol =
            (kStdFraction * H_inv.diagonal().cwiseMax(0.0).cwiseSqrt()).cwiseMax(kTolerance).array();
        if (((H_inv * grad).cwiseAbs().array() < tol).all() && (s.cwiseAbs().array() < tol).all()) {
            est.converged = true;
            break;
        }
    }
    est.iterations = std::min(est.iterations, max_iterations);
    out.H_inv = H_inv;
    out.log_likelihood = sc.log_likelihood;
    est.model = to_model(phi);
    for (int g = 0; g < kComponents; ++g) {
        const double sd = std::sqrt(std::max(H_inv(g, g), 0.0));
        if (g < kNoiseGroups) {
            est.std.q[static_cast<std::size_t>(g)] = est.model.q[static_cast<std::size_t>(g)] * sd;
        } else {
            est.std.r[static_cast<std::size_t>(g - kNoiseGroups)] =
                est.model.r[static_cast<std::size_t>(g - kNoiseGroups)] * sd;
        }
    }
    est.std.r_count = sc.r_count;
    return out;
}

} // namespace

NoiseScore noise_score(std::vector<Node> &nodes, const FilterSettings &settings) {
    std::vector<Innovation> innovations;
    return score(nodes, settings, innovations);
}

NoiseEstimate estimate_noise_model(std::vector<Node> &nodes, const FilterSettings &settings, const NoiseModel &start,
                                   const NoiseModel &centre, const NoiseCurvature *start_curvature) {
    static_assert(std::is_same_v<NoiseCurvature, ParamMatrix>);
    FreeMask free;
    free.fill(true);
    Run best = estimate_free(nodes, settings, start, centre, free, start_curvature);
    const ParamMatrix full_inverse_curvature = best.H_inv;
    // Akaike's rule for each DGPS error walk (noise_estimation.hpp): 2 (ln L - ln L_held) > 2
    std::array<bool, kNoiseGroups> held{};
    int iterations = best.estimate.iterations;
    for (const int g : {kDgpsVerticalWalk, kDgpsHorizontalWalk}) {
        FreeMask without = free;
        without[static_cast<std::size_t>(g)] = false;
        NoiseModel at_setting = best.estimate.model;
        at_setting.q[static_cast<std::size_t>(g)] = centre.q[static_cast<std::size_t>(g)];
        Run null = estimate_free(nodes, settings, at_setting, centre, without, &best.H_inv);
        iterations += null.estimate.iterations;
        if (2.0 * (best.log_likelihood - null.log_likelihood) < 2.0) {
            free = without;
            held[static_cast<std::size_t>(g)] = true;
            best = std::move(null);
        }
    }
    if (!best.estimate.converged) {
        // the estimate of the model selected, on from where its run stopped
        best = estimate_free(nodes, settings, best.estimate.model, centre, free, &best.H_inv);
        iterations += best.estimate.iterations;
    }
    NoiseEstimate out = best.estimate;
    out.iterations = iterations;
    out.held = held;
    out.full_inverse_curvature = full_inverse_curvature;
    return out;
}

std::size_t best_noise_start(std::vector<Node> &nodes, const FilterSettings &settings,
                             const std::vector<NoiseModel> &candidates, const NoiseModel &centre) {
    if (candidates.empty()) {
        throw std::invalid_argument("best_noise_start: no candidate");
    }
    FilterSettings fs = settings;
    const Params phi0 = to_params(centre);
    std::size_t best = 0;
    double best_f = 0.0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        fs.q = candidates[i].q;
        fs.r = candidates[i].r;
        // the objective of estimate_free with every component free
        const double f = objective(filter_nodes(nodes, fs), to_params(candidates[i]), phi0, Params::Ones());
        if (i == 0 || f < best_f) {
            best = i;
            best_f = f;
        }
    }
    return best;
}

NoiseModelStd noise_model_std(std::vector<Node> &nodes, const FilterSettings &settings, const NoiseModel &model,
                              const NoiseModel &centre, const std::array<bool, kNoiseGroups> &held) {
    FreeMask free;
    free.fill(true);
    for (std::size_t g = 0; g < held.size(); ++g) {
        free[g] = !held[g];
    }
    // no steps: the gradient at the model and the curvature there by differences
    return estimate_free(nodes, settings, model, centre, free, nullptr, 0).estimate.std;
}

} // namespace geotraj::adjust
