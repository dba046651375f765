// `geotraj missions`, `show`, `pose` and `events` run as the built executable on a real
// SQLite file made through the worker's code path (tests/support/processed_mission.hpp):
// a processed survey flight, one that failed (no DGPS), a 200 Hz flight with the simulator's
// truth stored as its solution (its heading crosses +-180 deg), a mission still recording
// and an aborted one. Values are checked against storage and against the simulator's truth.
#include "client/cli/time_arg.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/time.hpp"
#include "service/sim/reference_trajectory.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "tests/support/command_run.hpp"
#include "tests/support/processed_mission.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace geotraj {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int64_t kMicrosPerWeek = nav::kSecondsPerWeek * nav::kMicrosPerSecond;

using ProcessRun = test::CommandRun;

std::string read_text(const std::string &path) { return test::read_text_file(path); }

std::vector<std::string> split(const std::string &s, char sep) {
    std::vector<std::string> parts;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep)) {
        parts.push_back(cur);
    }
    return parts;
}

// Runs `geotraj ARGS` with stdout and stderr captured in files of dir.
ProcessRun run_geotraj(const test::TempDir &dir, const std::string &args) {
    return test::run_command(dir, GEOTRAJ_EXE, args);
}

std::string sow_text(int64_t utime) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", static_cast<double>(utime % kMicrosPerWeek) * 1e-6);
    return buf;
}
std::string sow3(int64_t utime) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(utime % kMicrosPerWeek) * 1e-6);
    return buf;
}

// North, east, down distance of b from a, m.
Eigen::Vector3d ned_difference_m(double lat_a, double lon_a, double h_a, const nav::Geodetic &b) {
    const nav::Radii r = nav::radii(b.lat_rad);
    return {(lat_a - b.lat_rad) * (r.M_m + b.h_m),
            nav::wrap_pi(lon_a - b.lon_rad) * (r.N_m + b.h_m) * std::cos(b.lat_rad), b.h_m - h_a};
}

class QueryCli : public ::testing::Test {
protected:
    // (A failure in SetUpTestSuite would make ctest report the tests as skipped, so it is
    // recorded here and every test fails on it in SetUp.)
    static void SetUpTestSuite() {
        try {
            dir_ = new test::TempDir;
            db_path_ = dir_->file("geotraj.sqlite");
            // The processed flight: 120 s at 100 Hz, two lines, DGPS with a few outliers.
            // Biases only, as the engine estimates them (sensor_errors: bias): scale factors it does
            // not model would make the errors exceed the std it reports.
            sim::ImuSimConfig imu = sim::imu_preset("bias-only");
            imu.rate_hz = 100.0;
            imu.gyro_scale_std = 0.0;
            imu.accel_scale_std = 0.0;
            sim::FlightPlan plan = test::survey_plan(120.0, 2);
            sim::DgpsSimConfig dgps;
            dgps.outlier_fraction = 0.03;
            survey_ = new test::Flight(test::simulate_flight(plan, imu, dgps));
            // The truth flight: 200 Hz, a right turn from heading 90 deg through 180 to 270 deg.
            sim::ImuSimConfig imu200 = sim::imu_preset("perfect");
            imu200.rate_hz = 200.0;
            sim::FlightPlan wrap;
            wrap.heading0_rad = 90.0 * kDeg;
            wrap.lines = 2;
            wrap.line_length_m = 2500.0;
            wrap.first_turn_right = true;
            wrap_ = new test::Flight(test::simulate_flight(wrap, imu200, sim::DgpsSimConfig{}));

            storage::Database db(db_path_);
            test::store_flight(db, "survey-1", "AC1", *survey_);
            test::store_flight(db, "no-dgps", "AC2", *survey_, false);
            const std::vector<worker::JobOutcome> outcomes = test::run_queued_jobs(db); // 60 s arcs, biases estimated
            if (outcomes.size() != 2 || !outcomes[0].ok || outcomes[1].ok) {
                setup_error_ = "expected the survey processed and the mission without DGPS failed";
                return;
            }
            survey_solution_ = outcomes[0].solution_id;
            failed_solution_ = outcomes[1].solution_id;
            const int64_t wrap_id = test::store_flight(db, "wrap-200hz", "AC3", *wrap_);
            truth_solution_ = test::store_truth_solution(db, wrap_id, *wrap_);
            storage::MissionRepo missions(db);
            missions.create("recording", "AC4", wrap_->imu.samples.back().utime + 10'000'000);
            const storage::MissionRow aborted =
                missions.create("aborted", "AC5", wrap_->imu.samples.back().utime + 20'000'000);
            missions.close(aborted.id, aborted.opened_utime + 1'000'000, storage::MissionState::Aborted);
        } catch (const std::exception &e) {
            setup_error_ = e.what();
        }
    }
    static void TearDownTestSuite() {
        delete survey_;
        delete wrap_;
        delete dir_;
    }
    void SetUp() override { ASSERT_TRUE(setup_error_.empty()) << setup_error_; }

    ProcessRun geotraj(const std::string &args) const { return run_geotraj(run_dir_, args + " --db " + db_path_); }

