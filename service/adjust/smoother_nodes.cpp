#include "service/adjust/smoother_nodes.hpp"

#include "service/adjust/adjust_error.hpp"
#include "service/adjust/column_product.hpp"
#include "service/adjust/statistics.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <utility>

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

void add_process_noise(ErrorMatrix &P, const IntervalNoise &Q, const NoiseDensities &q) {
    auto driven = P.topLeftCorner<kDrivenStates, kDrivenStates>();
    driven += Q.fixed;
    for (int g = kVrw; g <= kGyroBiasWalk; ++g) {
        driven += q[static_cast<std::size_t>(g)] * Q.imu[static_cast<std::size_t>(g)];
    }
    P.bottomRightCorner<3, 3>() += q[kDgpsHorizontalWalk] * Q.dgps[0] + q[kDgpsVerticalWalk] * Q.dgps[1];
}

ErrorMatrix process_noise(const IntervalNoise &Q, const NoiseDensities &q) {
    ErrorMatrix sum = ErrorMatrix::Zero();
    add_process_noise(sum, Q, q);
    return sum;
}

ErrorMatrix symmetric(const ErrorMatrix &P) { return 0.5 * (P + P.transpose()); }

namespace {

// The rows a transition of the nodes' shape moves: the navigation states.
constexpr int kMoved = kSensorErrorStates;
// The rows it keeps: the biases (random walks) and the scale factors (constants).
constexpr int kKept = kDgpsErrorStates - kMoved;

// Throws unless Phi has the nodes' shape (transition_product in smoother_nodes.hpp).
void require_transition_shape(const ErrorMatrix &Phi) {
    // block by block, each by the sum of its absolute differences from its shape's (a NaN fails
    // it too): it runs at every node of every filter and smoother run, and sums vectorize
    const double d = Phi(kDgpsErrorStates, kDgpsErrorStates);
    const auto zero = [](const auto &block) { return block.cwiseAbs().sum() == 0.0; };
    using Kept = Eigen::Matrix<double, kKept, kKept>;
    const bool shaped = zero(Phi.topRightCorner<kMoved, 3>()) && zero(Phi.block<kKept, kMoved>(kMoved, 0)) &&
                        zero(Phi.block<kKept, kKept>(kMoved, kMoved) - Kept::Identity()) &&
                        zero(Phi.block<kKept, 3>(kMoved, kDgpsErrorStates)) &&
                        zero(Phi.bottomLeftCorner<3, kDgpsErrorStates>()) &&
                        zero(Phi.bottomRightCorner<3, 3>() - d * Eigen::Matrix3d::Identity());
    if (!shaped) {
        throw std::logic_error("transition_product: a transition not of the error model's shape");
    }
}

// Phi M by the blocks of a Phi of the nodes' shape (not checked here), M a matrix or a vector of
// the states.
template <typename Matrix> Matrix shaped_product(const ErrorMatrix &Phi, const Matrix &M) {
    Matrix out;
    column_product(Phi.topLeftCorner<kMoved, kDgpsErrorStates>(), M.template topRows<kDgpsErrorStates>(),
                   out.template topRows<kMoved>());
    out.template middleRows<kKept>(kMoved) = M.template middleRows<kKept>(kMoved);
    out.template bottomRows<3>() = Phi(kDgpsErrorStates, kDgpsErrorStates) * M.template bottomRows<3>();
    return out;
}

using NavigationColumns = Eigen::Matrix<double, kErrorStates, kMoved>;
// the states before the DGPS errors': navigation and sensor errors
using BeforeDgpsBlock = Eigen::Matrix<double, kDgpsErrorStates, kDgpsErrorStates>;

// The lower triangle of a block copied into its upper one.
template <typename Block> void mirror_lower(Block &&m) {
    m.template triangularView<Eigen::StrictlyUpper>() = m.transpose();
}

} // namespace

