// End-to-end runs of the built `geotraj` executable: the gnss-ins-sim flight dev-southern-ew
// against its truth, the text summary, and the exit codes and messages of failures.
#include "client/formats/truth_nav.hpp"
#include "service/nav/earth.hpp"
#include "tests/support/command_run.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;
const std::string kData = std::string(GEOTRAJ_SHARED_DATA) + "/gnss-ins-sim/dev-southern-ew/";

using ProcessRun = test::CommandRun;

std::vector<std::string> read_lines(const std::string &path) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) {
        lines.push_back(line);
    }
    return lines;
}

ProcessRun run_geotraj(const test::TempDir &dir, const std::string &args) {
    return test::run_command(dir, GEOTRAJ_EXE, args);
}

class AdjustCli : public ::testing::Test {
protected:
    // The flight unpacked once for all tests.
    // (A failure in SetUpTestSuite would make ctest report the tests as skipped, so it is
    // recorded here and every test fails on it in SetUp.)
    static void SetUpTestSuite() {
        dir_ = new test::TempDir;
        for (const char *name : {"imu-errors", "gnss", "truth"}) {
            const std::string cmd =
                "gzip -dc '" + kData + name + ".txt.gz' >'" + dir_->file(std::string(name) + ".txt") + "'";
            if (std::system(cmd.c_str()) != 0) {
                setup_error_ = "cannot unpack the reference data: " + cmd;
            }
        }
        dir_->write("config.yaml", "arw_deg_per_sqrt_h: 0.003\nvrw_mps_per_sqrt_h: 0.02\nsensor_errors: bias\n");
    }
    void SetUp() override { ASSERT_TRUE(setup_error_.empty()) << setup_error_; }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static std::string file(const std::string &name) { return dir_->file(name); }
    static const test::TempDir &dir() { return *dir_; }

private:
    static test::TempDir *dir_;
    static std::string setup_error_;
};

test::TempDir *AdjustCli::dir_ = nullptr;
std::string AdjustCli::setup_error_;

// Position RMS (3D, m) of the CSV rows against the truth at the same times, computed here from
// the printed CSV as a check of the client's own comparison.
double csv_position_rms(const std::vector<std::string> &csv, const std::vector<nav::NavState> &truth) {
    double sum_sq = 0.0;
    int n = 0;
    std::size_t j = 0;
    for (std::size_t i = 1; i < csv.size(); ++i) {
        double utime = 0, week = 0, sow = 0, lat = 0, lon = 0, h = 0;
        if (std::sscanf(csv[i].c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &utime, &week, &sow, &lat, &lon, &h) != 6) {
            ADD_FAILURE() << "bad CSV row " << i << ": " << csv[i];
            return NAN;
        }
        const auto t = static_cast<int64_t>(utime);
        while (j < truth.size() && truth[j].utime < t) {
            ++j;
        }
        if (j == truth.size() || truth[j].utime != t) {
            continue;
        }
        const nav::Geodetic &p = truth[j].pos;
        const nav::Radii r = nav::radii(p.lat_rad);
        const double dn = (lat * kDeg - p.lat_rad) * (r.M_m + p.h_m);
        const double de = (lon * kDeg - p.lon_rad) * (r.N_m + p.h_m) * std::cos(p.lat_rad);
        const double dd = p.h_m - h;
        sum_sq += dn * dn + de * de + dd * dd;
        ++n;
    }
    return n > 0 ? std::sqrt(sum_sq / n) : NAN;
}

