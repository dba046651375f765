// Input the adjustment cannot use gives an error that says what and where; recoverable
// defects (short IMU gaps) are bridged and reported.
#include "service/adjust/adjust_error.hpp"
#include "service/adjust/adjustment.hpp"
#include "tests/adjust/scenario.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>

namespace {

using namespace geotraj;

class ShortFlight : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        sim::ImuSimConfig imu = sim::imu_preset("bias-only");
        imu.rate_hz = 100.0;
        sim::DgpsSimConfig d;
        sim::FlightPlan plan = test::survey_plan(240.0, 2);
        plan.line_length_m = 3000.0;
        flight_ = new test::Flight(test::simulate_flight(plan, imu, d));
    }
    static void TearDownTestSuite() { delete flight_; }

    static adjust::AdjustConfig config() {
        adjust::AdjustConfig cfg;
        cfg.arc_length_s = 60.0;
        cfg.sensor_errors = nav::ImuErrorSet::Bias;
        return cfg;
    }

    // The message of the AdjustError that running on `in` throws ("" if none).
    static std::string error_of(const adjust::AdjustInput &in, const adjust::AdjustConfig &cfg = config()) {
        try {
            (void)adjust::run_adjustment(in, cfg);
        } catch (const adjust::AdjustError &e) {
            return e.what();
        }
        return "";
    }
    static test::Flight *flight_;
};
test::Flight *ShortFlight::flight_ = nullptr;

bool contains(const std::string &s, const std::string &part) { return s.find(part) != std::string::npos; }

TEST_F(ShortFlight, NoDgps) {
    adjust::AdjustInput in = flight_->input();
    in.dgps.clear();
    EXPECT_EQ(error_of(in), "no DGPS data: the mission has no DGPS fixes");
}

TEST_F(ShortFlight, DgpsOutsideTheImuData) {
    adjust::AdjustInput in = flight_->input();
    for (auto &f : in.dgps) {
        f.utime += 3'600'000'000;
    }
    EXPECT_TRUE(contains(error_of(in), "no DGPS fix lies within the IMU data")) << error_of(in);
}

TEST_F(ShortFlight, TooFewDgpsEpochs) {
    adjust::AdjustInput in = flight_->input();
    in.dgps.resize(4);
    adjust::AdjustConfig cfg = config();
    cfg.arc_length_s = 0.0;
    const std::string e = error_of(in, cfg);
    EXPECT_TRUE(contains(e, "too few DGPS epochs: 4 epochs give 12 observations for 15 unknowns")) << e;
}

TEST_F(ShortFlight, ImuGapLongerThanTheLimit) {
    adjust::AdjustInput in = flight_->input();
    const int64_t before = in.imu[5000].utime;
    in.imu.erase(in.imu.begin() + 5001, in.imu.begin() + 5201); // 2 s
    const std::string e = error_of(in);
    EXPECT_TRUE(contains(e, "IMU gap of 2.000000 s after " + adjust::format_gps_time(before))) << e;
    EXPECT_TRUE(contains(e, "max_imu_gap_s")) << e;
}

TEST_F(ShortFlight, ShortImuGapsAreBridgedAndReported) {
    adjust::AdjustInput in = flight_->input();
    const int64_t before = in.imu[3000].utime;
    in.imu.erase(in.imu.begin() + 3001, in.imu.begin() + 3004);
    in.imu.erase(in.imu.begin() + 9001, in.imu.begin() + 9011);
    const adjust::AdjustResult r = adjust::run_adjustment(in, config());
    EXPECT_EQ(r.summary.imu_missing, 13);
    ASSERT_EQ(r.summary.imu_gaps.size(), 2u);
    EXPECT_EQ(r.summary.imu_gaps[0].after_utime, before);
    EXPECT_EQ(r.summary.imu_gaps[0].missing, 3);
    EXPECT_TRUE(contains(r.summary.message, "bridged 13 missing IMU samples in 2 gaps")) << r.summary.message;
    EXPECT_TRUE(r.summary.converged);
    const test::Accuracy a = test::accuracy(r, *flight_, 10);
    EXPECT_LT(a.pos_rms_m, 0.05) << test::describe(a);
}

TEST_F(ShortFlight, NonFiniteImuSample) {
    adjust::AdjustInput in = flight_->input();
    in.imu[777].dvel_b.y() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(error_of(in), "IMU sample at " + adjust::format_gps_time(in.imu[777].utime) + " has a non-finite value");
}

TEST_F(ShortFlight, NonFiniteDgpsFix) {
    adjust::AdjustInput in = flight_->input();
    in.dgps[17].pos.h_m = std::numeric_limits<double>::infinity();
    EXPECT_EQ(error_of(in), "DGPS fix at " + adjust::format_gps_time(in.dgps[17].utime) + " has a non-finite value");
}

