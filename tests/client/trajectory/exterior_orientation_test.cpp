// omega/phi/kappa and the sensor position: the convention on cases worked by hand, and the
// image axes in ENU built directly from the simulator's truth attitude.
#include "client/trajectory/exterior_orientation.hpp"

#include "service/nav/earth.hpp"
#include "service/sim/flight_plan.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace geotraj::client {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The elementary rotations written out (not through Eigen or opk_to_matrix).
Eigen::Matrix3d rx(double a) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return m;
}
Eigen::Matrix3d ry(double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return m;
}
Eigen::Matrix3d rz(double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
}

Eigen::Vector3d enu_of_ned(const Eigen::Vector3d &v) { return {v.y(), v.x(), -v.z()}; }

const nav::Geodetic kPos{48.78 * kDeg, 9.18 * kDeg, 1500.0};

TEST(ExteriorOrientation, LevelFlightWithoutBoresight) {
    // Towards north: image x (forward) = north, image y (left) = west, z = up: R = Rz(90 deg).
    ExteriorOrientation eo = exterior_orientation(kPos, nav::euler_to_quat({0, 0, 0}), {});
    EXPECT_NEAR(eo.opk.omega_rad, 0.0, 1e-12);
    EXPECT_NEAR(eo.opk.phi_rad, 0.0, 1e-12);
    EXPECT_NEAR(eo.opk.kappa_rad, 90.0 * kDeg, 1e-12);
    // Towards east: kappa 0; towards west: 180.
    eo = exterior_orientation(kPos, nav::euler_to_quat({0, 0, 90.0 * kDeg}), {});
    EXPECT_NEAR(eo.opk.kappa_rad, 0.0, 1e-12);
    eo = exterior_orientation(kPos, nav::euler_to_quat({0, 0, -90.0 * kDeg}), {});
    EXPECT_NEAR(std::abs(eo.opk.kappa_rad), 180.0 * kDeg, 1e-12);
    // No lever arm: the IMU position (through ECEF and back).
    EXPECT_NEAR(eo.pos.lat_rad, kPos.lat_rad, 1e-12);
    EXPECT_NEAR(eo.pos.lon_rad, kPos.lon_rad, 1e-12);
    EXPECT_NEAR(eo.pos.h_m, kPos.h_m, 1e-6);
}

TEST(ExteriorOrientation, PitchAndRollOfAnEastboundAircraft) {
    // Heading east, image x = east, y = north, z = up: R = I. Nose up by 5 deg tilts image x
    // up: x_i = (cos 5, 0, sin 5) in ENU = R_y(-5 deg) e_x, so phi = -5 deg. Right wing down by
    // 3 deg: image y (left) rises, y_i = (0, cos 3, sin 3) = R_x(3 deg) e_y, so omega = 3 deg.
    ExteriorOrientation eo = exterior_orientation(kPos, nav::euler_to_quat({0, 5.0 * kDeg, 90.0 * kDeg}), {});
    EXPECT_NEAR(eo.opk.phi_rad, -5.0 * kDeg, 1e-12);
    EXPECT_NEAR(eo.opk.omega_rad, 0.0, 1e-12);
    EXPECT_NEAR(eo.opk.kappa_rad, 0.0, 1e-12);
    eo = exterior_orientation(kPos, nav::euler_to_quat({3.0 * kDeg, 0, 90.0 * kDeg}), {});
    EXPECT_NEAR(eo.opk.omega_rad, 3.0 * kDeg, 1e-12);
    EXPECT_NEAR(eo.opk.phi_rad, 0.0, 1e-12);
    EXPECT_NEAR(eo.opk.kappa_rad, 0.0, 1e-12);
}

TEST(ExteriorOrientation, MatrixAndAnglesRoundTrip) {
    for (const OmegaPhiKappa o :
         {OmegaPhiKappa{0.1, -0.2, 2.9}, OmegaPhiKappa{-0.05, 0.03, -1.2}, OmegaPhiKappa{0.7, 1.2, -3.0}}) {
        const Eigen::Matrix3d R = opk_to_matrix(o);
        EXPECT_LT((R - rx(o.omega_rad) * ry(o.phi_rad) * rz(o.kappa_rad)).norm(), 1e-14);
        const OmegaPhiKappa back = matrix_to_opk(R);
        EXPECT_NEAR(back.omega_rad, o.omega_rad, 1e-12);
        EXPECT_NEAR(back.phi_rad, o.phi_rad, 1e-12);
        EXPECT_NEAR(back.kappa_rad, o.kappa_rad, 1e-12);
    }
}