TEST_F(AdjustCli, GnssInsSimFlightAgainstTruth) {
    const test::TempDir out_dir;
    const std::string csv_path = out_dir.file("traj.csv");
    const ProcessRun r = run_geotraj(
        out_dir, "adjust --imu '" + file("imu-errors.txt") + "' --gnss '" + file("gnss.txt") + "' --config '" +
                     file("config.yaml") + "' --out '" + csv_path + "' --truth '" + file("truth.txt") + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, ""); // progress only with --verbose
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const nlohmann::json &t = j.at("truth");
    const double pos_rms = t.at("pos_rms_3d_m").get<double>();
    const double yaw_rms = t.at("rpy_rms_deg")[2].get<double>();
    std::printf("dev-southern-ew: %d iterations, converged %d, sigma0 %.3f, global test %s, %d of %d DGPS rejected\n",
                j.at("iterations").get<int>(), j.at("converged").get<bool>(), j.at("sigma0").get<double>(),
                j.at("global_test").at("passed").get<bool>() ? "passed" : "failed",
                j.at("dgps").at("rejected").get<int>(), j.at("dgps").at("epochs").get<int>());
    std::printf("  position rms N/E/D %.4f %.4f %.4f m (3D %.4f m), max %.4f %.4f %.4f m\n",
                t["pos_rms_ned_m"][0].get<double>(), t["pos_rms_ned_m"][1].get<double>(),
                t["pos_rms_ned_m"][2].get<double>(), pos_rms, t["pos_max_ned_m"][0].get<double>(),
                t["pos_max_ned_m"][1].get<double>(), t["pos_max_ned_m"][2].get<double>());
    std::printf("  velocity rms N/E/D %.5f %.5f %.5f m/s\n", t["vel_rms_ned_mps"][0].get<double>(),
                t["vel_rms_ned_mps"][1].get<double>(), t["vel_rms_ned_mps"][2].get<double>());
    std::printf("  attitude rms roll/pitch/yaw %.5f %.5f %.5f deg, max %.5f %.5f %.5f deg\n",
                t["rpy_rms_deg"][0].get<double>(), t["rpy_rms_deg"][1].get<double>(), yaw_rms,
                t["rpy_max_deg"][0].get<double>(), t["rpy_max_deg"][1].get<double>(),
                t["rpy_max_deg"][2].get<double>());
    for (const auto &p : j.at("parameters")) {
        std::printf("  %-13s %+9.4f +- %.4f %s\n", p.at("name").get<std::string>().c_str(),
                    p.at("display_value").get<double>(), p.at("display_std").get<double>(),
                    p.at("display_unit").get<std::string>().c_str());
    }
    std::printf("  time %.2f s (mechanization %.2f s, solve %.3f s)\n", j["time_s"]["processing"].get<double>(),
                j["time_s"]["mechanization"].get<double>(), j["time_s"]["solve"].get<double>());

    EXPECT_TRUE(j.at("converged").get<bool>());
    EXPECT_LT(pos_rms, 0.10);
    EXPECT_LT(yaw_rms, 0.05);
    EXPECT_EQ(j.at("parameters").size(), 6u); // sensor_errors: bias
    EXPECT_TRUE(j.at("arc_biases").is_array());

    // One row per IMU sample plus the initial epoch (the start of the first IMU interval, t = 0).
    const std::vector<std::string> csv = read_lines(csv_path);
    const std::size_t imu_rows = read_lines(file("imu-errors.txt")).size();
    ASSERT_EQ(imu_rows, 50800u);
    ASSERT_EQ(csv.size(), 1 + imu_rows + 1);
    EXPECT_EQ(csv.front().substr(0, 24), "utime_us,gps_week,gps_so");
    EXPECT_EQ(csv[1].substr(0, 13), "0,0,0.000000,");
    EXPECT_EQ(csv.back().substr(0, 22), "508000000,0,508.000000");
    EXPECT_EQ(j.at("trajectory_epochs").get<std::size_t>(), imu_rows + 1);
    EXPECT_EQ(t.at("epochs").get<int>(), 50801); // every truth row lies within the solution

    const std::vector<nav::NavState> truth = client::read_truth_nav(file("truth.txt"), std::nullopt);
    EXPECT_NEAR(csv_position_rms(csv, truth), pos_rms, 1e-4);
}