TEST_F(ShortFlight, ImuTimeGoingBackwards) {
    adjust::AdjustInput in = flight_->input();
    std::swap(in.imu[100], in.imu[101]);
    EXPECT_TRUE(contains(error_of(in), "IMU time does not increase at " + adjust::format_gps_time(in.imu[101].utime)))
        << error_of(in);
}

TEST_F(ShortFlight, NotConvergedIsSaid) {
    adjust::AdjustConfig cfg = config();
    cfg.max_iterations = 1;
    const adjust::AdjustResult r = adjust::run_adjustment(flight_->input(), cfg);
    EXPECT_FALSE(r.summary.converged);
    EXPECT_TRUE(contains(r.summary.message, "did not converge in")) << r.summary.message;
}

// A known IMU-GNSS timing offset: fixes tagged 40 ms late (2.8 m along track at 70 m/s) fit
// badly; gnss_time_offset_ms = -40 gives back the solution of the right times.
TEST_F(ShortFlight, KnownGnssTimeOffsetIsApplied) {
    const adjust::AdjustResult right = adjust::run_adjustment(flight_->input(), config());
    adjust::AdjustInput late = flight_->input();
    for (auto &f : late.dgps) {
        f.utime += 40'000;
    }
    const adjust::AdjustResult wrong = adjust::run_adjustment(late, config());
    adjust::AdjustConfig cfg = config();
    adjust::apply_setting(cfg, "gnss_time_offset_ms", "-40");
    adjust::validate(cfg);
    const adjust::AdjustResult corrected = adjust::run_adjustment(late, cfg);
    std::printf("gnss_time_offset_ms: sigma0 right times %.3f, 40 ms late %.3f, corrected %.3f\n", right.summary.sigma0,
                wrong.summary.sigma0, corrected.summary.sigma0);
    EXPECT_GT(wrong.summary.sigma0, 1.2 * right.summary.sigma0); // the arcs absorb part of it on the lines
    EXPECT_NEAR(corrected.summary.sigma0, right.summary.sigma0, 1e-9 * right.summary.sigma0);
    const test::Accuracy a = test::accuracy(corrected, *flight_, 10);
    EXPECT_LT(a.pos_rms_m, 0.05) << test::describe(a);
    adjust::apply_setting(cfg, "gnss_time_offset_ms", "1500");
    EXPECT_THROW(adjust::validate(cfg), std::invalid_argument);
}

TEST(AdjustConfig, BadSettingsNameTheKey) {
    adjust::AdjustConfig cfg;
    try {
        adjust::apply_setting(cfg, "arc_lenght_s", "60");
        FAIL();
    } catch (const std::invalid_argument &e) {
        EXPECT_TRUE(contains(e.what(), "unknown setting \"arc_lenght_s\"")) << e.what();
    }
    try {
        adjust::apply_setting(cfg, "lever_arm_m", "0.1,0.2");
        FAIL();
    } catch (const std::invalid_argument &e) {
        EXPECT_TRUE(contains(e.what(), "lever_arm_m")) << e.what();
    }
    adjust::apply_setting(cfg, "arc_length_s", "mission");
    EXPECT_EQ(cfg.arc_length_s, 0.0);
    adjust::apply_setting(cfg, "lever_arm_m", "0.1,-0.2,-1.5");
    EXPECT_EQ(cfg.lever_arm_m, Eigen::Vector3d(0.1, -0.2, -1.5));
    adjust::apply_setting(cfg, "sensor_errors", "full");
    EXPECT_EQ(cfg.sensor_errors, nav::ImuErrorSet::Full);
    cfg.arc_length_s = -5.0;
    EXPECT_THROW(adjust::validate(cfg), std::invalid_argument);
}

} // namespace

namespace {

// The cancel hook: asked between the arcs of every pass (from the pass's threads); once it
// says stop, run_adjustment throws adjust::Cancelled (not an AdjustError: nothing is wrong
// with the input).
TEST_F(ShortFlight, CancelCheckStopsTheRunWithCancelled) {
    const adjust::AdjustInput in = flight_->input();
    // Never cancelled: the run completes, having asked once per arc of every pass.
    std::atomic<int> asked_full{0};
    const adjust::AdjustResult r = adjust::run_adjustment(in, config(), {}, [&] {
        ++asked_full;
        return false;
    });
    ASSERT_TRUE(r.summary.converged);
    const int arcs = r.summary.arcs;
    EXPECT_GE(asked_full.load(), arcs * (r.summary.iterations + 1)) << "passes: the iterations and the output";
    // Stop once the first pass is done: the second pass ends at its first arcs.
    std::atomic<int> asked{0};
    try {
        (void)adjust::run_adjustment(in, config(), {}, [&] { return ++asked > arcs; });
        ADD_FAILURE() << "the run was not cancelled";
    } catch (const adjust::Cancelled &e) {
        EXPECT_STREQ(e.what(), "the adjustment was cancelled");
    }
    EXPECT_LE(asked.load(), arcs + 4) << "kept going after the stop";
}

} // namespace
