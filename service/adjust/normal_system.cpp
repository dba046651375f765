#include "service/adjust/normal_system.hpp"

#include "service/adjust/adjust_error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace geotraj::adjust {

namespace {

// Below this smallest eigenvalue of a unit-diagonal (Jacobi-scaled) block, the unknowns
// along its eigenvector are taken as not observable: their std would exceed 1e6 times
// what a single observation of them gives.
constexpr double kSingular = 1e-12;

[[noreturn]] void throw_unobservable(const Eigen::MatrixXd &scaled_block, const std::vector<std::string> &names,
                                     const std::string &where) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(scaled_block);
    const Eigen::VectorXd v = es.eigenvectors().col(0);
    std::vector<int> idx(static_cast<std::size_t>(v.size()));
    for (int i = 0; i < v.size(); ++i) {
        idx[static_cast<std::size_t>(i)] = i;
    }
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return std::abs(v[a]) > std::abs(v[b]); });
    std::ostringstream msg;
    msg << "the normal equations are singular" << where << ": not observable from these data: ";
    int listed = 0;
    for (int i : idx) {
        if (std::abs(v[i]) < 0.2 || listed == 4) {
            break;
        }
        msg << (listed++ ? ", " : "") << names[static_cast<std::size_t>(i)];
    }
    msg << " (smallest scaled eigenvalue " << es.eigenvalues()[0] << ")";
    throw AdjustError(msg.str());
}

double min_eigenvalue(const Eigen::MatrixXd &m) {
    if (m.rows() == 0) {
        return 1.0;
    }
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

std::vector<std::string> arc_names(int block) {
    std::vector<std::string> n;
    for (int i = 0; i < block; ++i) {
        n.push_back(arc_state_name(i));
    }
    return n;
}

} // namespace

NormalSystem::NormalSystem(const UnknownLayout &layout)
    : layout_(layout),
      diag_(static_cast<std::size_t>(layout.arcs), Eigen::MatrixXd::Zero(layout.arc_block(), layout.arc_block())),
      lower_(static_cast<std::size_t>(std::max(layout.arcs - 1, 0)),
             Eigen::MatrixXd::Zero(layout.arc_block(), layout.arc_block())),
      border_(static_cast<std::size_t>(layout.arcs), Eigen::MatrixXd::Zero(layout.arc_block(), layout.shared())),
      shared_(Eigen::MatrixXd::Zero(layout.shared(), layout.shared())),
      rhs_arc_(static_cast<std::size_t>(layout.arcs), Eigen::VectorXd::Zero(layout.arc_block())),
      rhs_shared_(Eigen::VectorXd::Zero(layout.shared())) {}

Eigen::MatrixXd NormalSystem::Covariance::joint(int k) const {
    const auto S = shared.rows();
    const auto B = arc[static_cast<std::size_t>(k)].rows();
    Eigen::MatrixXd J(B + S, B + S);
    J.topLeftCorner(B, B) = arc[static_cast<std::size_t>(k)];
    J.topRightCorner(B, S) = arc_shared[static_cast<std::size_t>(k)];
    J.bottomLeftCorner(S, B) = arc_shared[static_cast<std::size_t>(k)].transpose();
    J.bottomRightCorner(S, S) = shared;
    return J;
}

double NormalSystem::Covariance::std(const UnknownLayout &layout, int i) const {
    if (i < layout.shared_offset()) {
        const int B = layout.arc_block();
        return std::sqrt(std::max(arc[static_cast<std::size_t>(i / B)](i % B, i % B), 0.0));
    }
    const int s = i - layout.shared_offset();
    return std::sqrt(std::max(shared(s, s), 0.0));
}