    static nav::NavState truth_at(const test::Flight &f, int64_t utime) {
        return sim::truth_state(f.traj, static_cast<double>(utime - f.imu_config.t0_utime) * 1e-6,
                                f.imu_config.t0_utime);
    }

    static test::TempDir *dir_;
    static std::string db_path_;
    static test::Flight *survey_;
    static test::Flight *wrap_;
    static int64_t survey_solution_, failed_solution_, truth_solution_;
    static std::string setup_error_;
    test::TempDir run_dir_;
};
test::TempDir *QueryCli::dir_ = nullptr;
std::string QueryCli::db_path_;
test::Flight *QueryCli::survey_ = nullptr;
test::Flight *QueryCli::wrap_ = nullptr;
int64_t QueryCli::survey_solution_ = 0, QueryCli::failed_solution_ = 0, QueryCli::truth_solution_ = 0;
std::string QueryCli::setup_error_;

// ---- missions ---------------------------------------------------------------------------

TEST_F(QueryCli, MissionsJsonMatchesStorage) {
    const ProcessRun r = geotraj("missions --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.is_array());
    ASSERT_EQ(j.size(), 5U);
    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    const std::vector<storage::MissionSummary> stored = storage::MissionRepo(db).list();
    ASSERT_EQ(stored.size(), 5U);
    for (size_t i = 0; i < stored.size(); ++i) {
        const storage::MissionSummary &m = stored[i];
        const nlohmann::json &o = j[i];
        EXPECT_EQ(o.at("name"), m.mission.name);
        EXPECT_EQ(o.at("platform"), m.mission.source);
        EXPECT_EQ(o.at("state"), std::string(storage::to_string(m.mission.state)));
        EXPECT_EQ(o.at("imu_samples"), m.imu_count);
        EXPECT_EQ(o.at("dgps_fixes"), m.dgps_count);
        if (m.first_sample_utime()) {
            EXPECT_EQ(o.at("start_utime"), *m.first_sample_utime());
            EXPECT_EQ(o.at("end_utime"), *m.last_sample_utime());
            EXPECT_EQ(o.at("start_utc"), client::format_utc_iso(*m.first_sample_utime()));
        } else {
            EXPECT_TRUE(o.at("start_utime").is_null());
            EXPECT_TRUE(o.at("end_utime").is_null());
        }
        if (m.latest_solution_id) {
            EXPECT_EQ(o.at("latest_solution"), *m.latest_solution_id);
        } else {
            EXPECT_TRUE(o.at("latest_solution").is_null());
        }
    }
    // What the flights hold, independently of the listing query.
    const auto by_name = [&](const std::string &name) -> const nlohmann::json & {
        for (const nlohmann::json &o : j) {
            if (o.at("name") == name) {
                return o;
            }
        }
        throw std::runtime_error("no " + name);
    };
    const nlohmann::json &survey = by_name("survey-1");
    EXPECT_EQ(survey.at("state"), "processed");
    EXPECT_EQ(survey.at("imu_samples"), static_cast<int64_t>(survey_->imu.samples.size()));
    EXPECT_EQ(survey.at("dgps_fixes"), static_cast<int64_t>(survey_->dgps.fixes.size()));
    // the first sample is the DGPS fix at the start, the last the last IMU sample
    EXPECT_EQ(survey.at("start_utime"),
              std::min(survey_->imu.samples.front().utime, survey_->dgps.fixes.front().utime));
    EXPECT_EQ(survey.at("end_utime"), std::max(survey_->imu.samples.back().utime, survey_->dgps.fixes.back().utime));
    EXPECT_EQ(survey.at("latest_solution"), survey_solution_);
    EXPECT_EQ(survey.at("start_gps_week"), 2400);
    const nlohmann::json &failed = by_name("no-dgps");
    EXPECT_EQ(failed.at("state"), "failed");
    EXPECT_EQ(failed.at("dgps_fixes"), 0);
    EXPECT_EQ(failed.at("latest_solution"), failed_solution_);
    EXPECT_EQ(failed.at("latest_solution_status"), "failed");
    EXPECT_TRUE(failed.at("latest_ok_solution").is_null());
    EXPECT_EQ(by_name("wrap-200hz").at("latest_solution"), truth_solution_);
    EXPECT_EQ(by_name("wrap-200hz").at("imu_samples"), static_cast<int64_t>(wrap_->imu.samples.size()));
    EXPECT_EQ(by_name("recording").at("state"), "recording");
    EXPECT_EQ(by_name("recording").at("imu_samples"), 0);
    EXPECT_TRUE(by_name("recording").at("latest_solution").is_null());
    EXPECT_EQ(by_name("aborted").at("state"), "aborted");
}

TEST_F(QueryCli, MissionsTable) {
    const ProcessRun r = geotraj("missions");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<std::string> lines = split(r.out, '\n');
    ASSERT_EQ(lines.size(), 6U) << r.out;
    EXPECT_EQ(lines[0].rfind("NAME", 0), 0U);
    // oldest first, as storage lists them
    const std::vector<std::pair<std::string, std::string>> rows = {{"wrap-200hz", "processed"},
                                                                   {"survey-1", "processed"},
                                                                   {"no-dgps", "failed"},
                                                                   {"recording", "recording"},
                                                                   {"aborted", "aborted"}};
    std::string survey_line;
    for (size_t i = 0; i < rows.size(); ++i) {
        std::istringstream row(lines[i + 1]);
        std::string name, platform, state;
        row >> name >> platform >> state;
        EXPECT_EQ(name, rows[i].first);
        EXPECT_EQ(state, rows[i].second);
        if (name == "survey-1") {
            survey_line = lines[i + 1];
        }
    }
    // The survey's row: first and last sample as GPS week, seconds and UTC, counts, solution.
    const int64_t t0 = std::min(survey_->imu.samples.front().utime, survey_->dgps.fixes.front().utime);
    const int64_t t1 = std::max(survey_->imu.samples.back().utime, survey_->dgps.fixes.back().utime);
    std::istringstream row(survey_line);
    std::vector<std::string> tokens;
    for (std::string t; row >> t;) {
        tokens.push_back(t);
    }
    const std::vector<std::string> expected = {"survey-1",
                                               "AC1",
                                               "processed",
                                               "2400",
                                               sow3(t0),
                                               client::format_utc_iso(t0),
                                               "2400",
                                               sow3(t1),
                                               client::format_utc_iso(t1),
                                               std::to_string(survey_->imu.samples.size()),
                                               std::to_string(survey_->dgps.fixes.size()),
                                               std::to_string(survey_solution_),
                                               "(ok)"};
    EXPECT_EQ(tokens, expected) << survey_line;
    // the missions without samples show no times
    EXPECT_NE(lines[4].find(" - "), std::string::npos) << lines[4];
}

TEST_F(QueryCli, MissionsOfAnEmptyDatabase) {
    const std::string empty = run_dir_.file("empty.sqlite");
    { storage::Database db(empty); }
    ProcessRun r = run_geotraj(run_dir_, "missions --json --db " + empty);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "[]\n");
    r = run_geotraj(run_dir_, "missions --db " + empty);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(split(r.out, '\n').size(), 1U) << r.out; // the header only
}

