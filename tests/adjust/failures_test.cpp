// Input the adjustment cannot use gives an error that says what and where; what real
// recordings bring is handled and reported: IMU gaps bridged (their error in the std) or, when
// too long, a new arc; an IMU clock off its time stamps; DGPS records without a position and
// fixes of lesser quality.
#include "service/adjust/adjust_error.hpp"
#include "service/adjust/adjustment.hpp"
#include "service/adjust/input_check.hpp"
#include "service/adjust/unknowns.hpp"
#include "tests/adjust/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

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
        clean_ = new adjust::AdjustResult(adjust::run_adjustment(flight_->input(), config()));
    }
    static void TearDownTestSuite() {
        delete flight_;
        delete clean_;
    }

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
    // The solved epoch at or after t.
    static const adjust::TrajectoryEpoch &epoch_at(const adjust::AdjustResult &r, int64_t t) {
        const auto it = std::lower_bound(r.trajectory.begin(), r.trajectory.end(), t,
                                         [](const adjust::TrajectoryEpoch &e, int64_t u) { return e.state.utime < u; });
        return it == r.trajectory.end() ? r.trajectory.back() : *it;
    }
    static test::Flight *flight_;
    static adjust::AdjustResult *clean_; // the flight as simulated
};
test::Flight *ShortFlight::flight_ = nullptr;
adjust::AdjustResult *ShortFlight::clean_ = nullptr;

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

// The bridged samples go where the missing ones were, into the input's own storage when it
// has room for them (a long flight is then held once, not twice), around a gap too long to
// bridge that moves nothing, with gaps right after the first sample, before the last and one
// sample apart, on an IMU clock 200 ppm fast: every recorded sample as recorded with its
// interval rescaled once, each bridged one at its time with the rates interpolated between its
// neighbours.
TEST_F(ShortFlight, BridgedSamplesAreInsertedWhereTheSamplesLie) {
    adjust::AdjustInput in = flight_->input();
    const std::vector<nav::ImuSample> full = in.imu;
    const std::size_t n = full.size();
    auto dropped = [n](std::size_t i) {
        return i == 1 || (i >= 1001 && i < 1004) || (i >= 2001 && i < 2003) || (i >= 2004 && i < 2006) ||
               (i >= 9001 && i < 9011) || i == 12000 || i == n - 2;
    };
    auto in_break = [](std::size_t i) { return i >= 5001 && i < 5301; }; // 3 s, max_imu_gap_s = 1
    std::vector<nav::ImuSample> holed;
    holed.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!dropped(i) && !in_break(i)) {
            holed.push_back(full[i]);
            holed.back().dt_s *= 1.0 + 200e-6; // the IMU's own oscillator 200 ppm fast
        }
    }
    in.imu = std::move(holed);
    const nav::ImuSample *storage = in.imu.data();
    const adjust::PreparedInput p = adjust::prepare_input(std::move(in), config());
    EXPECT_EQ(p.imu.data(), storage) << "bridged in a copy although the input had room";
    EXPECT_TRUE(p.imu_clock_corrected);
    EXPECT_EQ(p.imu_missing, 20);
    ASSERT_EQ(p.breaks.size(), 1u);
    ASSERT_EQ(p.imu.size(), n - 300);
    EXPECT_EQ(p.imu[p.breaks[0]].utime, full[5301].utime);
    ASSERT_EQ(p.bridge_noise.size(), 7u);
    EXPECT_EQ(p.imu[p.bridge_noise[0].imu_end].utime, full[2].utime);
    EXPECT_EQ(p.imu[p.bridge_noise[6].imu_end].utime, full[n - 1].utime);
    std::size_t k = 0;
    std::size_t last_k = 0, last_i = 0; // the last recorded sample, in p.imu and in full
    for (std::size_t i = 0; i < n; ++i) {
        if (in_break(i)) {
            continue;
        }
        const nav::ImuSample &got = p.imu[k];
        ASSERT_EQ(got.utime, full[i].utime) << "sample " << i;
        if (!dropped(i)) {
            EXPECT_EQ(got.dtheta_b, full[i].dtheta_b) << "sample " << i;
            EXPECT_EQ(got.dvel_b, full[i].dvel_b) << "sample " << i;
            EXPECT_NEAR(got.dt_s, full[i].dt_s, 1e-6 * full[i].dt_s) << "sample " << i << " rescaled once";
            last_k = k;
            last_i = i;
        } else {
            std::size_t next = i + 1;
            while (dropped(next)) {
                ++next;
            }
            const nav::ImuSample &a = p.imu[last_k], &b = p.imu[k + (next - i)];
            const double w = static_cast<double>(i - last_i) / static_cast<double>(next - last_i);
            EXPECT_NEAR(got.dt_s, full[i].dt_s, 1e-6 * full[i].dt_s) << "sample " << i;
            const Eigen::Vector3d rate = (1.0 - w) * a.dtheta_b / a.dt_s + w * b.dtheta_b / b.dt_s;
            const Eigen::Vector3d accel = (1.0 - w) * a.dvel_b / a.dt_s + w * b.dvel_b / b.dt_s;
            EXPECT_LT((got.dtheta_b - rate * got.dt_s).norm(), 1e-15) << "sample " << i;
            EXPECT_LT((got.dvel_b - accel * got.dt_s).norm(), 1e-13) << "sample " << i;
        }
        ++k;
    }
    EXPECT_EQ(k, p.imu.size());
}