ErrorMatrix back_propagated_information(const ErrorMatrix &Phi, const ErrorMatrix &N) {
    require_transition_shape(Phi);
    // Phi = [T; 0 I 0; 0 0 d I] with T its navigation rows (transition_product): Phi^T N Phi by
    // those blocks, for a symmetric N. Y = N Phi in the columns before the DGPS errors' is N's
    // navigation columns times T plus N's own columns where Phi keeps them.
    const auto T = Phi.topLeftCorner<kMoved, kDgpsErrorStates>();
    const double d = Phi(kDgpsErrorStates, kDgpsErrorStates);
    Eigen::Matrix<double, kErrorStates, kDgpsErrorStates> Y;
    column_product(N.leftCols<kMoved>(), T, Y);
    Y.rightCols<kKept>() += N.middleCols<kKept>(kMoved);
    ErrorMatrix out;
    // Phi^T Y: T^T times Y's navigation rows, plus Y's own rows where Phi keeps them
    BeforeDgpsBlock top;
    const Eigen::Matrix<double, kDgpsErrorStates, kMoved> T_t = T.transpose();
    column_product(T_t, Y.topRows<kMoved>(), top);
    top.bottomRows<kKept>() += Y.middleRows<kKept>(kMoved);
    out.topLeftCorner<kDgpsErrorStates, kDgpsErrorStates>() = 0.5 * (top + top.transpose());
    // the DGPS errors' rows: d times Y's; their columns by symmetry
    out.bottomLeftCorner<3, kDgpsErrorStates>() = d * Y.bottomRows<3>();
    out.topRightCorner<kDgpsErrorStates, 3>() = out.bottomLeftCorner<3, kDgpsErrorStates>().transpose();
    out.bottomRightCorner<3, 3>() = (d * d) * N.bottomRightCorner<3, 3>();
    mirror_lower(out.bottomRightCorner<3, 3>());
    return out;
}

ErrorMatrix transition_product(const ErrorMatrix &Phi, const ErrorMatrix &M) {
    require_transition_shape(Phi);
    return shaped_product(Phi, M);
}

ErrorVector transition_product(const ErrorMatrix &Phi, const ErrorVector &z) {
    require_transition_shape(Phi);
    return shaped_product(Phi, z);
}

ErrorVector transposed_transition_product(const ErrorMatrix &Phi, const ErrorVector &r) {
    require_transition_shape(Phi);
    ErrorVector out;
    out.head<kDgpsErrorStates>().noalias() =
        Phi.topLeftCorner<kMoved, kDgpsErrorStates>().transpose() * r.head<kMoved>();
    out.segment<kKept>(kMoved) += r.segment<kKept>(kMoved); // the kept rows' own share (Phi's identity rows)
    out.tail<3>() = Phi(kDgpsErrorStates, kDgpsErrorStates) * r.tail<3>();
    return out;
}

ErrorMatrix propagated_covariance(const ErrorMatrix &Phi, const ErrorMatrix &P) {
    require_transition_shape(Phi);
    // Phi P Phi^T by the blocks of Phi = [T; 0 I 0; 0 0 d I] (transition_product), for a
    // symmetric P. X = P Phi^T in the navigation columns is P T^T; Phi's other rows keep P's
    // rows (d times for the DGPS errors), so that only the navigation block is a second product.
    const auto T = Phi.topLeftCorner<kMoved, kDgpsErrorStates>();
    const double d = Phi(kDgpsErrorStates, kDgpsErrorStates);
    NavigationColumns X;
    column_product(P.leftCols<kDgpsErrorStates>(), T.transpose(), X);
    ErrorMatrix out;
    Eigen::Matrix<double, kMoved, kMoved> nn;
    column_product(T, X.topRows<kDgpsErrorStates>(), nn);
    out.topLeftCorner<kMoved, kMoved>() = 0.5 * (nn + nn.transpose());
    out.block<kKept, kMoved>(kMoved, 0) = X.middleRows<kKept>(kMoved);
    out.bottomLeftCorner<3, kMoved>() = d * X.bottomRows<3>();
    out.block<kKept, kKept>(kMoved, kMoved) = P.block<kKept, kKept>(kMoved, kMoved);
    out.block<3, kKept>(kDgpsErrorStates, kMoved) = d * P.block<3, kKept>(kDgpsErrorStates, kMoved);
    out.bottomRightCorner<3, 3>() = (d * d) * P.bottomRightCorner<3, 3>();
    // the upper triangle by symmetry
    mirror_lower(out.bottomRightCorner<kErrorStates - kMoved, kErrorStates - kMoved>());
    out.topRightCorner<kMoved, kErrorStates - kMoved>() =
        out.bottomLeftCorner<kErrorStates - kMoved, kMoved>().transpose();
    return out;
}

Eigen::Vector3d dgps_prior_variance(const NoiseDensities &q, double tau_s) {
    const double unit = state_units()[kDgpsErrorStates];
    const double h = q[kDgpsHorizontalWalk] * tau_s / 2.0, v = q[kDgpsVerticalWalk] * tau_s / 2.0;
    // a held (zero) process keeps a std of 1e-3 of the unit, as held sensor errors do
    return Eigen::Vector3d(h, h, v).cwiseMax(1e-6 * unit * unit) / (unit * unit);
}

