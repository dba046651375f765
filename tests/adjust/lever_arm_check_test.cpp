// The smoother's test of the lever arm it is given (check_lever_arm, smoother.hpp): a lever
// arm with one component's sign wrong, as happens when an installation sheet's axes are read
// the other way, is found from the data and replaced by the one they show; a right one is
// left as given; and with the check off the wrong one costs the accuracy the check wins back.
#include "service/adjust/adjustment.hpp"
#include "tests/adjust/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

using namespace geotraj;

// A 10-minute survey flight, four lines and the turns between them, navigation-grade IMU,
// 1 Hz DGPS at an antenna 1.25 m above and 0.30 m left of the IMU.
class LeverArmCheck : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        sim::ImuSimConfig imu = sim::imu_preset("navigation");
        imu.seed = 41;
        sim::DgpsSimConfig dgps;
        dgps.seed = 42;
        dgps.lever_arm_b_m = kTrueLever;
        flight_ = new test::Flight(test::simulate_flight(test::survey_plan(600.0, 4), imu, dgps));
        right_ = new adjust::AdjustResult(solve(kTrueLever, true, "right lever arm"));
    }
    static void TearDownTestSuite() {
        delete right_;
        delete flight_;
    }

    static adjust::AdjustResult solve(const Eigen::Vector3d &lever, bool check, const char *label) {
        adjust::AdjustConfig cfg;
        cfg.sensor_errors = nav::ImuErrorSet::BiasScale;
        cfg.lever_arm_m = lever;
        cfg.check_lever_arm = check;
        adjust::AdjustResult r = adjust::run_adjustment(flight_->input(), cfg);
        const test::Accuracy a = test::accuracy(r, *flight_, 5);
        std::printf("%s: given %.3f %.3f %.3f m, solution's %.4f %.4f %.4f m; position RMS %.4f m, sigma0 %.3f, %d of "
                    "%d DGPS rejected\n",
                    label, lever.x(), lever.y(), lever.z(), r.lever_arm_m.x(), r.lever_arm_m.y(), r.lever_arm_m.z(),
                    a.pos_rms_m, r.summary.sigma0, r.summary.dgps_rejected, r.summary.dgps_epochs);
        return r;
    }

    static inline const Eigen::Vector3d kTrueLever{0.45, -0.30, -1.25};
    static test::Flight *flight_;
    static adjust::AdjustResult *right_; // solved with the right lever arm
};
test::Flight *LeverArmCheck::flight_ = nullptr;
adjust::AdjustResult *LeverArmCheck::right_ = nullptr;

TEST_F(LeverArmCheck, ARightLeverArmIsKept) {
    const adjust::AdjustResult &r = *right_;
    EXPECT_TRUE(r.summary.converged);
    EXPECT_EQ(r.lever_arm_m, kTrueLever); // not moved at all: the data do not reject it
    EXPECT_EQ(r.summary.message.find("reject the lever arm"), std::string::npos);
}

TEST_F(LeverArmCheck, ASignErrorIsFoundAndCorrected) {
    const Eigen::Vector3d wrong(0.45, 0.30, -1.25);
    const adjust::AdjustResult &right = *right_;
    const adjust::AdjustResult checked = solve(wrong, true, "y sign wrong, checked");
    const adjust::AdjustResult held = solve(wrong, false, "y sign wrong, held");
    const double rms_right = test::accuracy(right, *flight_, 5).pos_rms_m;
    const double rms_checked = test::accuracy(checked, *flight_, 5).pos_rms_m;
    const double rms_held = test::accuracy(held, *flight_, 5).pos_rms_m;

    EXPECT_TRUE(checked.summary.converged);
    EXPECT_NE(checked.summary.message.find("reject the lever arm"), std::string::npos) << checked.summary.message;
    // the solution's lever arm within 3 std of the truth, and listed with its std
    int listed = 0;
    for (const adjust::EstimatedParameter &p : checked.parameters) {
        for (int i = 0; i < 3; ++i) {
            if (p.name == std::string("lever_arm_") + "xyz"[i]) {
                ++listed;
                std::printf("  %s %.4f +- %.4f m (true %.4f m)\n", p.name.c_str(), p.value, p.std, kTrueLever[i]);
                EXPECT_EQ(p.value, checked.lever_arm_m[i]);
                if (i == 1) {
                    EXPECT_GT(p.std, 0.0); // estimated
                    EXPECT_LE(std::abs(p.value - kTrueLever[i]), 3.0 * p.std) << p.name;
                } else {
                    EXPECT_EQ(p.std, 0.0); // held where the settings put it: the data do not reject it
                    EXPECT_EQ(p.value, wrong[i]);
                }
            }
        }
    }
    EXPECT_EQ(listed, 3);
    // as accurate as with the right lever arm; held, the wrong one is much worse
    EXPECT_LE(rms_checked, 1.5 * rms_right);
    EXPECT_GE(rms_held, 5.0 * rms_right);
}

} // namespace
