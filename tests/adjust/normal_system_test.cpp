// The sparse solver of the normal equations against a dense solve of the same system, and
// its report of unknowns that are not observable.
#include "service/adjust/adjust_error.hpp"
#include "service/adjust/normal_system.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

namespace {

using namespace geotraj::adjust;

// A random symmetric positive definite system with the arcs' structure, filled into both
// the NormalSystem and a dense matrix.
struct Filled {
    NormalSystem sys;
    Eigen::MatrixXd N;
    Eigen::VectorXd n;
};

// With arc_biases the arc blocks hold 15 unknowns (9 initial values, then the arc's 6 biases,
// tied between neighbouring arcs) and `sensor_errors` counts the biases too.
Filled random_system(int arcs, int sensor_errors, unsigned seed, bool arc_biases = false) {
    UnknownLayout layout;
    layout.arcs = arcs;
    layout.sensor_errors = sensor_errors;
    layout.arc_biases = arc_biases;
    const int B = layout.arc_block(), S = layout.shared();
    Filled f{NormalSystem(layout), Eigen::MatrixXd::Zero(layout.total(), layout.total()),
             Eigen::VectorXd::Zero(layout.total())};
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    // observations touching one arc and the shared unknowns, and continuity between arcs
    auto add = [&](const Eigen::MatrixXd &A, const std::vector<int> &cols, double l) {
        Eigen::VectorXd a = Eigen::VectorXd::Zero(layout.total());
        for (std::size_t i = 0; i < cols.size(); ++i) {
            a[cols[i]] = A(0, static_cast<Eigen::Index>(i));
        }
        f.N += a * a.transpose();
        f.n += a * l;
    };
    for (int k = 0; k < arcs; ++k) {
        for (int obs = 0; obs < 40; ++obs) {
            std::vector<int> cols;
            for (int i = 0; i < B; ++i) {
                cols.push_back(B * k + i);
            }
            for (int s = 0; s < S; ++s) {
                cols.push_back(B * arcs + s);
            }
            Eigen::MatrixXd A(1, cols.size());
            for (Eigen::Index i = 0; i < A.cols(); ++i) {
                A(0, i) = g(rng) * (i < 9 ? 1.0 : 1e-3);
            }
            add(A, cols, g(rng));
        }
        if (k + 1 < arcs) {
            for (int obs = 0; obs < B; ++obs) {
                std::vector<int> cols;
                for (int i = 0; i < 2 * B; ++i) {
                    cols.push_back(B * k + i);
                }
                Eigen::MatrixXd A(1, 2 * B);
                for (int i = 0; i < 2 * B; ++i) {
                    A(0, i) = g(rng);
                }
                add(A, cols, g(rng));
            }
        }
    }
    // copy the blocks
    for (int k = 0; k < arcs; ++k) {
        f.sys.diag(k) = f.N.block(B * k, B * k, B, B);
        if (k + 1 < arcs) {
            f.sys.lower(k) = f.N.block(B * (k + 1), B * k, B, B);
        }
        f.sys.border(k) = f.N.block(B * k, B * arcs, B, S);
        f.sys.rhs_arc(k) = f.n.segment(B * k, B);
    }
    f.sys.shared() = f.N.bottomRightCorner(S, S);
    f.sys.rhs_shared() = f.n.tail(S);
    return f;
}

TEST(NormalSystem, MatchesDenseSolveAndInverse) {
    const Filled f = random_system(7, 5, 3);
    const auto sol = f.sys.solve(0.0, true);
    const Eigen::VectorXd dense = f.N.ldlt().solve(f.n);
    EXPECT_LT((sol.dy - dense).norm() / dense.norm(), 1e-10);
    const Eigen::MatrixXd inv = f.N.inverse();
    const int A = 9 * 7;
    EXPECT_LT((sol.covariance.shared - inv.bottomRightCorner(5, 5)).norm() / inv.norm(), 1e-10);
    for (int k = 0; k < 7; ++k) {
        EXPECT_LT((sol.covariance.arc[static_cast<std::size_t>(k)] - inv.block<9, 9>(9 * k, 9 * k)).norm() / inv.norm(),
                  1e-10);
        EXPECT_LT((sol.covariance.arc_shared[static_cast<std::size_t>(k)] - inv.block(9 * k, A, 9, 5)).norm() /
                      inv.norm(),
                  1e-10);
    }
}

// The Levenberg-Marquardt solve is that of N + lambda diag(N), step and covariance; the
// covariance the convergence test and the output use is the undamped one (lambda 0), which the
// damping shrinks: |dx| / sigma with the damped sigma would read too large a step as small.
TEST(NormalSystem, DampedSolveAndCovarianceAreThoseOfTheDampedMatrix) {
    const Filled f = random_system(4, 3, 5);
    const double lambda = 0.5;
    Eigen::MatrixXd D = f.N;
    D.diagonal() *= 1.0 + lambda;
    const auto damped = f.sys.solve(lambda, true);
    const Eigen::VectorXd dense = D.ldlt().solve(f.n);
    EXPECT_LT((damped.dy - dense).norm() / dense.norm(), 1e-10);
    const Eigen::MatrixXd inv_damped = D.inverse(), inv = f.N.inverse();
    EXPECT_LT((damped.covariance.shared - inv_damped.bottomRightCorner(3, 3)).norm() / inv_damped.norm(), 1e-10);
    const auto undamped = f.sys.solve(0.0, true);
    for (int k = 0; k < 4; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        EXPECT_LT((damped.covariance.arc[ku] - inv_damped.block<9, 9>(9 * k, 9 * k)).norm() / inv_damped.norm(), 1e-10);
        EXPECT_LT((undamped.covariance.arc[ku] - inv.block<9, 9>(9 * k, 9 * k)).norm() / inv.norm(), 1e-10);
        // the damped variances are smaller, by about 1 / (1 + lambda) where an unknown is well determined
        for (int i = 0; i < 9; ++i) {
            EXPECT_LT(damped.covariance.arc[ku](i, i), undamped.covariance.arc[ku](i, i));
        }
    }
    EXPECT_LT(damped.dy.norm(), undamped.dy.norm());
}

// Per-arc biases: 15 unknowns an arc, the scale factors shared.
TEST(NormalSystem, PerArcBiasesMatchDenseSolveAndInverse) {
    const Filled f = random_system(6, 12, 11, true);
    const int B = 15, S = 6;
    const auto sol = f.sys.solve(0.0, true);
    const Eigen::VectorXd dense = f.N.ldlt().solve(f.n);
    EXPECT_LT((sol.dy - dense).norm() / dense.norm(), 1e-10);
    const Eigen::MatrixXd inv = f.N.inverse();
    EXPECT_LT((sol.covariance.shared - inv.bottomRightCorner(S, S)).norm() / inv.norm(), 1e-10);
    for (int k = 0; k < 6; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        EXPECT_LT((sol.covariance.arc[ku] - inv.block(B * k, B * k, B, B)).norm() / inv.norm(), 1e-10);
        EXPECT_LT((sol.covariance.arc_shared[ku] - inv.block(B * k, B * 6, B, S)).norm() / inv.norm(), 1e-10);
    }
}

TEST(NormalSystem, NamesUnobservableSharedUnknowns) {
    Filled f = random_system(3, 3, 7);
    // make shared unknowns 0 and 2 indistinguishable: identical columns in every block
    for (int k = 0; k < 3; ++k) {
        f.sys.border(k).col(2) = f.sys.border(k).col(0);
    }
    auto &S = f.sys.shared();
    S.col(2) = S.col(0);
    S.row(2) = S.row(0);
    try {
        (void)f.sys.solve(0.0, false);
        FAIL() << "a singular system was solved";
    } catch (const AdjustError &e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("not observable"), std::string::npos) << msg;
        EXPECT_NE(msg.find("accel_bias_x"), std::string::npos) << msg;
        EXPECT_NE(msg.find("accel_bias_z"), std::string::npos) << msg;
    }
}

TEST(NormalSystem, NamesAnArcUnknownWithoutObservation) {
    Filled f = random_system(2, 1, 9);
    f.sys.diag(1).row(8).setZero();
    f.sys.diag(1).col(8).setZero();
    f.sys.lower(0).row(8).setZero();
    f.sys.border(1).row(8).setZero();
    try {
        (void)f.sys.solve(0.0, false);
        FAIL() << "a singular system was solved";
    } catch (const AdjustError &e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("arc 1"), std::string::npos) << msg;
        EXPECT_NE(msg.find("heading"), std::string::npos) << msg;
    }
}

} // namespace