// The first 250 s (lead-in, line 1 and the first turn; a straight line alone leaves the heading
// unobservable) with the default arcs: the text summary, the truth table, progress on stderr.
// The same flight as a real logger might write it: two dropouts (0.5 s and 50 ms) and 20 rows
// written twice. The reader drops the duplicates, the engine bridges the gaps, the accuracy
// stays within 10 % of the clean file's, and the summary says what was done.
TEST_F(AdjustCli, DropoutsAndDuplicatesGiveTheCleanAccuracy) {
    const test::TempDir out_dir;
    const std::vector<std::string> rows = read_lines(file("imu-errors.txt"));
    ASSERT_EQ(rows.size(), 50800u);
    {
        std::ofstream f(out_dir.file("imu-corrupted.txt"));
        for (std::size_t i = 0; i < rows.size(); ++i) {
            if ((i >= 20000 && i < 20050) || (i >= 35000 && i < 35005)) {
                continue; // 0.5 s and 50 ms lost at 100 Hz
            }
            f << rows[i] << "\n";
            if (i % 2000 == 500 && i < 40000) {
                f << rows[i] << "\n"; // written twice
            }
        }
    }
    const std::string common =
        " --gnss '" + file("gnss.txt") + "' --config '" + file("config.yaml") + "' --truth '" + file("truth.txt") + "'";
    const ProcessRun clean = run_geotraj(out_dir, "adjust --imu '" + file("imu-errors.txt") + "'" + common + " --json");
    ASSERT_EQ(clean.exit_code, 0) << clean.err;
    const ProcessRun bad =
        run_geotraj(out_dir, "adjust --imu '" + out_dir.file("imu-corrupted.txt") + "'" + common + " --json");
    ASSERT_EQ(bad.exit_code, 0) << bad.err;
    const nlohmann::json jc = nlohmann::json::parse(clean.out), jb = nlohmann::json::parse(bad.out);
    const nlohmann::json &in = jb.at("input").at("imu");
    EXPECT_EQ(in.at("duplicates_dropped"), 20);
    EXPECT_EQ(in.at("gaps"), 2);
    EXPECT_NEAR(in.at("longest_gap_s").get<double>(), 0.5, 1e-9);
    EXPECT_NEAR(in.at("total_gap_s").get<double>(), 0.55, 1e-9);
    EXPECT_EQ(jb.at("imu").at("missing"), 55) << "the engine bridged the 55 lost samples";
    EXPECT_EQ(jb.at("imu").at("gaps").size(), 2u);
    EXPECT_EQ(jb.at("input_figures").at("imu_gaps").at("bridged"), 2);
    EXPECT_EQ(jb.at("input_figures").at("imu_gaps").at("breaks"), 0);
    EXPECT_EQ(jb.at("input_figures").at("dgps_fixes").at("fixed"), jb.at("dgps").at("epochs"));
    EXPECT_EQ(jc.at("input").at("imu").at("duplicates_dropped"), 0);
    EXPECT_TRUE(jb.at("converged").get<bool>());
    const double rms_clean = jc.at("truth").at("pos_rms_3d_m").get<double>();
    const double rms_bad = jb.at("truth").at("pos_rms_3d_m").get<double>();
    std::printf("dev-southern-ew position rms 3D: clean %.4f m, with 2 dropouts and 20 duplicates %.4f m\n", rms_clean,
                rms_bad);
    EXPECT_LT(rms_bad, 1.1 * rms_clean);
    const ProcessRun text = run_geotraj(out_dir, "adjust --imu '" + out_dir.file("imu-corrupted.txt") + "'" + common);
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("imu-corrupted.txt: 50765 rows, nominal interval 0.010000 s; 20 exact duplicates dropped; "
                            "2 gaps (longest 0.500 s, 0.550 s in all) left to the adjustment to bridge\n"),
              std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("55 IMU samples missing, bridged by interpolation\n  IMU gaps: 2 bridged, 0 too long to "
                            "bridge (a new arc after each); longest 0.500 s, 0.550 s in all"),
              std::string::npos)
        << text.out;
}

// The same GNSS fixes as an RTKLIB .pos file (GPS week and time of week, Q = 1) give the same
// solution as the KF-GINS text: the format is told from the header.
TEST_F(AdjustCli, RtklibPosGivesTheSameSolution) {
    const test::TempDir out_dir;
    {
        std::ofstream pos(out_dir.file("gnss.pos"));
        pos << "% program   : RTKLIB ver.2.4.3\n"
               "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp)\n"
               "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)"
               "  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
        for (const std::string &line : read_lines(file("gnss.txt"))) {
            std::istringstream in(line);
            std::string sow, lat, lon, h, sn, se, sd;
            in >> sow >> lat >> lon >> h >> sn >> se >> sd;
            pos << "0 " << sow << " " << lat << " " << lon << " " << h << " 1 20 " << sn << " " << se << " " << sd
                << " 0 0 0 0.0 99.9\n";
        }
    }
    const std::string common = " --config '" + file("config.yaml") + "' --truth '" + file("truth.txt") + "' --json";
    const ProcessRun text = run_geotraj(out_dir, "adjust --imu '" + file("imu-errors.txt") + "' --gnss '" +
                                                     file("gnss.txt") + "'" + common);
    ASSERT_EQ(text.exit_code, 0) << text.err;
    const ProcessRun pos = run_geotraj(out_dir, "adjust --imu '" + file("imu-errors.txt") + "' --gnss '" +
                                                    out_dir.file("gnss.pos") + "'" + common);
    ASSERT_EQ(pos.exit_code, 0) << pos.err;
    const nlohmann::json jt = nlohmann::json::parse(text.out), jp = nlohmann::json::parse(pos.out);
    EXPECT_EQ(jp.at("input").at("gnss").at("format"), "rtklib");
    EXPECT_EQ(jt.at("input").at("gnss").at("format"), "kfgins");
    EXPECT_EQ(jp.at("dgps").at("epochs"), jt.at("dgps").at("epochs"));
    EXPECT_DOUBLE_EQ(jp.at("sigma0").get<double>(), jt.at("sigma0").get<double>());
    EXPECT_DOUBLE_EQ(jp.at("truth").at("pos_rms_3d_m").get<double>(), jt.at("truth").at("pos_rms_3d_m").get<double>());
}

