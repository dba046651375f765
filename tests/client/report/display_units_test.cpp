// Sensor errors in display units: mGal, deg/h, ppm.
#include "client/report/display_units.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using geotraj::client::to_display_units;

TEST(DisplayUnits, SensorErrors) {
    const auto accel = to_display_units({"accel_bias_x", 2.5e-4, 1e-5, "m/s^2"});
    EXPECT_EQ(accel.unit, "mGal");
    EXPECT_NEAR(accel.value, 25.0, 1e-12);
    EXPECT_NEAR(accel.std, 1.0, 1e-12);
    const double one_deg_per_h = M_PI / 180.0 / 3600.0;
    const auto gyro = to_display_units({"gyro_bias_y", 0.6 * one_deg_per_h, 0.01 * one_deg_per_h, "rad/s"});
    EXPECT_EQ(gyro.unit, "deg/h");
    EXPECT_NEAR(gyro.value, 0.6, 1e-12);
    EXPECT_NEAR(gyro.std, 0.01, 1e-12);
    const auto scale = to_display_units({"accel_scale_z", 1.5e-4, 2e-6, "1"});
    EXPECT_EQ(scale.unit, "ppm");
    EXPECT_NEAR(scale.value, 150.0, 1e-9);
    const auto lever = to_display_units({"lever_arm_x", 0.25, 0.01, "m"});
    EXPECT_EQ(lever.unit, "m");
    EXPECT_EQ(lever.value, 0.25);
}

} // namespace
