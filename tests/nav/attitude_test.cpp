// Attitude conversions against closed forms and each other, to 1e-12 rad.
#include "service/nav/attitude.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using geotraj::nav::Euler;
constexpr double kDeg = std::numbers::pi / 180.0;

// Angle of the rotation between two quaternions, rad.
double angle_between(const Eigen::Quaterniond &a, const Eigen::Quaterniond &b) { return a.angularDistance(b); }

TEST(Attitude, ElementaryRotationsAreClosedForms) {
    // yaw 90 deg: body x (forward) points east
    const Eigen::Matrix3d C = geotraj::nav::euler_to_dcm({0.0, 0.0, 90.0 * kDeg});
    const Eigen::Vector3d fwd = C * Eigen::Vector3d::UnitX();
    EXPECT_NEAR((fwd - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
    // pitch 30 deg: forward goes up (negative down)
    const Eigen::Vector3d up = geotraj::nav::euler_to_dcm({0.0, 30.0 * kDeg, 0.0}) * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(up.z(), -0.5, 1e-15);
    // roll 30 deg right wing down: body y (right) gets a positive down component
    const Eigen::Vector3d right = geotraj::nav::euler_to_dcm({30.0 * kDeg, 0.0, 0.0}) * Eigen::Vector3d::UnitY();
    EXPECT_NEAR(right.z(), 0.5, 1e-15);
}

TEST(Attitude, EulerDcmQuaternionRoundTrips) {
    double worst = 0.0;
    for (double roll : {-179.9, -90.0, -20.0, 0.0, 15.0, 90.0, 179.99}) {
        for (double pitch : {-89.9, -60.0, -1.0, 0.0, 2.0, 45.0, 89.9}) {
            for (double yaw : {-179.999, -90.0, 0.0, 33.3, 179.999, 180.0}) {
                const Euler e{roll * kDeg, pitch * kDeg, yaw * kDeg};
                const Euler via_dcm = geotraj::nav::dcm_to_euler(geotraj::nav::euler_to_dcm(e));
                const Euler via_quat = geotraj::nav::quat_to_euler(geotraj::nav::euler_to_quat(e));
                for (const Euler &r : {via_dcm, via_quat}) {
                    const double d = std::max({std::abs(geotraj::nav::wrap_pi(r.roll_rad - e.roll_rad)),
                                               std::abs(r.pitch_rad - e.pitch_rad),
                                               std::abs(geotraj::nav::wrap_pi(r.yaw_rad - e.yaw_rad))});
                    worst = std::max(worst, d);
                    EXPECT_LT(d, 1e-12) << roll << " " << pitch << " " << yaw;
                }
                // quaternion and DCM describe the same rotation
                const Eigen::Quaterniond q(geotraj::nav::euler_to_dcm(e));
                EXPECT_LT(angle_between(q, geotraj::nav::euler_to_quat(e)), 1e-12);
            }
        }
    }
    std::printf("Euler round trip: worst %.3g rad\n", worst);
}

TEST(Attitude, YawWrapsIntoHalfOpenInterval) {
    EXPECT_NEAR(geotraj::nav::wrap_pi(3.0 * std::numbers::pi), std::numbers::pi, 1e-15);
    EXPECT_NEAR(geotraj::nav::wrap_pi(-std::numbers::pi), std::numbers::pi, 1e-15);
    EXPECT_NEAR(geotraj::nav::wrap_pi(-190.0 * kDeg), 170.0 * kDeg, 1e-14);
    const Euler e = geotraj::nav::dcm_to_euler(geotraj::nav::euler_to_dcm({0.0, 0.0, 190.0 * kDeg}));
    EXPECT_NEAR(e.yaw_rad, -170.0 * kDeg, 1e-13);
}

TEST(Attitude, RotationVectorRoundTrips) {
    for (double angle : {0.0, 1e-12, 1e-7, 9.9e-4, 1.1e-3, 0.01, 0.5, 2.0, 3.14159}) {
        const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.81).normalized();
        const Eigen::Vector3d phi = angle * axis;
        const Eigen::Quaterniond q = geotraj::nav::rotvec_to_quat(phi);
        EXPECT_NEAR(q.norm(), 1.0, 1e-15);
        // against Eigen's AngleAxis, an independent closed form
        EXPECT_LT(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis))), 1e-12) << angle;
        EXPECT_LT((geotraj::nav::quat_to_rotvec(q) - phi).norm(), 1e-12) << angle;
    }
}

TEST(Attitude, SkewIsCrossProduct) {
    const Eigen::Vector3d a(1.0, -2.0, 3.5), b(-0.3, 0.2, 7.0);
    EXPECT_LT((geotraj::nav::skew(a) * b - a.cross(b)).norm(), 1e-15);
}

} // namespace