NormalSystem::Solution NormalSystem::solve(double lambda, bool with_covariance) const {
    const int K = layout_.arcs;
    const int S = layout_.shared();
    const int Bn = layout_.arc_block();
    const auto Ku = static_cast<std::size_t>(K);
    using Eigen::MatrixXd;
    using Eigen::VectorXd;

    // Jacobi scaling to a unit diagonal, so that one threshold judges every unknown and
    // the Levenberg-Marquardt term lambda diag(N) becomes lambda I.
    std::vector<VectorXd> sa(Ku, VectorXd(Bn));
    for (std::size_t k = 0; k < Ku; ++k) {
        for (int i = 0; i < Bn; ++i) {
            const double d = diag_[k](i, i);
            if (!(d > 0.0) || !std::isfinite(d)) {
                throw AdjustError("the normal equations are singular in arc " + std::to_string(k) + ": " +
                                  arc_state_name(i) + " has no observation");
            }
            sa[k][i] = 1.0 / std::sqrt(d);
        }
    }
    Eigen::VectorXd ss(S);
    for (int i = 0; i < S; ++i) {
        const double d = shared_(i, i);
        if (!(d > 0.0) || !std::isfinite(d)) {
            throw AdjustError("the normal equations are singular: " + shared_name(layout_, i) +
                              " has no influence on the observations");
        }
        ss[i] = 1.0 / std::sqrt(d);
    }
    auto scaled_diag = [&](std::size_t k) {
        MatrixXd m = sa[k].asDiagonal() * diag_[k] * sa[k].asDiagonal();
        m.diagonal().array() += lambda;
        return m;
    };

    // Block Cholesky of the tridiagonal part: M_0 = D_0, G_k = E_k L_k^-T,
    // M_(k+1) = D_(k+1) - G_k G_k^T, L_k = chol(M_k).
    std::vector<MatrixXd> L(Ku), G(Ku);
    for (std::size_t k = 0; k < Ku; ++k) {
        MatrixXd M = scaled_diag(k);
        if (k > 0) {
            M -= G[k - 1] * G[k - 1].transpose();
        }
        Eigen::LLT<MatrixXd> llt(M);
        if (llt.info() != Eigen::Success || min_eigenvalue(M) < kSingular) {
            throw_unobservable(M, arc_names(Bn), " in arc " + std::to_string(k));
        }
        L[k] = llt.matrixL();
        if (k + 1 < Ku) {
            const MatrixXd E = sa[k + 1].asDiagonal() * lower_[k] * sa[k].asDiagonal();
            // G = E L^-T  <=>  L G^T = E^T
            G[k] = L[k].triangularView<Eigen::Lower>().solve(E.transpose()).transpose();
        }
    }
    // A^-1 R for a right-hand side with 9K rows (forward then backward substitution).
    auto solve_tridiagonal = [&](const std::vector<Eigen::MatrixXd> &R) {
        std::vector<Eigen::MatrixXd> z(Ku);
        for (std::size_t k = 0; k < Ku; ++k) {
            Eigen::MatrixXd r = R[k];
            if (k > 0) {
                r -= G[k - 1] * z[k - 1];
            }
            z[k] = L[k].triangularView<Eigen::Lower>().solve(r);
        }
        std::vector<Eigen::MatrixXd> x(Ku);
        for (std::size_t kk = Ku; kk-- > 0;) {
            Eigen::MatrixXd r = z[kk];
            if (kk + 1 < Ku) {
                r -= G[kk].transpose() * x[kk + 1];
            }
            x[kk] = L[kk].transpose().triangularView<Eigen::Upper>().solve(r);
        }
        return x;
    };

    // Border B (scaled) and Y = A^-1 B; Schur complement Sc = C - B^T Y.
    std::vector<Eigen::MatrixXd> B(Ku), ra(Ku);
    for (std::size_t k = 0; k < Ku; ++k) {
        B[k] = sa[k].asDiagonal() * border_[k] * ss.asDiagonal();
        ra[k] = sa[k].cwiseProduct(rhs_arc_[k]);
    }
    const std::vector<Eigen::MatrixXd> Y = S > 0 ? solve_tridiagonal(B) : std::vector<Eigen::MatrixXd>(Ku);
    const std::vector<Eigen::MatrixXd> Ar = solve_tridiagonal(ra);
    Eigen::MatrixXd Sc = ss.asDiagonal() * shared_ * ss.asDiagonal();
    Sc.diagonal().array() += lambda;
    Eigen::VectorXd rs = ss.cwiseProduct(rhs_shared_);
    for (std::size_t k = 0; k < Ku && S > 0; ++k) {
        Sc -= B[k].transpose() * Y[k];
        rs -= B[k].transpose() * Ar[k];
    }
    Eigen::VectorXd xs = Eigen::VectorXd::Zero(S);
    Eigen::LLT<Eigen::MatrixXd> llt_s;
    if (S > 0) {
        llt_s.compute(Sc);
        if (llt_s.info() != Eigen::Success || min_eigenvalue(Sc) < kSingular) {
            std::vector<std::string> names;
            for (int i = 0; i < S; ++i) {
                names.push_back(shared_name(layout_, i));
            }
            throw_unobservable(Sc, names, "");
        }
        xs = llt_s.solve(rs);
    }

    Solution sol;
    sol.dy = Eigen::VectorXd::Zero(layout_.total());
    for (std::size_t k = 0; k < Ku; ++k) {
        Eigen::VectorXd xa = Ar[k];
        if (S > 0) {
            xa -= Y[k] * xs;
        }
        sol.dy.segment(static_cast<Eigen::Index>(Bn) * static_cast<Eigen::Index>(k), Bn) = sa[k].cwiseProduct(xa);
    }
    sol.dy.tail(S) = ss.cwiseProduct(xs);

    if (with_covariance) {
        Covariance &cov = sol.covariance;
        const Eigen::MatrixXd Sinv =
            S > 0 ? Eigen::MatrixXd(llt_s.solve(Eigen::MatrixXd::Identity(S, S))) : Eigen::MatrixXd(0, 0);
        cov.shared = ss.asDiagonal() * Sinv * ss.asDiagonal();
        // Diagonal blocks of A^-1 by the Takahashi recursion on the Cholesky factor:
        // X_kk = L_k^-T (I + G_k^T X_(k+1)(k+1) G_k) L_k^-1.
        std::vector<MatrixXd> X(Ku);
        const MatrixXd I = MatrixXd::Identity(Bn, Bn);
        for (std::size_t kk = Ku; kk-- > 0;) {
            const MatrixXd Linv = L[kk].triangularView<Eigen::Lower>().solve(I);
            MatrixXd inner = I;
            if (kk + 1 < Ku) {
                inner += G[kk].transpose() * X[kk + 1] * G[kk];
            }
            X[kk] = Linv.transpose() * inner * Linv;
        }
        cov.arc.resize(Ku);
        cov.arc_shared.resize(Ku);
        for (std::size_t k = 0; k < Ku; ++k) {
            MatrixXd Xk = X[k];
            MatrixXd Xks = MatrixXd::Zero(Bn, S);
            if (S > 0) {
                Xk += Y[k] * Sinv * Y[k].transpose();
                Xks = -Y[k] * Sinv;
            }
            cov.arc[k] = sa[k].asDiagonal() * Xk * sa[k].asDiagonal();
            cov.arc_shared[k] = sa[k].asDiagonal() * Xks * ss.asDiagonal();
        }
    }
    return sol;
}

} // namespace geotraj::adjust