TEST_F(ShortFlight, ImuGapLongerThanTheLimitStartsANewArc) {
    adjust::AdjustInput in = flight_->input();
    const int64_t before = in.imu[10000].utime;
    const int64_t after = in.imu[10301].utime;
    in.imu.erase(in.imu.begin() + 10001, in.imu.begin() + 10301); // 3 s, max_imu_gap_s = 1
    const adjust::AdjustResult r = adjust::run_adjustment(in, config());
    ASSERT_EQ(r.summary.imu_gaps.size(), 1u);
    EXPECT_FALSE(r.summary.imu_gaps[0].bridged);
    EXPECT_NEAR(r.summary.imu_gaps[0].duration_s, 3.0, 1e-9);
    EXPECT_EQ(r.summary.imu_missing, 0);
    EXPECT_TRUE(contains(r.summary.message,
                         "IMU gap of 3.000 s after " + adjust::format_gps_time(before) + ": a new arc starts after it"))
        << r.summary.message;
    EXPECT_TRUE(r.summary.converged);
    EXPECT_EQ(r.summary.input.imu_gap_breaks, 1);
    int64_t inside = 0;
    for (const auto &f : in.dgps) {
        inside += f.utime > before && f.utime < after - 10'000 ? 1 : 0;
    }
    EXPECT_GT(inside, 0);
    EXPECT_EQ(r.summary.input.dgps_outside_imu, inside);
    EXPECT_EQ(r.summary.dgps_epochs, static_cast<int>(in.dgps.size() - inside));
    // Nothing is invented inside the gap; the new arc starts with the interval of its first sample.
    for (const auto &e : r.trajectory) {
        EXPECT_FALSE(e.state.utime > before && e.state.utime < after - 10'000) << e.state.utime;
    }
    EXPECT_EQ(epoch_at(r, before + 1).state.utime, after - 10'000);
    const test::Accuracy a = test::accuracy(r, *flight_, 10), c = test::accuracy(*clean_, *flight_, 10);
    std::printf("3-s IMU gap as a new arc: position rms %.4f m (clean %.4f m), normalized rms %.2f (clean %.2f)\n",
                a.pos_rms_m, c.pos_rms_m, a.normalized_rms, c.normalized_rms);
    EXPECT_LT(a.pos_rms_m, 1.1 * c.pos_rms_m) << test::describe(a);
}

TEST_F(ShortFlight, AStretchWithTooFewFixesIsAnErrorNamingIt) {
    adjust::AdjustInput in = flight_->input();
    const std::size_t n = in.imu.size() - 450;
    in.imu.erase(in.imu.begin() + static_cast<long>(n) - 50, in.imu.begin() + static_cast<long>(n) + 400);
    const std::string e = error_of(in);
    const std::string stretch = "the IMU data from " + adjust::format_gps_time(in.imu[n - 50].utime - 10'000) + " to " +
                                adjust::format_gps_time(in.imu.back().utime) +
                                ", cut off by IMU gaps longer than max_imu_gap_s, has 1 DGPS fix: too few";
    EXPECT_TRUE(contains(e, stretch)) << e << "\n" << stretch;
}

// A bridged gap at a turn's onset: the interpolated rates may miss what the vehicle did, and the
// std inside the gap say so (they stay the clean run's where the rates hardly change).
TEST_F(ShortFlight, ABridgedGapWidensTheStdInsideIt) {
    adjust::AdjustInput in = flight_->input();
    // the sample where the rates change most within half a second
    std::size_t best = 0;
    double best_change = 0.0;
    for (std::size_t i = 2000; i + 50 < in.imu.size() - 2000; i += 10) {
        const double change =
            (in.imu[i + 50].dtheta_b / in.imu[i + 50].dt_s - in.imu[i].dtheta_b / in.imu[i].dt_s).norm();
        if (change > best_change) {
            best_change = change;
            best = i;
        }
    }
    const int64_t t_mid = in.imu[best + 25].utime;
    in.imu.erase(in.imu.begin() + static_cast<long>(best) + 1, in.imu.begin() + static_cast<long>(best) + 50);
    const adjust::AdjustResult r = adjust::run_adjustment(in, config());
    ASSERT_TRUE(r.summary.converged);
    ASSERT_EQ(r.summary.imu_missing, 49);
    const adjust::TrajectoryEpoch &e = epoch_at(r, t_mid), &c = epoch_at(*clean_, t_mid);
    std::printf("0.49-s bridge where the rates change by %.3f rad/s: in its middle yaw std %.5f deg (no gap %.5f), "
                "horizontal std %.4f m (%.4f)\n",
                best_change, e.std_rpy_rad.z() * 180.0 / M_PI, c.std_rpy_rad.z() * 180.0 / M_PI,
                e.std_pos_ned_m.head<2>().norm(), c.std_pos_ned_m.head<2>().norm());
    EXPECT_GT(e.std_rpy_rad.z(), 1.5 * c.std_rpy_rad.z());
}

TEST_F(ShortFlight, AnImuClockOffItsTimeStampsIsMeasuredAndRescaled) {
    adjust::AdjustInput in = flight_->input();
    for (auto &s : in.imu) {
        s.dt_s *= 1.0 + 200e-6; // the IMU's own oscillator 200 ppm fast
    }
    const adjust::AdjustResult r = adjust::run_adjustment(in, config());
    EXPECT_NEAR(r.summary.input.imu_clock_ppm, 200.0, 0.01);
    EXPECT_TRUE(r.summary.input.imu_clock_corrected);
    EXPECT_TRUE(contains(r.summary.message, "run 200.0 ppm off its time stamps")) << r.summary.message;
    const test::Accuracy a = test::accuracy(r, *flight_, 10), c = test::accuracy(*clean_, *flight_, 10);
    EXPECT_LT(a.pos_rms_m, 1.05 * c.pos_rms_m) << test::describe(a);
    // Unscaled, 200 ppm of dt would act as a vertical accelerometer bias of 2e-4 g.
    for (std::size_t m = 0; m < r.parameters.size(); ++m) {
        if (r.parameters[m].name == "accel_bias_z") {
            EXPECT_NEAR(r.parameters[m].value, clean_->parameters[m].value, 2.0 * clean_->parameters[m].std);
        }
    }
    EXPECT_NEAR(clean_->summary.input.imu_clock_ppm, 0.0, 0.01);
    EXPECT_FALSE(clean_->summary.input.imu_clock_corrected);
}

TEST_F(ShortFlight, FixesWithoutAPositionAreNeverUsed) {
    adjust::AdjustInput in = flight_->input();
    // The receiver's first records before it has a solution, and a dropout later: zeros.
    for (int j : {0, 1, 2, 3, 4, 100, 101, 102}) {
        auto &f = in.dgps[static_cast<std::size_t>(j)];
        f.fix_type = 0; // FIX_NONE
        f.pos = {};
        f.std_ned_m.setConstant(0.01);
    }
    const adjust::AdjustResult r = adjust::run_adjustment(in, config());
    EXPECT_EQ(r.summary.input.dgps_no_position, 8);
    EXPECT_EQ(r.summary.dgps_epochs, clean_->summary.dgps_epochs - 8);
    EXPECT_EQ(r.summary.dgps_rejected, 0);
    EXPECT_TRUE(contains(r.summary.message, "8 DGPS records without a position (FIX_NONE) not used"));
    const test::Accuracy a = test::accuracy(r, *flight_, 10), c = test::accuracy(*clean_, *flight_, 10);
    EXPECT_LT(a.pos_rms_m, 1.1 * c.pos_rms_m) << test::describe(a);

    for (auto &f : in.dgps) {
        f.fix_type = 0;
    }
    EXPECT_EQ(error_of(in),
              "no DGPS fix has a position: all " + std::to_string(in.dgps.size()) + " fixes are FIX_NONE");
}

// Float fixes whose receiver std is too optimistic for their 0.3-m height error: weighted by
// that std they pull the heights off; inflated per type, they barely matter.
TEST_F(ShortFlight, FloatFixesAreCountedAndInflatedPerType) {
    adjust::AdjustInput in = flight_->input();
    int floats = 0;
    for (std::size_t j = 0; j < in.dgps.size(); ++j) {
        const int64_t t = in.dgps[j].utime - in.dgps.front().utime;
        if (t > 90'000'000 && t < 150'000'000) {
            in.dgps[j].fix_type = 3; // FIX_FLOAT
            in.dgps[j].pos.h_m += 0.3;
            ++floats;
        }
    }
    adjust::AdjustConfig cfg = config();
    const adjust::AdjustResult plain = adjust::run_adjustment(in, cfg);
    cfg.dgps_std_scale_float = 30.0;
    const adjust::AdjustResult inflated = adjust::run_adjustment(in, cfg);
    EXPECT_EQ(plain.summary.input.dgps_float, floats);
    EXPECT_EQ(plain.summary.input.dgps_fixed, static_cast<int64_t>(in.dgps.size()) - floats);
    const test::Accuracy p = test::accuracy(plain, *flight_, 10), i = test::accuracy(inflated, *flight_, 10);
    std::printf("%d float fixes 0.3 m high: height rms weighted by their std %.4f m, inflated x30 %.4f m\n", floats,
                p.pos_rms_ned_m.z(), i.pos_rms_ned_m.z());
    EXPECT_LT(i.pos_rms_ned_m.z(), 0.5 * p.pos_rms_ned_m.z());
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
    cfg.smoother = false; // (the smoother's relinearizations would finish what one iteration left)
    const adjust::AdjustResult r = adjust::run_adjustment(flight_->input(), cfg);
    EXPECT_FALSE(r.summary.converged);
    EXPECT_TRUE(contains(r.summary.message, "did not converge in")) << r.summary.message;
}

// A known IMU-GNSS timing offset: fixes tagged 40 ms late put the trajectory 2.8 m along track
// at 70 m/s (the smoother follows a slowly changing offset: it cannot tell it from IMU drift);
// gnss_time_offset_ms = -40 gives back the solution of the right times. The lever arm is held
// (check_lever_arm off): at a steady speed the late fixes look like an antenna 2.8 m ahead,
// which the lever arm's test sees and takes up (checked below), so the offset itself is seen
// only with the lever arm held.
TEST_F(ShortFlight, KnownGnssTimeOffsetIsApplied) {
    adjust::AdjustConfig fixed = config();
    fixed.check_lever_arm = false;
    const adjust::AdjustResult right = adjust::run_adjustment(flight_->input(), fixed);
    adjust::AdjustInput late = flight_->input();
    for (auto &f : late.dgps) {
        f.utime += 40'000;
    }
    const adjust::AdjustResult wrong = adjust::run_adjustment(late, fixed);
    adjust::AdjustConfig checked = fixed;
    checked.check_lever_arm = true;
    const adjust::AdjustResult flagged = adjust::run_adjustment(late, checked);
    std::printf("40 ms late, lever arm checked: the solution's lever arm %.3f %.3f %.3f m\n", flagged.lever_arm_m.x(),
                flagged.lever_arm_m.y(), flagged.lever_arm_m.z());
    EXPECT_TRUE(contains(flagged.summary.message, "the data reject the lever arm set")) << flagged.summary.message;
    EXPECT_NEAR(flagged.lever_arm_m.x(), -0.040 * 70.0, 0.5); // 2.8 m behind
    adjust::AdjustConfig cfg = fixed;
    adjust::apply_setting(cfg, "gnss_time_offset_ms", "-40");
    adjust::validate(cfg);
    const adjust::AdjustResult corrected = adjust::run_adjustment(late, cfg);
    std::printf("gnss_time_offset_ms: sigma0 right times %.3f, 40 ms late %.3f, corrected %.3f\n", right.summary.sigma0,
                wrong.summary.sigma0, corrected.summary.sigma0);
    EXPECT_NEAR(corrected.summary.sigma0, right.summary.sigma0, 1e-9 * right.summary.sigma0);
    const test::Accuracy a = test::accuracy(corrected, *flight_, 10);
    const test::Accuracy a_wrong = test::accuracy(wrong, *flight_, 10);
    std::printf("  position RMS: 40 ms late %.3f m, corrected %.4f m\n", a_wrong.pos_rms_m, a.pos_rms_m);
    EXPECT_LT(a.pos_rms_m, 0.05) << test::describe(a);
    EXPECT_GT(a_wrong.pos_rms_m, 1.0) << test::describe(a_wrong);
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

// The trajectory to a sink, epoch by epoch, is the one the result would hold, and so is the
// trajectory of arcs walked one at a time (the smoother walks `threads` arcs at once and joins
// them in order).
TEST_F(ShortFlight, TheSinkGetsTheTrajectoryTheResultWouldHoldOnAnyThreadCount) {
    adjust::AdjustConfig cfg = config();
    cfg.threads = 3;
    const adjust::AdjustResult held = adjust::run_adjustment(flight_->input(), cfg);
    cfg.threads = 1;
    std::vector<adjust::TrajectoryEpoch> sunk;
    const adjust::AdjustResult streamed = adjust::run_adjustment(
        flight_->input(), cfg, {}, {}, [&](const adjust::TrajectoryEpoch &e) { sunk.push_back(e); });
    EXPECT_TRUE(streamed.trajectory.empty());
    EXPECT_EQ(streamed.summary.trajectory_epochs, static_cast<int64_t>(sunk.size()));
    EXPECT_EQ(held.summary.trajectory_epochs, static_cast<int64_t>(held.trajectory.size()));
    ASSERT_EQ(sunk.size(), held.trajectory.size());
    ASSERT_GT(held.summary.arcs, 2);
    double pos = 0.0, sd = 0.0;
    for (std::size_t i = 0; i < sunk.size(); ++i) {
        ASSERT_EQ(sunk[i].state.utime, held.trajectory[i].state.utime) << i;
        pos = std::max(pos, adjust::position_difference_ned(sunk[i].state.pos, held.trajectory[i].state.pos).norm());
        sd = std::max(sd, (sunk[i].std_pos_ned_m - held.trajectory[i].std_pos_ned_m).norm());
    }
    EXPECT_EQ(pos, 0.0);
    EXPECT_EQ(sd, 0.0);
    EXPECT_EQ(streamed.summary.continuity.max_position_step_m, held.summary.continuity.max_position_step_m);
}

// What the sink throws (a full disk) ends the run with that error.
TEST_F(ShortFlight, WhatTheSinkThrowsEndsTheRun) {
    int64_t taken = 0;
    try {
        (void)adjust::run_adjustment(flight_->input(), config(), {}, {}, [&](const adjust::TrajectoryEpoch &) {
            if (++taken == 1000) {
                throw std::runtime_error("cannot write trajectory.csv: No space left on device");
            }
        });
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_STREQ(e.what(), "cannot write trajectory.csv: No space left on device");
    }
    EXPECT_EQ(taken, 1000);
}

} // namespace
