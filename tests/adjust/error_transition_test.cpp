// The error model's discrete transition and noise (error_transition, error_dynamics.hpp) against the exact ones of
// its continuous model with the nominal held constant: Phi = exp(F T) and, for each noise group,
// Q = int_0^T exp(F s) G G^T exp(F s)^T ds, both by Van Loan's method (Van Loan 1978, "Computing integrals involving
// the matrix exponential", eq. 1.3 and 3.1). F is written here from the model's equations as error_dynamics.hpp states
// them. The smoother composes a node interval (1 s) of steps up to 0.25 s long where the nominal does not turn
// (kMaxStep_s in smoother.cpp): the composition must stay within 1e-6 of the exact transition's couplings and 2e-3 of
// each group's noise (measured: 5e-7, and 1.1e-3 for a gyro bias walk's noise in position, whose integrand is of the
// sixth order in time). A second-order transition with the noise by the trapezoid fails both, even at 0.05-s steps
// (2.5e-3 and 4.2e-3).
#include "service/adjust/error_dynamics.hpp"
#include "service/nav/attitude.hpp"
#include "tests/adjust/model_step.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <array>
#include <cstdio>

namespace {

using namespace geotraj::adjust;

// The DGPS errors' correlation time.
constexpr double kTau_s = 60.0;

// The continuous model of error_dynamics.hpp.
ErrorMatrix dynamics(const NominalStep &s) {
    ErrorMatrix F = ErrorMatrix::Zero();
    F.block<3, 3>(0, 3).setIdentity();
    F(5, 2) = 2.0 * s.gravity_mps2 / s.radius_m;
    F.block<3, 3>(3, 3) = -geotraj::nav::skew(2.0 * s.w_ie_n + s.w_en_n);
    F.block<3, 3>(3, 6) = -geotraj::nav::skew(s.f_n);
    F.block<3, 3>(3, 9) = -s.C_bn;
    F.block<3, 3>(3, 15) = -s.C_bn * s.f_b.asDiagonal();
    F.block<3, 3>(6, 6) = -geotraj::nav::skew(s.w_ie_n + s.w_en_n);
    F.block<3, 3>(6, 12) = -s.C_bn;
    F.block<3, 3>(6, 18) = -s.C_bn * s.w_ib_b.asDiagonal();
    F.block<3, 3>(kDgpsErrorStates, kDgpsErrorStates).diagonal().setConstant(-1.0 / kTau_s);
    return F;
}

// G G^T of each group per unit density: the white noise enters the velocity and the attitude, the walks the biases
// and the DGPS errors (horizontal, vertical).
std::array<ErrorMatrix, kNoiseGroups> noise_inputs() {
    std::array<ErrorMatrix, kNoiseGroups> W;
    for (ErrorMatrix &m : W) {
        m.setZero();
    }
    constexpr std::array<int, 4> first = {3, 6, 9, 12};
    for (std::size_t g = 0; g < first.size(); ++g) {
        W[g].block<3, 3>(first[g], first[g]).setIdentity();
    }
    W[kDgpsHorizontalWalk](kDgpsErrorStates, kDgpsErrorStates) = 1.0;
    W[kDgpsHorizontalWalk](kDgpsErrorStates + 1, kDgpsErrorStates + 1) = 1.0;
    W[kDgpsVerticalWalk](kDgpsErrorStates + 2, kDgpsErrorStates + 2) = 1.0;
    return W;
}

// A group's noise of the discrete model as a full matrix.
ErrorMatrix group_noise(const IntervalNoise &Q, int g) {
    ErrorMatrix out = ErrorMatrix::Zero();
    if (g < kDgpsHorizontalWalk) {
        out.topLeftCorner<kDrivenStates, kDrivenStates>() = Q.imu[static_cast<std::size_t>(g)];
    } else {
        out.bottomRightCorner<3, 3>() = Q.dgps[static_cast<std::size_t>(g - kDgpsHorizontalWalk)];
    }
    return out;
}

struct Discrete {
    ErrorMatrix Phi = ErrorMatrix::Identity();
    std::array<ErrorMatrix, kNoiseGroups> Q;
};

// Van Loan: exp([-F W; 0 F^T] T) = [. E12; 0 E22] gives Phi = E22^T and Q = Phi E12.
using Augmented = Eigen::Matrix<double, 2 * kErrorStates, 2 * kErrorStates>;
Discrete exact(const ErrorMatrix &F, double T) {
    Discrete d;
    const std::array<ErrorMatrix, kNoiseGroups> W = noise_inputs();
    for (int g = 0; g < kNoiseGroups; ++g) {
        Augmented A = Augmented::Zero();
        A.topLeftCorner<kErrorStates, kErrorStates>() = -F * T;
        A.topRightCorner<kErrorStates, kErrorStates>() = W[static_cast<std::size_t>(g)] * T;
        A.bottomRightCorner<kErrorStates, kErrorStates>() = F.transpose() * T;
        const Augmented E = A.exp();
        d.Phi = E.bottomRightCorner<kErrorStates, kErrorStates>().transpose();
        d.Q[static_cast<std::size_t>(g)] = d.Phi * E.topRightCorner<kErrorStates, kErrorStates>();
    }
    return d;
}

// n steps of error_transition composed: Phi <- Phi_s Phi, Q <- Phi_s Q Phi_s^T + Q_s.
Discrete composed(double T, int n) {
    const ErrorTransition t = error_transition(test::banked_climbing_step(T / n), kTau_s);
    Discrete d;
    for (ErrorMatrix &q : d.Q) {
        q.setZero();
    }
    for (int i = 0; i < n; ++i) {
        d.Phi = t.Phi * d.Phi;
        for (int g = 0; g < kNoiseGroups; ++g) {
            ErrorMatrix &q = d.Q[static_cast<std::size_t>(g)];
            q = t.Phi * q * t.Phi.transpose() + group_noise(t.Q, g);
        }
    }
    return d;
}

// The largest error of a block relative to the largest element of the exact block.
double relative_error(const Eigen::MatrixXd &got, const Eigen::MatrixXd &want) {
    return (got - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
}

TEST(ErrorTransition, StepsOfANodeIntervalComposeToTheExactModel) {
    const double T = 1.0;
    const Discrete want = exact(dynamics(test::banked_climbing_step(T)), T);
    ASSERT_TRUE(want.Phi.allFinite());
    const ErrorMatrix I = ErrorMatrix::Identity();
    for (const int steps : {4, 20}) { // 0.25-s steps (kMaxStep_s), and 0.05-s ones
        const Discrete got = composed(T, steps);
        SCOPED_TRACE(steps);
        // the transition: the navigation rows' couplings (Phi - I) on their largest, and a gyro bias into position
        // on its own (third order in T, the term a truncation cuts first)
        const double couplings =
            relative_error(got.Phi.topRows<kSensorErrorStates>() - I.topRows<kSensorErrorStates>(),
                           want.Phi.topRows<kSensorErrorStates>() - I.topRows<kSensorErrorStates>());
        const double gyro_to_position = relative_error(got.Phi.block<3, 3>(0, 12), want.Phi.block<3, 3>(0, 12));
        const double decay = relative_error(got.Phi.bottomRightCorner<3, 3>(), want.Phi.bottomRightCorner<3, 3>());
        std::printf("%2d steps: couplings %.2g, gyro bias to position %.2g, DGPS decay %.2g\n", steps, couplings,
                    gyro_to_position, decay);
        EXPECT_LT(couplings, 1e-6);
        EXPECT_LT(gyro_to_position, 1e-6);
        EXPECT_LT(decay, 1e-12);
        for (int g = 0; g < kNoiseGroups; ++g) {
            SCOPED_TRACE(g);
            const ErrorMatrix &q = want.Q[static_cast<std::size_t>(g)];
            const ErrorMatrix &p = got.Q[static_cast<std::size_t>(g)];
            ASSERT_TRUE(q.allFinite());
            const double scale = q.cwiseAbs().maxCoeff();
            ASSERT_GT(scale, 0.0);
            // each block of the noise the group puts in position, velocity and attitude, the biases and the DGPS
            // errors on its own scale (a bias walk's noise in position is ~T^4 of its own); the blocks the group does
            // not reach (zero but for the exponential's rounding) zero in the steps too
            double worst = 0.0;
            for (int r = 0; r < kErrorStates; r += 3) {
                for (int c = 0; c < kErrorStates; c += 3) {
                    if (q.block<3, 3>(r, c).cwiseAbs().maxCoeff() > 1e-12 * scale) {
                        worst = std::max(worst, relative_error(p.block<3, 3>(r, c), q.block<3, 3>(r, c)));
                    } else {
                        const double stray = p.block<3, 3>(r, c).cwiseAbs().maxCoeff();
                        EXPECT_LE(stray, 1e-12 * scale) << "block " << r << "," << c << " the group does not reach";
                    }
                }
            }
            std::printf("  group %d: noise within %.2g\n", g, worst);
            EXPECT_LT(worst, 2e-3);
        }
    }
}

} // namespace
