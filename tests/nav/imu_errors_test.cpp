// The sensor-error model of the paper's eq. (15)-(18): apply and remove are inverses,
// and the parameter list has a fixed, named order.
#include "service/nav/imu_errors.hpp"

#include <gtest/gtest.h>

namespace {

using geotraj::nav::ImuErrors;
using geotraj::nav::ImuErrorSet;
using geotraj::nav::ImuSample;

ImuErrors tactical_errors() {
    ImuErrors e;
    e.accel_bias_mps2 = {2e-3, -1.5e-3, 3e-3};
    e.gyro_bias_radps = {1.2e-4, -0.8e-4, 0.5e-4};
    e.accel_scale = {1e-3, -5e-4, 2e-4};
    e.gyro_scale = {-3e-4, 7e-4, 1e-3};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 6; ++c) {
            e.gyro_g_sens(r, c) = 1e-6 * (r + 1) * (c % 2 ? -1.0 : 1.0) / (c < 3 ? 1.0 : 10.0);
        }
    }
    return e;
}

TEST(ImuErrors, RemoveUndoesApplyTo1e15) {
    const ImuErrors e = tactical_errors();
    ImuSample truth;
    truth.dt_s = 0.005;
    truth.dtheta_b = {2.5e-4, -1.0e-3, 4.0e-4};
    truth.dvel_b = {0.012, 0.003, -0.049};
    const ImuSample raw = geotraj::nav::apply_imu_errors(truth, e);
    EXPECT_GT((raw.dvel_b - truth.dvel_b).norm(), 1e-6); // the errors did something
    EXPECT_GT((raw.dtheta_b - truth.dtheta_b).norm(), 1e-8);
    const ImuSample back = geotraj::nav::remove_imu_errors(raw, e);
    EXPECT_LT((back.dtheta_b - truth.dtheta_b).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((back.dvel_b - truth.dvel_b).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ImuErrors, BiasAndScaleFollowEquations15And16) {
    ImuErrors e;
    e.accel_bias_mps2 = {0.01, 0.0, 0.0};
    e.gyro_scale = {0.0, 0.0, 1e-3};
    ImuSample truth;
    truth.dt_s = 0.01;
    truth.dvel_b = {0.5, 0.0, -0.098};
    truth.dtheta_b = {0.0, 0.0, 0.02};
    const ImuSample raw = geotraj::nav::apply_imu_errors(truth, e);
    EXPECT_NEAR(raw.dvel_b.x(), 0.5 + 0.01 * 0.01, 1e-16);
    EXPECT_NEAR(raw.dtheta_b.z(), 0.02 * (1.0 + 1e-3), 1e-17);
}

TEST(ImuErrors, ParameterListIsNamedAndOrdered) {
    EXPECT_EQ(geotraj::nav::imu_error_count(ImuErrorSet::None), 0);
    EXPECT_EQ(geotraj::nav::imu_error_count(ImuErrorSet::Bias), 6);
    EXPECT_EQ(geotraj::nav::imu_error_count(ImuErrorSet::BiasScale), 12);
    EXPECT_EQ(geotraj::nav::imu_error_count(ImuErrorSet::Full), 30);
    const auto names = geotraj::nav::imu_error_names(ImuErrorSet::Full);
    ASSERT_EQ(names.size(), 30u);
    EXPECT_EQ(names[0], "accel_bias_x");
    EXPECT_EQ(names[5], "gyro_bias_z");
    EXPECT_EQ(names[6], "accel_scale_x");
    EXPECT_EQ(names[11], "gyro_scale_z");
    EXPECT_EQ(names[12], "gyro_g_c1_x");
    EXPECT_EQ(names[29], "gyro_g_c6_z");

    const ImuErrors e = tactical_errors();
    ImuErrors copy;
    for (int i = 0; i < 30; ++i) {
        geotraj::nav::set_imu_error_param(copy, i, geotraj::nav::imu_error_param(e, i));
    }
    EXPECT_EQ(copy.accel_bias_mps2, e.accel_bias_mps2);
    EXPECT_EQ(copy.gyro_scale, e.gyro_scale);
    EXPECT_EQ(copy.gyro_g_sens, e.gyro_g_sens);
    EXPECT_THROW(geotraj::nav::imu_error_param(e, 30), std::out_of_range);
}

} // namespace