namespace {

// What filter() carries from observation to observation.
struct FilterState {
    ErrorVector z;
    ErrorMatrix P;
    Eigen::Matrix<double, kErrorStates, 3> A; // the lever-arm regression's sensitivity
    double log_likelihood = 0.0;
};

// The measurement update of one observation o (D rows) at node k: the Kalman gain
// K = P H^T S^-1, S = H P H^T + R, z += K nu, and the Joseph form (Bucy & Joseph 1968)
// P = (I - K H) P (I - K H)^T + K R K^T, positive semi-definite for any gain (the form a filter
// takes for its robustness to a gain off by rounding). Expanded it is
// P - K (P H^T)^T - P H^T K^T + K S K^T, that is P - (B + B^T) with B = K (P H^T - K S / 2)^T:
// one product of the state dimension, and a change that is exactly symmetric (P stays as
// symmetric as it came). Keeps nu^T S^-1 nu in o.T and adds the innovation's ln L to f.
template <int D>
void update(FilterState &f, Observation &o, const FilterSettings &fs, LeverArmRegression *lever_arm,
            std::vector<Innovation> *innovations, std::size_t k, std::size_t j) {
    using Shapes = ObservationShapes<D>;
    const int d = o.dim;
    const typename Shapes::ByState H = o.H.topRows(d);
    // nu and R's diagonal as the Innovation keeps them (of the capacity of six)
    ObservationVector var(d);
    for (int i = 0; i < d; ++i) {
        var[i] = o.var[i] * fs.r[static_cast<std::size_t>(variance_group(o, i))];
    }
    const typename Shapes::StateBy PHt = f.P.lazyProduct(H.transpose());
    typename Shapes::Square S = H.lazyProduct(PHt);
    S.diagonal() += var;
    const ObservationVector nu = o.y.head(d) - H * f.z;
    const Eigen::LLT<typename Shapes::Square> llt(S);
    if (llt.info() != Eigen::Success) {
        throw AdjustError("the smoother's innovation covariance is not positive definite");
    }
    o.T = nu.dot(llt.solve(nu));
    f.log_likelihood -= 0.5 * (2.0 * llt.matrixLLT().diagonal().array().log().sum() + o.T);
    const typename Shapes::StateBy K = llt.solve(PHt.transpose()).transpose();
    f.z += K * nu;
    if (lever_arm != nullptr) {
        const typename Shapes::ByLever E = H * f.A + o.G.topRows(d);
        const typename Shapes::ByLever SiE = llt.solve(E);
        lever_arm->information += E.transpose() * SiE;
        lever_arm->normal += SiE.transpose() * nu;
        f.A -= K * E;
    }
    if (innovations != nullptr) {
        innovations->push_back({k, j, K, llt.solve(Shapes::Square::Identity(d, d)), nu, var});
    }
    const typename Shapes::StateBy half = PHt - 0.5 * K.lazyProduct(S);
    const ErrorMatrix B = K.lazyProduct(half.transpose());
    f.P -= B + B.transpose();
}

// filter_nodes, with the lever-arm regression when `lever_arm` is given and the innovations
// kept when `innovations` is.
double filter(std::vector<Node> &nodes, const FilterSettings &fs, LeverArmRegression *lever_arm,
              std::vector<Innovation> *innovations) {
    if (innovations != nullptr) {
        innovations->clear();
    }
    FilterState f;
    f.A.setZero();
    f.z = fs.prior_z;
    f.P = fs.prior_P;
    f.P.block<3, kErrorStates>(kDgpsErrorStates, 0).setZero();
    f.P.block<kErrorStates, 3>(0, kDgpsErrorStates).setZero();
    f.P.block<3, 3>(kDgpsErrorStates, kDgpsErrorStates).diagonal() = dgps_prior_variance(fs.q, fs.dgps_tau_s);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        Node &n = nodes[k];
        if (k > 0) {
            f.z = transition_product(n.Phi, f.z) + n.shift;
            f.P = propagated_covariance(n.Phi, f.P);
            add_process_noise(f.P, n.Q, fs.q);
            if (lever_arm != nullptr) {
                f.A = n.Phi * f.A;
            }
        }
        n.z_p = f.z;
        n.P_p = f.P;
        for (std::size_t j = 0; j < n.obs.size(); ++j) {
            Observation &o = n.obs[j];
            if (o.rejected || (o.zero_velocity && !fs.use_zero_velocity)) {
                continue;
            }
            with_observation_shape(
                o.dim, [&](auto rows) { update<decltype(rows)::value>(f, o, fs, lever_arm, innovations, k, j); });
        }
        n.z_f = f.z;
        n.P_f = f.P;
    }
    return f.log_likelihood;
}

} // namespace