// ---- show -------------------------------------------------------------------------------

TEST_F(QueryCli, ShowJsonMatchesTheStoredSolution) {
    const ProcessRun r = geotraj("show survey-1 --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    storage::SolutionRepo repo(db);
    const storage::SolutionRow s = *repo.find(survey_solution_);
    const nlohmann::json &sj = j.at("solution");
    EXPECT_EQ(j.at("mission").at("name"), "survey-1");
    EXPECT_EQ(j.at("mission").at("state"), "processed");
    EXPECT_EQ(sj.at("id"), s.id);
    EXPECT_EQ(sj.at("status"), "ok");
    EXPECT_EQ(sj.at("iterations"), s.iterations);
    EXPECT_EQ(sj.at("converged"), s.converged);
    EXPECT_DOUBLE_EQ(sj.at("sigma0").get<double>(), s.sigma0);
    ASSERT_TRUE(s.global_test_passed.has_value());
    EXPECT_EQ(sj.at("global_test_passed"), *s.global_test_passed);
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_DOUBLE_EQ(sj.at("residual_rms_ned_m")[k].get<double>(), s.residual_rms_ned_m[k]);
        EXPECT_DOUBLE_EQ(sj.at("lever_arm_m")[k].get<double>(), s.lever_arm_m[k]);
    }
    EXPECT_EQ(sj.at("dgps_epochs"), s.dgps_epochs);
    EXPECT_EQ(sj.at("dgps_rejected"), s.dgps_rejected);
    EXPECT_EQ(sj.at("trajectory_epochs"), s.trajectory_epochs);
    EXPECT_DOUBLE_EQ(sj.at("processing_time_s").get<double>(), s.processing_time_s);
    // the simulated outliers were found and their epochs listed
    EXPECT_GT(s.dgps_rejected, 0);
    std::vector<int64_t> rejected;
    for (const storage::DgpsResidualRow &row : repo.residuals(s.id)) {
        if (row.rejected) {
            rejected.push_back(row.utime);
        }
    }
    EXPECT_EQ(sj.at("rejected_epochs_utime").get<std::vector<int64_t>>(), rejected);
    EXPECT_EQ(static_cast<int64_t>(rejected.size()), s.dgps_rejected);

    // sensor errors: SI as stored and in display units; the smoother's noise model apart
    std::vector<storage::SensorErrorRow> errors, noise;
    for (const storage::SensorErrorRow &row : repo.sensor_errors(s.id)) {
        (row.name.rfind(storage::kNoiseModelPrefix, 0) == 0 ? noise : errors).push_back(row);
    }
    ASSERT_EQ(j.at("noise_model").size(), noise.size());
    ASSERT_FALSE(noise.empty());
    for (size_t i = 0; i < noise.size(); ++i) {
        EXPECT_EQ("noise_" + j.at("noise_model")[i].at("name").get<std::string>(), noise[i].name);
        EXPECT_DOUBLE_EQ(j.at("noise_model")[i].at("value").get<double>(), noise[i].value);
    }
    ASSERT_EQ(j.at("sensor_errors").size(), errors.size());
    ASSERT_FALSE(errors.empty());
    for (size_t i = 0; i < errors.size(); ++i) {
        const nlohmann::json &e = j.at("sensor_errors")[i];
        EXPECT_EQ(e.at("name"), errors[i].name);
        EXPECT_DOUBLE_EQ(e.at("value").get<double>(), errors[i].value);
        EXPECT_DOUBLE_EQ(e.at("std").get<double>(), errors[i].std);
        EXPECT_EQ(e.at("unit"), errors[i].unit);
        if (errors[i].unit == "m/s^2") {
            EXPECT_EQ(e.at("display_unit"), "mGal");
            EXPECT_NEAR(e.at("display_value").get<double>(), errors[i].value * 1e5, 1e-9);
            EXPECT_NEAR(e.at("display_std").get<double>(), errors[i].std * 1e5, 1e-9);
        } else if (errors[i].unit == "rad/s") {
            EXPECT_EQ(e.at("display_unit"), "deg/h");
            EXPECT_NEAR(e.at("display_value").get<double>(), errors[i].value / kDeg * 3600.0, 1e-9);
        }
    }

    // accuracy: statistics of the stored std
    const std::vector<storage::TrajectoryEpochRow> epochs = repo.epochs(s.id);
    double sum_n = 0.0, max_n = 0.0, sum_yaw = 0.0, max_yaw = 0.0, max_h = 0.0;
    for (const storage::TrajectoryEpochRow &e : epochs) {
        sum_n += e.std_pos_ned_m[0];
        max_n = std::max(max_n, e.std_pos_ned_m[0]);
        sum_yaw += e.std_rpy_rad[2];
        max_yaw = std::max(max_yaw, e.std_rpy_rad[2]);
        max_h = std::max(max_h, std::hypot(e.std_pos_ned_m[0], e.std_pos_ned_m[1]));
    }
    const nlohmann::json &acc = j.at("accuracy");
    EXPECT_EQ(acc.at("epochs"), static_cast<int64_t>(epochs.size()));
    EXPECT_NEAR(acc.at("std_pos_m").at("n").at("mean").get<double>(), sum_n / epochs.size(), 1e-12);
    EXPECT_DOUBLE_EQ(acc.at("std_pos_m").at("n").at("max").get<double>(), max_n);
    EXPECT_DOUBLE_EQ(acc.at("std_pos_horizontal_m").at("max").get<double>(), max_h);
    EXPECT_NEAR(acc.at("std_rpy_deg").at("yaw").at("mean").get<double>(), sum_yaw / epochs.size() / kDeg, 1e-12);
    EXPECT_NEAR(acc.at("std_rpy_deg").at("yaw").at("max").get<double>(), max_yaw / kDeg, 1e-12);
    EXPECT_GT(max_n, 0.0);

    ASSERT_EQ(j.at("solutions").size(), 1U);
    EXPECT_EQ(j.at("solutions")[0].at("id"), s.id);
    EXPECT_EQ(j.at("solutions")[0].at("status"), "ok");
}

