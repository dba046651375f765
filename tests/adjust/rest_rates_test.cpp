// What the IMU shows at rest (rest_rates.hpp) on synthetic samples: gyros that show the earth
// rate at two opposite headings, and MEMS gyros whose bias hides it.
#include "service/adjust/rest_rates.hpp"
#include "service/nav/wgs84.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;
constexpr double kLat = 48.0 * kDeg;
constexpr int64_t kDtUs = 10'000; // 100 Hz

// Level samples at rest for [begin_s, end_s) at heading 0 or 180 deg, with gyro bias b.
void add_rest(std::vector<nav::ImuSample> &imu, double begin_s, double end_s, bool reversed, const Eigen::Vector3d &b) {
    const double w = nav::wgs84::kOmegaIe;
    const Eigen::Vector3d earth_b((reversed ? -1.0 : 1.0) * w * std::cos(kLat), 0.0, -w * std::sin(kLat));
    for (int64_t t = static_cast<int64_t>(begin_s * 1e6) + kDtUs; t <= static_cast<int64_t>(end_s * 1e6); t += kDtUs) {
        nav::ImuSample s;
        s.utime = t;
        s.dt_s = 1e-2;
        s.dtheta_b = (earth_b + b) * s.dt_s;
        s.dvel_b = Eigen::Vector3d(0.0, 0.0, -9.81) * s.dt_s;
        imu.push_back(s);
    }
}

std::vector<adjust::TimeSpan> periods() { return {{0, 10'000'000}, {20'000'000, 30'000'000}}; }

TEST(RestRates, GoodGyrosShowTheEarthRateInEachPeriodAtAnyHeading) {
    std::vector<nav::ImuSample> imu;
    add_rest(imu, 0.0, 10.0, false, Eigen::Vector3d::Zero());
    add_rest(imu, 10.0, 20.0, false, Eigen::Vector3d(1.0, 2.0, 3.0)); // moving: in no period
    add_rest(imu, 20.0, 30.0, true, Eigen::Vector3d::Zero());
    // the two headings' horizontal earth rates cancel in a common mean, not in each period
    EXPECT_FALSE(adjust::shows_earth_rate(adjust::rest_means(imu, periods()), kLat));
    EXPECT_TRUE(adjust::shows_earth_rate(adjust::rest_means(imu, {periods()[0]}), kLat));
    EXPECT_FALSE(adjust::poor_gyro_bias_at_rest(imu, periods(), kLat).has_value());
}

TEST(RestRates, PoorGyrosGiveTheirBiasFromTheRest) {
    const Eigen::Vector3d b = Eigen::Vector3d(500.0, -300.0, 200.0) * kDeg / 3600.0;
    std::vector<nav::ImuSample> imu;
    add_rest(imu, 0.0, 10.0, false, b);
    add_rest(imu, 20.0, 30.0, true, b);
    const auto bias = adjust::poor_gyro_bias_at_rest(imu, periods(), kLat);
    ASSERT_TRUE(bias.has_value());
    // the horizontal earth rate of the two headings cancels in the weighted mean; the vertical
    // one is removed
    EXPECT_LT((*bias - b).norm() / kDeg * 3600.0, 1e-9);
    EXPECT_FALSE(adjust::poor_gyro_bias_at_rest(imu, {}, kLat).has_value());
}

} // namespace
