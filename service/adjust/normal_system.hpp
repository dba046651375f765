// The normal equations of the paper's eq. (12), N dy = n with N = A^T P A, n = A^T P l,
// in the structure the arcs give them: block tridiagonal in the arcs' B x B blocks (DGPS
// observations on the diagonal, continuity between neighbours) plus a dense border of the
// shared unknowns (sensor errors, lever arm). Solved by block Cholesky of the tridiagonal
// part and the Schur complement on the border, never forming a dense matrix of the mission:
// O(K B^3 + K B^2 S + S^3) for K arcs of B unknowns (9, or 15 with per-arc biases) and S
// shared unknowns.
#pragma once

#include "service/adjust/unknowns.hpp"

#include <Eigen/Core>

#include <vector>

namespace geotraj::adjust {

class NormalSystem {
public:
    explicit NormalSystem(const UnknownLayout &layout);

    Eigen::MatrixXd &diag(int k) { return diag_[static_cast<std::size_t>(k)]; }
    Eigen::MatrixXd &lower(int k) { return lower_[static_cast<std::size_t>(k)]; }   // block (k+1, k)
    Eigen::MatrixXd &border(int k) { return border_[static_cast<std::size_t>(k)]; } // (k, shared)
    Eigen::MatrixXd &shared() { return shared_; }
    Eigen::VectorXd &rhs_arc(int k) { return rhs_arc_[static_cast<std::size_t>(k)]; }
    Eigen::VectorXd &rhs_shared() { return rhs_shared_; }

    const UnknownLayout &layout() const { return layout_; }

    // Joint covariance blocks of N^-1 that the trajectory and the statistics need.
    struct Covariance {
        std::vector<Eigen::MatrixXd> arc;        // Sigma_kk, B x B
        std::vector<Eigen::MatrixXd> arc_shared; // Sigma_ks, B x S
        Eigen::MatrixXd shared;                  // Sigma_ss
        // [[Sigma_kk, Sigma_ks], [Sigma_sk, Sigma_ss]]
        Eigen::MatrixXd joint(int k) const;
        // The standard deviation of unknown i (global index).
        double std(const UnknownLayout &layout, int i) const;
    };

    struct Solution {
        Eigen::VectorXd dy;    // corrections, global layout
        Covariance covariance; // of the system solved (damped when lambda > 0), when requested
    };

    // Solves (N + lambda diag(N)) dy = n (Levenberg-Marquardt damping for lambda > 0) and,
    // if with_covariance, the covariance blocks of N^-1. Throws AdjustError naming the
    // unknowns that are not observable when N is singular or nearly so.
    Solution solve(double lambda, bool with_covariance) const;

private:
    UnknownLayout layout_;
    std::vector<Eigen::MatrixXd> diag_;
    std::vector<Eigen::MatrixXd> lower_;
    std::vector<Eigen::MatrixXd> border_;
    Eigen::MatrixXd shared_;
    std::vector<Eigen::VectorXd> rhs_arc_;
    Eigen::VectorXd rhs_shared_;
};

} // namespace geotraj::adjust
