// The IMU mounting settings: the axis map and the Euler angles give known rotations, bad maps
// are refused naming the setting, and a flight whose IMU is turned in its box gives the body
// frame solution once the mounting is set.
#include "service/adjust/adjustment.hpp"
#include "service/adjust/imu_mounting.hpp"
#include "tests/support/processed_mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;

adjust::ImuMounting mounting_of(const std::string &axes, const std::string &euler_deg) {
    adjust::AdjustConfig c;
    if (!axes.empty()) {
        adjust::apply_setting(c, "imu_axes", axes);
    }
    if (!euler_deg.empty()) {
        adjust::apply_setting(c, "imu_mounting_deg", euler_deg);
    }
    return c.imu_mounting;
}

std::string error_of(const std::string &key, const std::string &value) {
    adjust::AdjustConfig c;
    try {
        adjust::apply_setting(c, key, value);
    } catch (const std::invalid_argument &e) {
        return e.what();
    }
    return "";
}

// The real walk's box (../shared/data/real/rtk-walk-0827): forward = -y, right = -x, down = -z
// of the sensor, which its author wrote as Groves's Euler_to_CTM(roll 180, pitch 0, yaw -90).
TEST(ImuMounting, AxisMapAndEulerAnglesOfTheWalkAgree) {
    Eigen::Matrix3d expected;
    expected << 0, -1, 0, //
        -1, 0, 0,         //
        0, 0, -1;
    const Eigen::Matrix3d by_axes = adjust::sensor_to_body(mounting_of("-y,-x,-z", ""));
    const Eigen::Matrix3d by_euler = adjust::sensor_to_body(mounting_of("", "180,0,-90"));
    EXPECT_EQ(by_axes, expected);
    EXPECT_LT((by_euler - expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(adjust::format_imu_axes(mounting_of("-y,-x,-z", "").axes_sb), "-y,-x,-z");
    EXPECT_TRUE(adjust::is_identity(mounting_of("x,y,z", "0,0,0")));
    EXPECT_TRUE(adjust::is_identity(mounting_of("+x, +y, +z", "")));
}

// Each angle alone, against the rotation written out from its definition: the body axes are
// the sensor axes turned by the angle (so a vector fixed in the box turns the other way).
TEST(ImuMounting, EachEulerAngleTurnsTheSensorAxesIntoTheBodyAxes) {
    const double a = 10.0 * kDeg, c = std::cos(a), s = std::sin(a);
    // yaw 10: body forward is the sensor x turned 10 deg right, so the sensor x lies 10 deg left
    const Eigen::Matrix3d C_yaw = adjust::sensor_to_body(mounting_of("", "0,0,10"));
    EXPECT_LT((C_yaw * Eigen::Vector3d::UnitX() - Eigen::Vector3d(c, -s, 0)).norm(), 1e-15);
    // pitch 10: body forward is the sensor x raised by 10 deg, so the sensor x points 10 deg down
    const Eigen::Matrix3d C_pitch = adjust::sensor_to_body(mounting_of("", "0,10,0"));
    EXPECT_LT((C_pitch * Eigen::Vector3d::UnitX() - Eigen::Vector3d(c, 0, s)).norm(), 1e-15);
    // roll 10: body right is the sensor y turned 10 deg down, so the sensor y points 10 deg up
    const Eigen::Matrix3d C_roll = adjust::sensor_to_body(mounting_of("", "10,0,0"));
    EXPECT_LT((C_roll * Eigen::Vector3d::UnitY() - Eigen::Vector3d(0, c, -s)).norm(), 1e-15);
    // the sequence: yaw, then pitch, then roll (C = R_roll R_pitch R_yaw as coordinate changes)
    const Eigen::Matrix3d C_all = adjust::sensor_to_body(mounting_of("", "10,10,10"));
    EXPECT_LT((C_all - C_roll * C_pitch * C_yaw).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((C_all * C_all.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
}

// Both settings: the axis map first, then the angles from the mapped frame into the body.
TEST(ImuMounting, AxisMapThenAnglesCompose) {
    const Eigen::Matrix3d C = adjust::sensor_to_body(mounting_of("-y,-x,-z", "1.5,-2,3"));
    const Eigen::Matrix3d C_axes = adjust::sensor_to_body(mounting_of("-y,-x,-z", ""));
    const Eigen::Matrix3d C_euler = adjust::sensor_to_body(mounting_of("", "1.5,-2,3"));
    EXPECT_LT((C - C_euler * C_axes).cwiseAbs().maxCoeff(), 1e-15);
    // applied to samples: increments turned, times and intervals untouched
    std::vector<nav::ImuSample> imu(1);
    imu[0].utime = 7;
    imu[0].dt_s = 0.01;
    imu[0].dtheta_b = {1e-3, 2e-3, 3e-3};
    imu[0].dvel_b = {0.01, -0.02, -0.098};
    const nav::ImuSample before = imu[0];
    adjust::mount_imu(imu, mounting_of("-y,-x,-z", "1.5,-2,3"));
    EXPECT_EQ(imu[0].utime, 7);
    EXPECT_EQ(imu[0].dt_s, 0.01);
    EXPECT_LT((imu[0].dtheta_b - C * before.dtheta_b).norm(), 1e-18);
    EXPECT_LT((imu[0].dvel_b - C * before.dvel_b).norm(), 1e-17);
}

TEST(ImuMounting, BadAxisMapsAreRefusedNamingTheSetting) {
    EXPECT_EQ(error_of("imu_axes", "x,x,z"), "setting imu_axes=\"x,x,z\": sensor axis x is given twice; each of x, "
                                             "y, z must be given once");
    EXPECT_EQ(error_of("imu_axes", "y,x,z"),
              "setting imu_axes=\"y,x,z\": a mirror image (determinant -1), not a rotation: the axes would make a "
              "left-handed frame; flip the sign of one axis");
    EXPECT_NE(error_of("imu_axes", "-y,-x,z").find("a mirror image (determinant -1)"), std::string::npos);
    for (const char *bad : {"x,y", "x,y,z,x", "x,y,w", "forward,right,down", "", "--x,y,z", "x,,z"}) {
        EXPECT_EQ(error_of("imu_axes", bad), std::string("setting imu_axes=\"") + bad +
                                                 "\": expected three signed sensor axes for body forward, right, "
                                                 "down, such as -y,-x,-z")
            << bad;
    }
    EXPECT_EQ(error_of("imu_mounting_deg", "180,0"),
              "setting imu_mounting_deg=\"180,0\": expected three comma-separated numbers x,y,z");
    EXPECT_EQ(error_of("imu_axes", "-y,-x,-z"), "");
}

// A flight whose IMU sits turned in its box (axis map and a small residual rotation): with the
// mounting set, the adjustment is the one of the body-frame data, its attitude the body's (not
// applied, the attitude would be the sensor's, about 180 deg off).
TEST(ImuMounting, TurnedImuGivesTheBodyFrameSolution) {
    const test::Flight flight = test::short_survey_flight(240.0, 100.0);
    adjust::AdjustConfig body_cfg;
    body_cfg.sensor_errors = nav::ImuErrorSet::Bias;
    // the estimated noise model stops at its tolerance: differences of rounding in the rotated
    // increments would show far above rounding in the trajectory
    body_cfg.noise_model = adjust::NoiseModelMode::Fixed;
    const adjust::AdjustResult body = adjust::run_adjustment(flight.input(), body_cfg);

    adjust::AdjustConfig cfg = body_cfg;
    adjust::apply_setting(cfg, "imu_axes", "-y,-x,-z");
    adjust::apply_setting(cfg, "imu_mounting_deg", "1.5,-2,3");
    const Eigen::Matrix3d C_bs = adjust::sensor_to_body(cfg.imu_mounting).transpose();
    adjust::AdjustInput turned = flight.input();
    for (nav::ImuSample &s : turned.imu) { // what the sensor measured in its own axes
        s.dtheta_b = C_bs * s.dtheta_b;
        s.dvel_b = C_bs * s.dvel_b;
    }
    const adjust::AdjustResult mounted = adjust::run_adjustment(turned, cfg);
    ASSERT_EQ(mounted.trajectory.size(), body.trajectory.size());
    double max_pos_m = 0.0, max_att_rad = 0.0;
    for (std::size_t i = 0; i < body.trajectory.size(); ++i) {
        const nav::NavState &a = mounted.trajectory[i].state, &b = body.trajectory[i].state;
        const nav::Radii r = nav::radii(b.pos.lat_rad);
        const Eigen::Vector3d d((a.pos.lat_rad - b.pos.lat_rad) * r.M_m,
                                (a.pos.lon_rad - b.pos.lon_rad) * r.N_m * std::cos(b.pos.lat_rad),
                                a.pos.h_m - b.pos.h_m);
        max_pos_m = std::max(max_pos_m, d.norm());
        max_att_rad = std::max(max_att_rad, a.q_bn.angularDistance(b.q_bn));
    }
    std::printf("turned IMU with the mounting set vs body-frame data: max position difference %.3g m, attitude %.3g "
                "rad; sigma0 %.6f vs %.6f\n",
                max_pos_m, max_att_rad, mounted.summary.sigma0, body.summary.sigma0);
    EXPECT_LT(max_pos_m, 1e-6);
    EXPECT_LT(max_att_rad, 1e-9);
}

} // namespace
