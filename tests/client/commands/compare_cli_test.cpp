// `geotraj compare`: a stored solution (processed by the worker) against the simulator's truth
// written as a KF-GINS .nav file, and its error messages.
#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"
#include "storage/mission_repo.hpp"
#include "tests/support/command_run.hpp"
#include "tests/support/processed_mission.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace geotraj {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

class CompareCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() { flight_ = new test::Flight(test::short_survey_flight(180.0, 100.0)); }
    static void TearDownTestSuite() { delete flight_; }

    // The truth at every `stride`-th IMU epoch, 11 columns: week sow lat lon h vn ve vd r p y (deg).
    std::string write_truth(int stride, int64_t shift_us = 0) {
        const std::string path = dir_.file("truth.nav");
        FILE *f = std::fopen(path.c_str(), "w");
        const int64_t t0 = flight_->imu_config.t0_utime;
        for (size_t k = 0; k < flight_->imu.samples.size(); k += static_cast<size_t>(stride)) {
            const int64_t u = flight_->imu.samples[k].utime;
            const nav::NavState x = sim::truth_state(flight_->traj, static_cast<double>(u - t0) * 1e-6, t0);
            const nav::Euler e = nav::quat_to_euler(x.q_bn);
            const int64_t shifted = u + shift_us;
            const int64_t week = shifted / (nav::kSecondsPerWeek * nav::kMicrosPerSecond);
            const double sow =
                static_cast<double>(shifted - week * nav::kSecondsPerWeek * nav::kMicrosPerSecond) * 1e-6;
            std::fprintf(f, "%lld %.6f %.11f %.11f %.6f %.9f %.9f %.9f %.9f %.9f %.9f\n", static_cast<long long>(week),
                         sow, x.pos.lat_rad * kRadToDeg, x.pos.lon_rad * kRadToDeg, x.pos.h_m, x.vel_n.x(), x.vel_n.y(),
                         x.vel_n.z(), e.roll_rad * kRadToDeg, e.pitch_rad * kRadToDeg, e.yaw_rad * kRadToDeg);
        }
        std::fclose(f);
        return path;
    }

    test::CommandRun geotraj(const std::string &args) {
        return test::run_command(dir_, GEOTRAJ_EXE, args + " --db " + db_path_);
    }

    static test::Flight *flight_;
    test::TempDir dir_;
    std::string db_path_ = dir_.file("geotraj.sqlite");
};
test::Flight *CompareCli::flight_ = nullptr;

TEST_F(CompareCli, AStoredSolutionAgainstTheSimulatorTruth) {
    {
        storage::Database db(db_path_);
        test::store_flight(db, "flight-1", "SIM1", *flight_);
        ASSERT_TRUE(test::run_queued_jobs(db).at(0).ok);
    }
    const test::CommandRun r = geotraj("compare flight-1 --json --truth " + write_truth(10));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["mission"], "flight-1");
    EXPECT_EQ(j["truth"]["epochs"], static_cast<int64_t>(flight_->imu.samples.size() + 9) / 10);
    // The bias-only flight with 5/5/8 cm DGPS: a few centimetres, never metres.
    const double pos_rms = j["truth"]["pos_rms_3d_m"];
    EXPECT_GT(pos_rms, 0.001);
    EXPECT_LT(pos_rms, 0.06);
    EXPECT_LT(j["truth"]["rpy_rms_deg"][2].get<double>(), 0.1); // 3 minutes, 2 lines: heading ~0.04 deg

    const test::CommandRun text = geotraj("compare flight-1 --truth " + write_truth(10));
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("position rms 3D"), std::string::npos) << text.out;
}

TEST_F(CompareCli, ErrorsNameTheProblem) {
    {
        storage::Database db(db_path_);
        test::store_flight(db, "flight-1", "SIM1", *flight_);
        ASSERT_TRUE(test::run_queued_jobs(db).at(0).ok);
        storage::MissionRepo(db).create("empty", "SIM2", flight_->imu.samples.front().utime);
    }
    test::CommandRun r = geotraj("compare flight-1 --truth " + dir_.file("absent.nav"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("absent.nav"), std::string::npos) << r.err;
    r = geotraj("compare flight-1 --truth " + write_truth(10, int64_t{3600} * nav::kMicrosPerSecond));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind("geotraj compare: ", 0), 0U) << r.err;
    r = geotraj("compare empty --truth " + write_truth(10));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj compare: mission 'empty' has no solution yet (state: recording)\n");
    r = geotraj("compare nope --truth " + write_truth(10));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj compare: no mission named 'nope' in " + db_path_ + "\n");
}

} // namespace
} // namespace geotraj