TEST_F(AdjustCli, TextSummaryOnTheFirst250Seconds) {
    const test::TempDir out_dir;
    std::string imu, gnss;
    for (const std::string &line : read_lines(file("imu-errors.txt"))) {
        if (std::stod(line) <= 250.0) {
            imu += line + "\n";
        }
    }
    for (const std::string &line : read_lines(file("gnss.txt"))) {
        if (std::stod(line) <= 250.0) {
            gnss += line + "\n";
        }
    }
    const std::string imu_path = out_dir.write("imu.txt", imu);
    const std::string gnss_path = out_dir.write("gnss.txt", gnss);
    const ProcessRun r =
        run_geotraj(out_dir, "adjust --imu " + imu_path + " --gnss " + gnss_path + " --config " + file("config.yaml") +
                                 " --set max_rejection_rounds=3 --truth " + file("truth.txt") + " --verbose");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::printf("%s", r.out.c_str());
    for (const char *expected : {"iterations: ", "converged: yes", "sigma0: ", "global test", "DGPS residual rms",
                                 "rejected epochs", "gyro_bias_z", "deg/h", "mGal", "processing time", "mechanization",
                                 "accuracy against truth: 25001 epochs", "attitude rms deg"}) {
        EXPECT_NE(r.out.find(expected), std::string::npos) << expected << " missing in\n" << r.out;
    }
    EXPECT_NE(r.err.find("iteration 1"), std::string::npos) << r.err; // --verbose progress on stderr
}

TEST_F(AdjustCli, FailuresSayWhatAndExit1) {
    const test::TempDir d;
    const std::string bad_imu = d.write("imu.txt", "0.01 0 0 0 0 0 -0.098\n0.02 0 0 0 0 0 -0.098\n0.03 0 0 0\n");
    ProcessRun r = run_geotraj(d, "adjust --imu " + bad_imu + " --gnss " + file("gnss.txt"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj adjust: " + bad_imu + ":3: expected 7 numbers, found 4\n");
    EXPECT_EQ(r.out, "");

    const std::string bad_config = d.write("c.yaml", "engine:\n  sensor_error: bias\n");
    r = run_geotraj(d, "adjust --imu " + bad_imu + " --gnss " + file("gnss.txt") + " --config " + bad_config);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind("geotraj adjust: " + bad_config + ":2: unknown setting \"sensor_error\"", 0), 0u) << r.err;

    r = run_geotraj(d, "adjust --imu " + file("imu-errors.txt") + " --gnss " + file("gnss.txt") +
                           " --set max_iterations=0");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj adjust: invalid adjustment settings: max_iterations must be at least 1\n");
    r = run_geotraj(d, "adjust --imu " + file("imu-errors.txt") + " --gnss " + file("gnss.txt") +
                           " --set design_reuse_std=-1");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj adjust: invalid adjustment settings: design_reuse_std must not be negative\n");

    // the engine's own errors: no DGPS fix within the IMU data
    const std::string late_gnss = d.write("gnss.txt", "1000 -33.87 151.21 2000 0.05 0.05 0.08\n");
    const std::string short_imu = d.write("imu2.txt", "0.01 0 0 0 0 0 -0.098\n0.02 0 0 0 0 0 -0.098\n");
    r = run_geotraj(d, "adjust --imu " + short_imu + " --gnss " + late_gnss);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind("geotraj adjust: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

    // the trajectory streams into the CSV as it is made: a run that fails leaves the file it
    // would have replaced as it was, and no part of its own
    const std::string earlier = d.write("trajectory.csv", "an earlier trajectory\n");
    r = run_geotraj(d, "adjust --imu " + short_imu + " --gnss " + late_gnss + " --out " + earlier);
    EXPECT_EQ(r.exit_code, 1);
    std::ifstream kept(earlier);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "an earlier trajectory\n");
    EXPECT_FALSE(std::filesystem::exists(earlier + ".part"));
    // and a path it cannot write fails before the adjustment, with the path in the message
    r = run_geotraj(d, "adjust --imu " + short_imu + " --gnss " + late_gnss + " --out " + d.file("no/such/dir.csv"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj adjust: cannot write " + d.file("no/such/dir.csv") + ": No such file or directory\n");
}

TEST_F(AdjustCli, UsageErrorsExit2AndHelpWorks) {
    const test::TempDir d;
    ProcessRun r = run_geotraj(d, "adjust --imu x.txt");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--gnss is required"), std::string::npos) << r.err;
    r = run_geotraj(d, "");
    EXPECT_EQ(r.exit_code, 2);
    r = run_geotraj(d, "adjust --imu a --gnss b --gps-week notaweek");
    EXPECT_EQ(r.exit_code, 2);
    r = run_geotraj(d, "adjust --help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("--truth"), std::string::npos) << r.out;
    r = run_geotraj(d, "--help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("adjust"), std::string::npos) << r.out;
}

} // namespace