TEST_F(QueryCli, ShowText) {
    const ProcessRun r = geotraj("show survey-1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    const storage::SolutionRow s = *storage::SolutionRepo(db).find(survey_solution_);
    char sigma[64];
    std::snprintf(sigma, sizeof sigma, "sigma0: %.4f; global test: %s", s.sigma0,
                  *s.global_test_passed ? "passed" : "FAILED");
    EXPECT_NE(r.out.find("iterations: " + std::to_string(s.iterations) + ", converged: yes"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find(sigma), std::string::npos) << r.out;
    EXPECT_NE(
        r.out.find("rejected epochs: " + std::to_string(s.dgps_rejected) + " of " + std::to_string(s.dgps_epochs)),
        std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("mGal"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("deg/h"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("position north"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("solutions of mission survey-1:"), std::string::npos) << r.out;
    ASSERT_TRUE(s.input);
    const std::string fixes = "DGPS fixes used: " + std::to_string(s.input->dgps_fixed) + " fixed, " +
                              std::to_string(s.input->dgps_float) + " float";
    EXPECT_NE(r.out.find(fixes), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("IMU gaps: "), std::string::npos) << r.out;

    const nlohmann::json j = nlohmann::json::parse(geotraj("show survey-1 --json").out);
    EXPECT_EQ(j.at("solution").at("input_figures").at("dgps_fixes").at("fixed"), s.input->dgps_fixed);
    EXPECT_EQ(j.at("solution").at("input_figures").at("imu_gaps").at("bridged"), s.input->imu_gaps_bridged);
}

TEST_F(QueryCli, ShowAFailedMissionGivesItsReason) {
    storage::Database db(db_path_, storage::OpenMode::ReadOnly);
    const storage::SolutionRow s = *storage::SolutionRepo(db).find(failed_solution_);
    ASSERT_FALSE(s.message.empty());
    ProcessRun r = geotraj("show no-dgps");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("solution " + std::to_string(s.id) + " FAILED"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(s.message), std::string::npos) << r.out;
    r = geotraj("show no-dgps --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("solution").at("status"), "failed");
    EXPECT_EQ(j.at("solution").at("message"), s.message);
    EXPECT_TRUE(j.at("solution").at("sigma0").is_null());
    EXPECT_TRUE(j.at("accuracy").is_null());
    EXPECT_TRUE(j.at("solution").at("input_figures").is_null()) << "a failed solution has no input figures";
    EXPECT_EQ(j.at("mission").at("state"), "failed");
}

// ---- pose -------------------------------------------------------------------------------

struct PoseCheck {
    double pos_m = 0.0;
    double att_deg = 0.0;
};

PoseCheck pose_error(const nlohmann::json &j, const nav::NavState &truth) {
    const Eigen::Vector3d d =
        ned_difference_m(j.at("lat_deg").get<double>() * kDeg, j.at("lon_deg").get<double>() * kDeg,
                         j.at("h_m").get<double>(), truth.pos);
    const Eigen::Quaterniond q =
        nav::euler_to_quat({j.at("roll_deg").get<double>() * kDeg, j.at("pitch_deg").get<double>() * kDeg,
                            j.at("yaw_deg").get<double>() * kDeg});
    return {d.norm(), q.angularDistance(truth.q_bn) / kDeg};
}

TEST_F(QueryCli, PoseBetweenSamplesMatchesTruth) {
    const std::vector<nav::ImuSample> &s = wrap_->imu.samples;
    // every ~20 s, 2.5 ms after a sample (200 Hz: half-way to the next)
    std::vector<int64_t> times;
    for (size_t i = 100; i + 1 < s.size(); i += 4000) {
        times.push_back(s[i].utime + 2500);
    }
    // and in the interval where the heading crosses +-180 deg
    bool crossed = false;
    for (size_t i = 0; i + 1 < s.size() && !crossed; ++i) {
        const double y0 = nav::quat_to_euler(truth_at(*wrap_, s[i].utime).q_bn).yaw_rad;
        const double y1 = nav::quat_to_euler(truth_at(*wrap_, s[i + 1].utime).q_bn).yaw_rad;
        if (y0 > 3.0 && y1 < -3.0) {
            times.push_back(s[i].utime + 1000);
            times.push_back(s[i].utime + 2500);
            times.push_back(s[i].utime + 4000);
            crossed = true;
        }
    }
    ASSERT_TRUE(crossed) << "the heading of the flight does not cross 180 deg";
    double max_pos = 0.0, max_att = 0.0;
    for (const int64_t t : times) {
        const ProcessRun r = geotraj("pose wrap-200hz --at " + sow_text(t) + " --gps-week 2400 --json");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const nlohmann::json j = nlohmann::json::parse(r.out);
        EXPECT_EQ(j.at("utime"), t);
        EXPECT_EQ(j.at("solution"), truth_solution_);
        const nav::NavState truth = truth_at(*wrap_, t);
        const PoseCheck e = pose_error(j, truth);
        EXPECT_LT(e.pos_m, 0.01) << "at " << sow_text(t);
        EXPECT_LT(e.att_deg, 0.001) << "at " << sow_text(t);
        const double dyaw = nav::wrap_pi(j.at("yaw_deg").get<double>() * kDeg - nav::quat_to_euler(truth.q_bn).yaw_rad);
        EXPECT_LT(std::abs(dyaw) / kDeg, 0.001) << "at " << sow_text(t);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(j.at("vel_ned_mps")[static_cast<size_t>(k)].get<double>(), truth.vel_n[k], 1e-3);
        }
        max_pos = std::max(max_pos, e.pos_m);
        max_att = std::max(max_att, e.att_deg);
    }
    std::printf("pose at %zu instants between 200 Hz samples: max position error %.3g m, attitude %.3g deg\n",
                times.size(), max_pos, max_att);
    // The same instant as UTC (a whole millisecond between two samples).
    const int64_t t = s[2000].utime + 2000;
    const ProcessRun r = geotraj("pose wrap-200hz --at " + client::format_utc_iso(t) + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("utime"), t);
    const PoseCheck e = pose_error(j, truth_at(*wrap_, t));
    EXPECT_LT(e.pos_m, 0.01);
    EXPECT_LT(e.att_deg, 0.001);
}

TEST_F(QueryCli, PoseTextNamesTheSolutionAndTime) {
    const int64_t t = wrap_->imu.samples[3000].utime + 2500;
    const ProcessRun r = geotraj("pose wrap-200hz --at " + sow_text(t) + " --gps-week 2400");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("mission wrap-200hz, solution " + std::to_string(truth_solution_) + "\n", 0), 0U) << r.out;
    EXPECT_NE(r.out.find("time:      GPS 2400 " + sow_text(t) + " = " + client::format_utc_iso(t)), std::string::npos)
        << r.out;
}

TEST_F(QueryCli, PoseOfAProcessedSolutionIsWithinItsStd) {
    const std::vector<nav::ImuSample> &s = survey_->imu.samples;
    double worst = 0.0;
    for (size_t i = 500; i + 1 < s.size(); i += 1500) {
        const int64_t t = s[i].utime + 3000; // between two 100 Hz samples
        const ProcessRun r = geotraj("pose survey-1 --at " + sow_text(t) + " --gps-week 2400 --json");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const nlohmann::json j = nlohmann::json::parse(r.out);
        const nav::NavState truth = truth_at(*survey_, t);
        const Eigen::Vector3d d =
            ned_difference_m(j.at("lat_deg").get<double>() * kDeg, j.at("lon_deg").get<double>() * kDeg,
                             j.at("h_m").get<double>(), truth.pos);
        const nav::Euler et = nav::quat_to_euler(truth.q_bn);
        const double drpy[3] = {j.at("roll_deg").get<double>() * kDeg - et.roll_rad,
                                j.at("pitch_deg").get<double>() * kDeg - et.pitch_rad,
                                nav::wrap_pi(j.at("yaw_deg").get<double>() * kDeg - et.yaw_rad)};
        for (size_t k = 0; k < 3; ++k) {
            const double sp = j.at("std_pos_ned_m")[k].get<double>();
            const double sa = j.at("std_rpy_deg")[k].get<double>() * kDeg;
            ASSERT_GT(sp, 0.0);
            ASSERT_GT(sa, 0.0);
            EXPECT_LT(std::abs(d[static_cast<int>(k)]), 4.0 * sp) << "position " << k << " at " << sow_text(t);
            EXPECT_LT(std::abs(drpy[k]), 4.0 * sa) << "attitude " << k << " at " << sow_text(t);
            worst = std::max({worst, std::abs(d[static_cast<int>(k)]) / sp, std::abs(drpy[k]) / sa});
        }
    }
    std::printf("processed solution: worst |error|/std of the interpolated pose %.2f\n", worst);
}

// ---- events -----------------------------------------------------------------------------

// The expected exterior orientation from the truth, built without the client's code.
struct ExpectedEo {
    nav::Geodetic pos;
    double omega_deg, phi_deg, kappa_deg, roll_deg, pitch_deg, yaw_deg;
};

Eigen::Matrix3d elementary(int axis, double a) {
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Matrix3d m;
    if (axis == 0) {
        m << 1, 0, 0, 0, c, -s, 0, s, c;
    } else if (axis == 1) {
        m << c, 0, s, 0, 1, 0, -s, 0, c;
    } else {
        m << c, -s, 0, s, c, 0, 0, 0, 1;
    }
    return m;
}

ExpectedEo expected_eo(const nav::NavState &truth, const Eigen::Vector3d &lever_b, const Eigen::Vector3d &bore_rad) {
    const Eigen::Matrix3d C_bn = truth.q_bn.toRotationMatrix();
    const Eigen::Matrix3d C_ne_imu = nav::C_ne(truth.pos.lat_rad, truth.pos.lon_rad);
    ExpectedEo e{};
    e.pos = nav::ecef_to_geodetic(nav::geodetic_to_ecef(truth.pos) + C_ne_imu * C_bn * lever_b);
    // body attitude against NED at the sensor, then the mount frame (boresight ZYX)
    const Eigen::Matrix3d C_bn_s = nav::C_ne(e.pos.lat_rad, e.pos.lon_rad).transpose() * C_ne_imu * C_bn;
    const Eigen::Matrix3d C_sb =
        elementary(2, bore_rad.z()) * elementary(1, bore_rad.y()) * elementary(0, bore_rad.x());
    const Eigen::Matrix3d C_sn = C_bn_s * C_sb;
    // image axes x = x_s, y = -y_s, z = -z_s, written in ENU: R's columns
    Eigen::Matrix3d R;
    for (int c = 0; c < 3; ++c) {
        const Eigen::Vector3d v = (c == 0 ? 1.0 : -1.0) * C_sn.col(c);
        R.col(c) = Eigen::Vector3d(v.y(), v.x(), -v.z());
    }
    // R = Rx(omega) Ry(phi) Rz(kappa): R13 = sin phi, R23 = -sin omega cos phi, R12 = -cos phi sin kappa
    e.phi_deg = std::asin(R(0, 2)) / kDeg;
    e.omega_deg = std::atan2(-R(1, 2), R(2, 2)) / kDeg;
    e.kappa_deg = std::atan2(-R(0, 1), R(0, 0)) / kDeg;
    e.pitch_deg = -std::asin(C_sn(2, 0)) / kDeg;
    e.roll_deg = std::atan2(C_sn(2, 1), C_sn(2, 2)) / kDeg;
    e.yaw_deg = std::atan2(C_sn(1, 0), C_sn(0, 0)) / kDeg;
    return e;
}

double angle_diff_deg(double a, double b) { return std::abs(nav::wrap_pi((a - b) * kDeg)) / kDeg; }

TEST_F(QueryCli, EventsMatchTheTruthWithLeverArmAndBoresight) {
    const std::vector<nav::ImuSample> &s = wrap_->imu.samples;
    const std::vector<int64_t> times = {s[700].utime + 1250, s[9000].utime + 2500, s[14100].utime + 4000,
                                        s[20000].utime + 2000, s.back().utime};
    std::string file = "# exposures of strip 1\n\n";
    file += sow_text(times[0]) + "\n";
    file += "  " + sow_text(times[1]) + "   # in the turn\n";
    file += sow_text(times[2]) + "\r\n";
    file += client::format_utc_iso(times[3]) + "\n";
    file += sow_text(times[4]) + "\n";
    const std::string times_path = run_dir_.write("times.txt", file);
    const std::string csv_path = run_dir_.file("events.csv");
    const Eigen::Vector3d lever(0.35, -0.20, -1.10);
    const Eigen::Vector3d bore(0.8 * kDeg, -0.5 * kDeg, 1.5 * kDeg);
    const ProcessRun r =
        geotraj("events wrap-200hz --times " + times_path +
                " --gps-week 2400 --lever-arm 0.35,-0.20,-1.10 --boresight 0.8,-0.5,1.5 --out " + csv_path);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "5 events of mission wrap-200hz (solution " + std::to_string(truth_solution_) + ") written to " +
                         csv_path + "\n");
    const std::vector<std::string> lines = split(read_text(csv_path), '\n');
    ASSERT_EQ(lines.size(), 6U);
    EXPECT_EQ(lines[0], "event,line,utime_us,gps_week,gps_sow,utc,lat_deg,lon_deg,height_m,omega_deg,phi_deg,"
                        "kappa_deg,roll_deg,pitch_deg,yaw_deg,std_n_m,std_e_m,std_d_m,std_roll_deg,std_pitch_deg,"
                        "std_yaw_deg");
    const int file_lines[5] = {3, 4, 5, 6, 7};
    double max_pos = 0.0, max_ang = 0.0;
    for (size_t i = 0; i < times.size(); ++i) {
        const std::vector<std::string> f = split(lines[i + 1], ',');
        ASSERT_EQ(f.size(), 21U) << lines[i + 1];
        EXPECT_EQ(f[0], std::to_string(i + 1));
        EXPECT_EQ(f[1], std::to_string(file_lines[i]));
        EXPECT_EQ(std::stoll(f[2]), times[i]);
        EXPECT_EQ(f[3], "2400");
        EXPECT_EQ(f[5], client::format_utc_iso(times[i]));
        const ExpectedEo e = expected_eo(truth_at(*wrap_, times[i]), lever, bore);
        const Eigen::Vector3d d =
            ned_difference_m(std::stod(f[6]) * kDeg, std::stod(f[7]) * kDeg, std::stod(f[8]), e.pos);
        EXPECT_LT(d.norm(), 0.01) << lines[i + 1];
        const double ang[6] = {
            angle_diff_deg(std::stod(f[9]), e.omega_deg),  angle_diff_deg(std::stod(f[10]), e.phi_deg),
            angle_diff_deg(std::stod(f[11]), e.kappa_deg), angle_diff_deg(std::stod(f[12]), e.roll_deg),
            angle_diff_deg(std::stod(f[13]), e.pitch_deg), angle_diff_deg(std::stod(f[14]), e.yaw_deg)};
        for (const double a : ang) {
            EXPECT_LT(a, 0.001) << lines[i + 1];
            max_ang = std::max(max_ang, a);
        }
        max_pos = std::max(max_pos, d.norm());
        // the lever arm moved the sensor by its length from the IMU centre
        const nav::NavState truth = truth_at(*wrap_, times[i]);
        EXPECT_NEAR(ned_difference_m(std::stod(f[6]) * kDeg, std::stod(f[7]) * kDeg, std::stod(f[8]), truth.pos).norm(),
                    lever.norm(), 0.01);
    }
    std::printf("events: max sensor position error %.3g m, max angle error %.3g deg\n", max_pos, max_ang);

    // Without --out the same CSV goes to stdout.
    const ProcessRun r2 = geotraj("events wrap-200hz --times " + times_path +
                                  " --gps-week 2400 --lever-arm 0.35,-0.20,-1.10 --boresight 0.8,-0.5,1.5");
    ASSERT_EQ(r2.exit_code, 0) << r2.err;
    EXPECT_EQ(r2.out, read_text(csv_path));
}

// ---- errors: one sentence on stderr, exit code 1 ----------------------------------------

TEST_F(QueryCli, ErrorsSayWhatIsWrong) {
    const std::string week_range =
        sow3(wrap_->imu.samples.front().utime) + " to " + sow3(wrap_->imu.samples.back().utime) + " of GPS week 2400";
    const int64_t before = wrap_->imu.samples.front().utime - 1'000'000;
    const int64_t after = wrap_->imu.samples.back().utime + 500'000;
    const std::string mid = sow_text(wrap_->imu.samples[1000].utime);
    const std::string times_ok = run_dir_.write("ok.txt", mid + "\n");
    const std::string times_bad = run_dir_.write("bad.txt", mid + "\n# c\nnoon\n");
    const std::string times_out = run_dir_.write("out.txt", mid + "\n" + sow_text(after) + "\n");
    const std::string junk = run_dir_.write("junk.sqlite", "not a database at all, only some text\n");
    std::string failed_reason;
    {
        storage::Database db(db_path_, storage::OpenMode::ReadOnly);
        failed_reason = storage::SolutionRepo(db).find(failed_solution_)->message;
    }
    ASSERT_FALSE(failed_reason.empty());
    struct Case {
        std::string args;
        std::string err;
        bool with_db = true;
    };
    const std::vector<Case> cases = {
        {"pose nope --at " + mid + " --gps-week 2400", "geotraj pose: no mission named 'nope' in " + db_path_},
        {"show nope", "geotraj show: no mission named 'nope' in " + db_path_},
        {"events nope --times " + times_ok + " --gps-week 2400",
         "geotraj events: no mission named 'nope' in " + db_path_},
        {"pose recording --at " + mid + " --gps-week 2400",
         "geotraj pose: mission 'recording' has no solution yet (state: recording)"},
        {"show recording", "geotraj show: mission 'recording' has no solution yet (state: recording)"},
        {"show aborted", "geotraj show: mission 'aborted' has no solution yet (state: aborted)"},
        {"show survey-1 --solution 999", "geotraj show: mission 'survey-1' has no solution 999"},
        {"pose wrap-200hz --at noon", "geotraj pose: bad time 'noon': neither GPS seconds of week nor UTC "
                                      "YYYY-MM-DDThh:mm:ss[.s]Z"},
        {"pose wrap-200hz --at " + mid, "geotraj pose: bad time '" + mid +
                                            "': GPS seconds of week need --gps-week (or give UTC as "
                                            "YYYY-MM-DDThh:mm:ssZ)"},
        {"pose wrap-200hz --at " + sow_text(before) + " --gps-week 2400",
         "geotraj pose: time " + sow_text(before) + " is outside the solution (" + week_range + ")"},
        {"pose wrap-200hz --at " + client::format_utc_iso(after),
         "geotraj pose: time " + client::format_utc_iso(after) + " is outside the solution (" +
             client::format_utc_iso(wrap_->imu.samples.front().utime) + " to " +
             client::format_utc_iso(wrap_->imu.samples.back().utime) + ")"},
        {"events wrap-200hz --times " + run_dir_.file("absent.txt") + " --gps-week 2400",
         "geotraj events: cannot read " + run_dir_.file("absent.txt") + ": No such file or directory"},
        {"events wrap-200hz --times " + times_bad + " --gps-week 2400",
         "geotraj events: " + times_bad +
             " line 3: bad time 'noon': neither GPS seconds of week nor UTC YYYY-MM-DDThh:mm:ss[.s]Z"},
        {"events wrap-200hz --times " + times_out + " --gps-week 2400",
         "geotraj events: " + times_out + " line 2: time " + sow_text(after) + " is outside the solution (" +
             week_range + ")"},
        {"pose no-dgps --at " + mid + " --gps-week 2400",
         "geotraj pose: mission 'no-dgps' has no good solution: the latest, " + std::to_string(failed_solution_) +
             ", failed: "},
        {"pose no-dgps --solution " + std::to_string(failed_solution_) + " --at " + mid + " --gps-week 2400",
         "geotraj pose: solution " + std::to_string(failed_solution_) +
             " of mission 'no-dgps' failed: " + failed_reason},
        {"events survey-1 --solution " + std::to_string(truth_solution_) + " --times " + times_ok + " --gps-week 2400",
         "geotraj events: mission 'survey-1' has no solution " + std::to_string(truth_solution_)},
        {"missions --db " + run_dir_.file("absent.sqlite"),
         "geotraj missions: cannot open database " + run_dir_.file("absent.sqlite") + ": no such file", false},
        {"pose wrap-200hz --at " + mid + " --gps-week 2400 --db " + run_dir_.file("absent.sqlite"),
         "geotraj pose: cannot open database " + run_dir_.file("absent.sqlite") + ": no such file", false},
        {"show wrap-200hz --db " + junk, "geotraj show: cannot open database " + junk + ": ", false},
    };
    for (const Case &c : cases) {
        const ProcessRun r = c.with_db ? geotraj(c.args) : run_geotraj(run_dir_, c.args);
        EXPECT_EQ(r.exit_code, 1) << c.args;
        EXPECT_EQ(r.out, "") << c.args;
        // the whole sentence, or (a reason from elsewhere follows) its beginning
        if (c.err.back() == ' ') {
            EXPECT_EQ(r.err.rfind(c.err, 0), 0U) << c.args << "\n" << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        } else {
            EXPECT_EQ(r.err, c.err + "\n") << c.args;
        }
    }
}

TEST_F(QueryCli, UsageErrorsExitWith2) {
    for (const std::string args :
         {"pose wrap-200hz", "events wrap-200hz", "show", "pose wrap-200hz --at 1 --gps-week x",
          "events wrap-200hz --times t.txt --lever-arm 1,2"}) {
        const ProcessRun r = geotraj(args);
        EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    }
    for (const std::string cmd : {"missions", "show", "pose", "events"}) {
        const ProcessRun r = run_geotraj(run_dir_, cmd + " --help");
        EXPECT_EQ(r.exit_code, 0) << cmd;
        EXPECT_NE(r.out.find("--db"), std::string::npos) << cmd;
    }
}

} // namespace
} // namespace geotraj
