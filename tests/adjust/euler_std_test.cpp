// The roll, pitch and yaw std the trajectory reports (euler_std) against the spread of the
// Euler angles of attitudes drawn with the error covariance: right at a level attitude and at a
// steep pitch, where the Euler axes are far from the navigation axes and roll and yaw couple.
#include "service/adjust/arc_pass.hpp"
#include "service/nav/attitude.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;

// The std of roll, pitch and yaw over n attitudes C_true = exp(-[psi x]) C_bn, psi ~ N(0, P)
// (the error convention of error_dynamics.hpp: nominal minus truth).
Eigen::Vector3d monte_carlo_std(const nav::Euler &e, const Eigen::Matrix3d &P, int n, uint64_t seed) {
    const Eigen::Quaterniond q = nav::euler_to_quat(e);
    const Eigen::Matrix3d L = P.llt().matrixL();
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = sum;
    for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d psi = L * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        const Eigen::Quaterniond q_true = Eigen::Quaterniond(Eigen::AngleAxisd(-psi.norm(), psi.normalized())) * q;
        const nav::Euler t = nav::quat_to_euler(q_true);
        const Eigen::Vector3d d(std::remainder(t.roll_rad - e.roll_rad, 2 * M_PI),
                                std::remainder(t.pitch_rad - e.pitch_rad, 2 * M_PI),
                                std::remainder(t.yaw_rad - e.yaw_rad, 2 * M_PI));
        sum += d;
        sum2 += d.cwiseAbs2();
    }
    const Eigen::Vector3d mean = sum / n;
    return (sum2 / n - mean.cwiseAbs2()).cwiseSqrt();
}

TEST(EulerStd, MatchesTheSpreadOfTheEulerAnglesAtLevelAndSteepAttitudes) {
    // a correlated attitude covariance, std 1, 2, 3 mrad about N, E, D
    Eigen::Matrix3d R;
    R << 1.0, 0.3, -0.2, 0.3, 1.0, 0.4, -0.2, 0.4, 1.0;
    const Eigen::Vector3d s(1e-3, 2e-3, 3e-3);
    const Eigen::Matrix3d P = s.asDiagonal() * R * s.asDiagonal();
    constexpr int kDraws = 40000; // the std of a std estimate: 1/sqrt(2 n) = 0.35 %
    const nav::Euler attitudes[] = {{5 * kDeg, 2 * kDeg, 30 * kDeg}, {-25 * kDeg, 60 * kDeg, 250 * kDeg - 2 * M_PI}};
    for (const nav::Euler &e : attitudes) {
        const Eigen::Vector3d reported = adjust::euler_std(nav::euler_to_quat(e), P);
        const Eigen::Vector3d drawn = monte_carlo_std(e, P, kDraws, 7);
        std::printf("roll/pitch/yaw %.0f %.0f %.0f deg: euler_std %.4f %.4f %.4f mrad, drawn %.4f %.4f %.4f mrad\n",
                    e.roll_rad / kDeg, e.pitch_rad / kDeg, e.yaw_rad / kDeg, reported.x() * 1e3, reported.y() * 1e3,
                    reported.z() * 1e3, drawn.x() * 1e3, drawn.y() * 1e3, drawn.z() * 1e3);
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(reported[i], drawn[i], 0.015 * drawn[i]) << "axis " << i;
        }
    }
    // at a pitch of 60 deg the roll and yaw std are far from the N and D std they come from: the
    // test above would see an error that took psi for the Euler angles
    const Eigen::Vector3d steep = adjust::euler_std(nav::euler_to_quat(attitudes[1]), P);
    EXPECT_GT(std::abs(steep.z() - s.z()), 0.1 * s.z());
}

} // namespace