double filter_nodes(std::vector<Node> &nodes, const FilterSettings &fs) { return filter(nodes, fs, nullptr, nullptr); }

double filter_nodes(std::vector<Node> &nodes, const FilterSettings &fs, LeverArmRegression &lever_arm) {
    lever_arm = {};
    return filter(nodes, fs, &lever_arm, nullptr);
}

double filter_nodes(std::vector<Node> &nodes, const FilterSettings &fs, std::vector<Innovation> &innovations) {
    return filter(nodes, fs, nullptr, &innovations);
}

Eigen::MatrixXd residual_covariance(const Node &n, const Observation &o, const DgpsFactors &r) {
    const Eigen::MatrixXd H = o.H.topRows(o.dim);
    // used: Q_e = R - H P_s H^T, the covariance of the smoothed residual (Koch 1999 eq. 3.101);
    // left out: R + H P_s H^T, that of its prediction by the rest
    Eigen::MatrixXd Q = H * n.P_s * H.transpose();
    if (!o.rejected) {
        Q = -Q;
    }
    for (int i = 0; i < o.dim; ++i) {
        Q(i, i) += o.var[i] * r[static_cast<std::size_t>(variance_group(o, i))];
    }
    return Q;
}

std::optional<double> outlier_statistic(const Node &n, const Observation &o, const DgpsFactors &r) {
    const Eigen::MatrixXd Q = residual_covariance(n, o, r);
    for (int i = 0; i < o.dim; ++i) {
        if (Q(i, i) <= 1e-4 * o.var[i] * r[static_cast<std::size_t>(variance_group(o, i))]) {
            return std::nullopt; // a component the data cannot check (redundancy number ~0)
        }
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(Q);
    if (llt.info() != Eigen::Success) {
        return std::nullopt;
    }
    const Eigen::VectorXd e = o.y.head(o.dim) - o.H.topRows(o.dim) * n.z_s;
    return e.dot(llt.solve(e));
}

double robust_test_scale(const std::vector<Node> &nodes, const DgpsFactors &r) {
    std::vector<double> ratios;
    for (const Node &n : nodes) {
        for (const Observation &o : n.obs) {
            if (o.rejected || o.zero_velocity) {
                continue;
            }
            if (const std::optional<double> T = outlier_statistic(n, o, r)) {
                ratios.push_back(*T / chi2_quantile(0.5, o.dim));
            }
        }
    }
    return median_test_scale(std::move(ratios));
}

int reject_outliers(std::vector<Node> &nodes, const DgpsFactors &r, const std::array<double, 7> &crit_by_dim,
                    int64_t window_us) {
    struct Candidate {
        Observation *o;
        int64_t utime;
        double ratio; // T / its critical value
    };
    std::vector<Candidate> candidates;
    int changed = 0;
    for (Node &n : nodes) {
        for (Observation &o : n.obs) {
            const std::optional<double> T = outlier_statistic(n, o, r);
            if (!T) {
                continue;
            }
            const double crit = crit_by_dim[static_cast<std::size_t>(o.dim)];
            if (o.rejected && *T < crit) {
                o.rejected = false; // the rest predict it well again (its neighbours' outlier is out)
                ++changed;
            } else if (!o.rejected && *T > crit) {
                candidates.push_back({&o, n.utime, *T / crit});
            }
        }
    }
    // strongest first; one per window, since an outlier also pulls its neighbours' residuals
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate &a, const Candidate &b) { return a.ratio > b.ratio; });
    std::vector<int64_t> taken;
    for (const Candidate &c : candidates) {
        const bool near =
            std::any_of(taken.begin(), taken.end(), [&](int64_t t) { return std::llabs(t - c.utime) < window_us; });
        if (!near) {
            c.o->rejected = true;
            taken.push_back(c.utime);
        }
    }
    return changed + static_cast<int>(taken.size());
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
        const ErrorMatrix G = ldlt.solve(transition_product(next.Phi, n.P_f)).transpose();
        n.z_s = n.z_f + G * (next.z_s - next.z_p);
        n.P_s = symmetric(n.P_f + G * (next.P_s - next.P_p) * G.transpose());
    }
}

} // namespace geotraj::adjust