TEST(ExteriorOrientation, AgainstImageAxesBuiltFromTruth) {
    // Along a simulated flight with turns: the image axes in ENU from the truth attitude, the
    // boresight and the image-frame definition, then compared with the columns of
    // Rx(omega) Ry(phi) Rz(kappa) from the function's angles; the position by ECEF.
    sim::FlightPlan plan;
    plan.lines = 2;
    plan.line_length_m = 2000.0;
    const sim::ReferenceTrajectory traj(plan);
    SensorMount mount;
    mount.lever_arm_b_m = {0.35, -0.20, 1.10};
    mount.boresight = {0.8 * kDeg, -0.5 * kDeg, 1.5 * kDeg};
    const Eigen::Matrix3d C_sb = rz(1.5 * kDeg) * ry(-0.5 * kDeg) * rx(0.8 * kDeg);
    for (double t = 0.0; t < traj.end_s(); t += 3.7) {
        const sim::TrueState s = traj.at(t);
        const ExteriorOrientation eo = exterior_orientation(s.pos, s.q_bn, mount);
        // position: x_e = x_e(imu) + C_n^e C_b^n l
        const Eigen::Vector3d x_e =
            nav::geodetic_to_ecef(s.pos) + nav::C_ne(s.pos.lat_rad, s.pos.lon_rad) * s.C_bn * mount.lever_arm_b_m;
        EXPECT_LT((nav::geodetic_to_ecef(eo.pos) - x_e).norm(), 1e-6) << "t = " << t;
        // image axes: x_i = x_s, y_i = -y_s, z_i = -z_s; the sensor axes in NED are the columns of
        // C_b^n C_s^b (the local frames at IMU and sensor differ by < 1e-6 rad here).
        const Eigen::Matrix3d C_sn = s.C_bn * C_sb;
        const Eigen::Matrix3d R = rx(eo.opk.omega_rad) * ry(eo.opk.phi_rad) * rz(eo.opk.kappa_rad);
        EXPECT_LT((R.col(0) - enu_of_ned(C_sn.col(0))).norm(), 1e-6) << "t = " << t;
        EXPECT_LT((R.col(1) - enu_of_ned(-C_sn.col(1))).norm(), 1e-6) << "t = " << t;
        EXPECT_LT((R.col(2) - enu_of_ned(-C_sn.col(2))).norm(), 1e-6) << "t = " << t;
        // roll, pitch, yaw of the sensor frame
        const Eigen::Matrix3d C_rpy = rz(eo.rpy.yaw_rad) * ry(eo.rpy.pitch_rad) * rx(eo.rpy.roll_rad);
        EXPECT_LT((C_rpy - C_sn).norm(), 1e-6) << "t = " << t;
    }
}

// The propagated std of omega, phi, kappa against a Monte Carlo run of the same rotation chain
// (20000 draws of roll, pitch, yaw errors): sampling error of a std about 0.5 %.
TEST(ExteriorOrientation, OpkStdMatchesMonteCarlo) {
    const nav::Euler rpy{20.0 * kDeg, -5.0 * kDeg, 130.0 * kDeg};
    const Eigen::Quaterniond q_bn(nav::euler_to_dcm(rpy));
    const Eigen::Vector3d std_rpy(0.01 * kDeg, 0.02 * kDeg, 0.05 * kDeg);
    SensorMount mount;
    mount.boresight = {1.5 * kDeg, -2.0 * kDeg, 90.0 * kDeg};
    for (const double gamma : {0.0, 1.2 * kDeg}) {
        const Eigen::Vector3d propagated = opk_std_rad(q_bn, std_rpy, mount, gamma);
        std::mt19937_64 rng(7);
        std::normal_distribution<double> unit(0.0, 1.0);
        const nav::Geodetic pos{48.0 * kDeg, 9.0 * kDeg, 500.0};
        const OmegaPhiKappa o0 = grid_opk(exterior_orientation(pos, q_bn, mount), gamma);
        Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
        constexpr int kDraws = 20000;
        for (int i = 0; i < kDraws; ++i) {
            const nav::Euler d{rpy.roll_rad + std_rpy.x() * unit(rng), rpy.pitch_rad + std_rpy.y() * unit(rng),
                               rpy.yaw_rad + std_rpy.z() * unit(rng)};
            const OmegaPhiKappa o =
                grid_opk(exterior_orientation(pos, Eigen::Quaterniond(nav::euler_to_dcm(d)), mount), gamma);
            const Eigen::Vector3d diff(nav::wrap_pi(o.omega_rad - o0.omega_rad), o.phi_rad - o0.phi_rad,
                                       nav::wrap_pi(o.kappa_rad - o0.kappa_rad));
            sum_sq += diff.cwiseAbs2();
        }
        const Eigen::Vector3d sampled = (sum_sq / kDraws).cwiseSqrt();
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(propagated[k], sampled[k], 0.02 * sampled[k]) << "angle " << k << " gamma " << gamma;
        }
        std::printf("opk std (deg) propagated %.5f %.5f %.5f, Monte Carlo %.5f %.5f %.5f\n", propagated.x() / kDeg,
                    propagated.y() / kDeg, propagated.z() / kDeg, sampled.x() / kDeg, sampled.y() / kDeg,
                    sampled.z() / kDeg);
    }
}

// Grid kappa of a level sensor: 90 deg - (heading - convergence), its x axis's grid azimuth.
TEST(ExteriorOrientation, GridKappaOfALevelSensorIsItsGridAzimuth) {
    const nav::Geodetic pos{48.0 * kDeg, 9.0 * kDeg, 500.0};
    for (const double yaw_deg : {0.0, 37.0, 179.0, -120.0}) {
        const Eigen::Quaterniond q_bn(nav::euler_to_dcm(nav::Euler{0.0, 0.0, yaw_deg * kDeg}));
        const ExteriorOrientation eo = exterior_orientation(pos, q_bn, SensorMount{});
        for (const double gamma_deg : {-2.5, 0.7}) {
            const OmegaPhiKappa o = grid_opk(eo, gamma_deg * kDeg);
            EXPECT_NEAR(o.omega_rad, 0.0, 1e-12);
            EXPECT_NEAR(o.phi_rad, 0.0, 1e-12);
            EXPECT_NEAR(std::remainder(o.kappa_rad / kDeg - (90.0 - (yaw_deg - gamma_deg)), 360.0), 0.0, 1e-9);
        }
    }
}

} // namespace
} // namespace geotraj::client
