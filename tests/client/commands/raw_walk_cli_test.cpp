// The real walk (../shared/data/real/rtk-walk-0827) from its logger's raw files to a solution
// with geotraj's own options only: the IMU CSV of rates in g and deg/s with millisecond ticks
// placed by the RTKLIB time tag beside it, stale reads and partial lines, the IMU turned in its
// box (imu_axes), the RTKLIB .pos with heights above mean sea level (EGM96). It converges, and
// its trajectory is the one of the data set's converted files (imu.txt, gnss.txt) with the same
// engine settings, to within what the two paths round differently.
#include "client/trajectory/map_frame.hpp"
#include "service/nav/earth.hpp"
#include "tests/support/command_run.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;
const std::string kWalk = std::string(GEOTRAJ_SHARED_DATA) + "/real/rtk-walk-0827/";

// The engine settings of both runs: the MEMS figures of the data set's README (gyro noise
// 0.0038 deg/s/rtHz = ARW 0.23 deg/rt-h, accel 70 ug/rtHz = VRW 0.041 m/s/rt-h) times its
// author's noise factor 4, the bias random walks (7 ug/rtHz, 3.8e-5 deg/s/rtHz) as Gauss-Markov
// biases over an hour (sigma = q sqrt(tau/2): 291 mGal, 5.8 deg/h), priors wide enough for the
// ~600 deg/h gyro bias and the 1.2 % excess of |f|, 10-s arcs (a hand-held MEMS), no outlier
// rejection (the float fixes' heights sit 0.22 m low with the fixes' 1 cm std: the w-test would
// cycle through them), no DGPS velocities (NAV-PVT's lag its positions by 0.13 s; gnss.txt has
// none); the lever arm of the README, held (its test moves it, in the two runs by amounts a few
// mm apart that the comparison of their heights below would take for the inputs'; the test is
// third_party_flights_test.cpp's). The noise model fixed: a KF-GINS GNSS text file has no
// fix quality (its fixes count as fixed) while the .pos file marks 187 float epochs, whose std
// factors an estimated noise model holds apart from the fixed fixes' (noise_model.hpp).
const char *kEngine = "sensor_errors: bias\n"
                      "noise_model: fixed\n"
                      "arc_length_s: 10\n"
                      "arw_deg_per_sqrt_h: 0.92\n"
                      "vrw_mps_per_sqrt_h: 0.164\n"
                      "gyro_bias_instability_deg_per_h: 5.8\n"
                      "accel_bias_instability_mgal: 291\n"
                      "bias_correlation_time_s: 3600\n"
                      "gyro_bias_prior_deg_per_h: 2000\n"
                      "accel_bias_prior_mgal: 20000\n"
                      "max_rejection_rounds: 0\n"
                      "use_dgps_velocity: false\n"
                      "lever_arm_m: [0, -0.05, 0]\n"
                      "check_lever_arm: false\n";

struct Epoch {
    int64_t utime = 0;
    double lat_deg = 0, lon_deg = 0, h_m = 0;
    double rpy_deg[3] = {0, 0, 0};
};

std::vector<Epoch> read_csv(const std::string &path) {
    std::ifstream in(path);
    std::vector<Epoch> out;
    std::string line;
    std::getline(in, line); // header
    while (std::getline(in, line)) {
        Epoch e;
        double utime = 0, week = 0, sow = 0, vn = 0, ve = 0, vd = 0;
        if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &utime, &week, &sow,
                        &e.lat_deg, &e.lon_deg, &e.h_m, &vn, &ve, &vd, &e.rpy_deg[0], &e.rpy_deg[1],
                        &e.rpy_deg[2]) != 12) {
            ADD_FAILURE() << path << ": bad row " << line;
            break;
        }
        e.utime = static_cast<int64_t>(utime);
        out.push_back(e);
    }
    return out;
}

struct Differences {
    double horizontal_rms_m = 0, horizontal_max_m = 0;
    double vertical_mean_m = 0, vertical_rms_m = 0, vertical_max_m = 0; // rms and max about the mean
    double rpy_rms_deg[3] = {0, 0, 0}, rpy_max_deg[3] = {0, 0, 0};
    int64_t time_max_us = 0;
};

// `c` at the times of `at`, interpolated linearly (angles across +-180 deg), for trajectories
// whose epochs are not at the same times.
std::vector<Epoch> at_times_of(const std::vector<Epoch> &c, const std::vector<Epoch> &at) {
    std::vector<Epoch> out;
    std::size_t j = 1;
    for (const Epoch &e : at) {
        while (j + 1 < c.size() && c[j].utime < e.utime) {
            ++j;
        }
        const Epoch &p = c[j - 1], &q = c[j];
        const double w =
            std::clamp(static_cast<double>(e.utime - p.utime) / static_cast<double>(q.utime - p.utime), 0.0, 1.0);
        Epoch r;
        r.utime = e.utime;
        r.lat_deg = p.lat_deg + w * (q.lat_deg - p.lat_deg);
        r.lon_deg = p.lon_deg + w * (q.lon_deg - p.lon_deg);
        r.h_m = p.h_m + w * (q.h_m - p.h_m);
        for (int k = 0; k < 3; ++k) {
            r.rpy_deg[k] = p.rpy_deg[k] + w * std::remainder(q.rpy_deg[k] - p.rpy_deg[k], 360.0);
        }
        out.push_back(r);
    }
    return out;
}

// b minus a, epoch by epoch (both at the IMU samples' times).
Differences differences(const std::vector<Epoch> &a, const std::vector<Epoch> &b) {
    Differences d;
    const std::size_t n = a.size();
    std::vector<double> dh(n);
    for (std::size_t i = 0; i < n; ++i) {
        const nav::Radii r = nav::radii(a[i].lat_deg * kDeg);
        const double dn = (b[i].lat_deg - a[i].lat_deg) * kDeg * r.M_m;
        const double de = (b[i].lon_deg - a[i].lon_deg) * kDeg * r.N_m * std::cos(a[i].lat_deg * kDeg);
        const double hz = std::hypot(dn, de);
        d.horizontal_rms_m += hz * hz;
        d.horizontal_max_m = std::max(d.horizontal_max_m, hz);
        dh[i] = b[i].h_m - a[i].h_m;
        d.vertical_mean_m += dh[i] / static_cast<double>(n);
        for (int k = 0; k < 3; ++k) {
            const double x = std::remainder(b[i].rpy_deg[k] - a[i].rpy_deg[k], 360.0);
            d.rpy_rms_deg[k] += x * x;
            d.rpy_max_deg[k] = std::max(d.rpy_max_deg[k], std::abs(x));
        }
        d.time_max_us = std::max(d.time_max_us, std::abs(b[i].utime - a[i].utime));
    }
    for (const double x : dh) {
        d.vertical_rms_m += (x - d.vertical_mean_m) * (x - d.vertical_mean_m);
        d.vertical_max_m = std::max(d.vertical_max_m, std::abs(x - d.vertical_mean_m));
    }
    const double nn = static_cast<double>(n);
    d.horizontal_rms_m = std::sqrt(d.horizontal_rms_m / nn);
    d.vertical_rms_m = std::sqrt(d.vertical_rms_m / nn);
    for (int k = 0; k < 3; ++k) {
        d.rpy_rms_deg[k] = std::sqrt(d.rpy_rms_deg[k] / nn);
    }
    return d;
}

void print(const char *what, const Differences &d) {
    std::printf("%s: horizontal rms %.2f mm, max %.2f mm; vertical %+.4f m, about it rms %.2f mm, max %.2f mm; "
                "roll/pitch/yaw rms %.4f %.4f %.4f deg, max %.4f %.4f %.4f deg; times within %lld us\n",
                what, d.horizontal_rms_m * 1e3, d.horizontal_max_m * 1e3, d.vertical_mean_m, d.vertical_rms_m * 1e3,
                d.vertical_max_m * 1e3, d.rpy_rms_deg[0], d.rpy_rms_deg[1], d.rpy_rms_deg[2], d.rpy_max_deg[0],
                d.rpy_max_deg[1], d.rpy_max_deg[2], static_cast<long long>(d.time_max_us));
}

nlohmann::json run_json(const test::TempDir &dir, const std::string &args) {
    const test::CommandRun r = test::run_command(dir, GEOTRAJ_EXE, args + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

void print_run(const char *what, const nlohmann::json &j) {
    std::printf("%s: converged %d in %d iterations, sigma0 %.3f, DGPS residual rms N/E/D %.1f %.1f %.1f mm, %.2f s\n",
                what, j.at("converged").get<bool>(), j.at("iterations").get<int>(), j.at("sigma0").get<double>(),
                1e3 * j.at("dgps").at("residual_rms_ned_m")[0].get<double>(),
                1e3 * j.at("dgps").at("residual_rms_ned_m")[1].get<double>(),
                1e3 * j.at("dgps").at("residual_rms_ned_m")[2].get<double>(),
                j.at("time_s").at("processing").get<double>());
}

TEST(RawWalk, FromTheLoggersFilesToTheConvertedFilesSolution) {
    const test::TempDir dir;
    for (const char *name :
         {"raw/imu_1730.csv", "raw/imu_1730.csv.tag", "raw/gnss_1730_sf.pos", "imu.txt", "gnss.txt"}) {
        const std::string file = std::string(name).substr(std::string(name).rfind('/') + 1);
        const std::string cmd = "gzip -dc '" + kWalk + name + ".gz' > '" + dir.file(file) + "'";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
    const std::string config = dir.write("walk.yaml", kEngine);
    const std::string raw_imu = " --imu " + dir.file("imu_1730.csv") +
                                " --imu-format rates --imu-units g,deg/s --imu-columns ax,ay,az,gx,gy,gz,tick_ms";
    const std::string raw_rest = " --gnss " + dir.file("gnss_1730_sf.pos") +
                                 " --gnss-heights egm96 --gps-week 2381 --config " + config +
                                 " --set imu_axes=-y,-x,-z";

    const nlohmann::json converted =
        run_json(dir, "adjust --imu " + dir.file("imu.txt") + " --gnss " + dir.file("gnss.txt") +
                          " --gps-week 2381 --config " + config + " --out " + dir.file("converted.csv"));
    const nlohmann::json raw = run_json(dir, "adjust" + raw_imu + raw_rest + " --out " + dir.file("raw.csv"));
    ASSERT_FALSE(converted.empty() || raw.empty());
    print_run("walk, converted files", converted);
    print_run("walk, raw files", raw);
    EXPECT_TRUE(converted.at("converged").get<bool>());
    EXPECT_TRUE(raw.at("converged").get<bool>());

    // what the readers did, as the README counts it
    const nlohmann::json &in = raw.at("input").at("imu");
    EXPECT_EQ(in.at("rows"), 20455);
    EXPECT_EQ(in.at("partial_lines"), 2);
    EXPECT_EQ(in.at("stale_reads"), 6958);
    EXPECT_EQ(in.at("times_fitted"), 13497);
    EXPECT_EQ(in.at("samples"), 13496);
    EXPECT_EQ(in.at("rates_units"), "g,deg/s");
    EXPECT_EQ(raw.at("input").at("gnss").at("format"), "rtklib");
    EXPECT_EQ(raw.at("dgps").at("epochs"), converted.at("dgps").at("epochs"));

    const std::vector<Epoch> a = read_csv(dir.file("converted.csv")), b = read_csv(dir.file("raw.csv"));
    ASSERT_EQ(a.size(), 13497u);
    ASSERT_EQ(b.size(), a.size());
    const Differences d = differences(a, b);
    print("walk raw minus converted", d);
    // The heights: EGM96 (--gnss-heights egm96) against the receiver's own geoid (gnss.txt's
    // ellipsoidal heights are its hMSL - 21.388 m, README): a constant over the 129-m walk.
    const client::MapFrame egm96(client::MapFrameSpec{"", "egm96"});
    const double N_egm96 = -egm96.to_map({a[0].lat_deg * kDeg, a[0].lon_deg * kDeg, 0.0}).height_m;
    std::printf("  EGM96 geoid height %.3f m, the receiver's -21.388 m: heights differ by %.3f m\n", N_egm96,
                N_egm96 + 21.388);
    EXPECT_NEAR(d.vertical_mean_m, N_egm96 + 21.388, 2e-3);
    // The rest is what the two paths round differently: the .pos has latitude and longitude to
    // 1e-7 deg (+-5.6 mm a fix, gnss.txt 1e-9), heights to 1 mm and times truncated to the ms;
    // imu.txt has times to 10 us (and 13 us off the exact line by the end), the raw path its
    // intervals to the µs. Measured: under 1.1 mm and 0.007 deg.
    EXPECT_LT(d.time_max_us, 15);
    EXPECT_LT(d.horizontal_rms_m, 1.5e-3);
    EXPECT_LT(d.horizontal_max_m, 3e-3);
    EXPECT_LT(d.vertical_rms_m, 1.5e-3);
    EXPECT_LT(d.vertical_max_m, 3e-3);
    EXPECT_LT(std::max(d.rpy_max_deg[0], d.rpy_max_deg[1]), 0.005);
    EXPECT_LT(d.rpy_rms_deg[2], 0.01);
    EXPECT_LT(d.rpy_max_deg[2], 0.02);

    // The sample times as read (--imu-time-fit none): the poll times, late by 0 to 9 ms. The
    // fitted line gives the trajectory of the converted files (whose times the README fitted the
    // same way); the times as read move it away in attitude.
    const nlohmann::json as_read =
        run_json(dir, "adjust" + raw_imu + " --imu-time-fit none" + raw_rest + " --out " + dir.file("as_read.csv"));
    ASSERT_FALSE(as_read.empty());
    print_run("walk, raw files, IMU times as read", as_read);
    const std::vector<Epoch> c = read_csv(dir.file("as_read.csv"));
    ASSERT_EQ(c.size(), b.size());
    const Differences late = differences(b, at_times_of(c, b));
    print("walk IMU times as read minus fitted (at the same times)", late);
    EXPECT_TRUE(as_read.at("converged").get<bool>());
    EXPECT_GT(late.rpy_rms_deg[2], 10.0 * d.rpy_rms_deg[2]);
}

// The raw files' errors are one sentence naming the file, and usage errors exit 2.
TEST(RawWalk, TagAndOptionErrors) {
    const test::TempDir dir;
    const std::string csv = dir.write("imu.csv", "7,1.0\n0,0,1,0,0,0,100\n0,0,1,0,0,0.1,110\n0,0,1");
    test::CommandRun r = test::run_command(dir, GEOTRAJ_EXE,
                                           "adjust --imu " + csv +
                                               " --imu-format rates --imu-columns "
                                               "ax,ay,az,gx,gy,gz,tick_ms --gnss x.pos");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj adjust: " + csv + ": the tick_ms column is placed in time by an RTKLIB time tag, and " +
                         csv + ".tag does not exist (give the tag file with --imu-tag)\n");
    r = test::run_command(dir, GEOTRAJ_EXE, "adjust --imu " + csv + " --imu-units g,deg/s --gnss x.pos");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--imu-units applies to --imu-format rates"), std::string::npos) << r.err;
    r = test::run_command(dir, GEOTRAJ_EXE, "adjust --imu " + csv + " --imu-format rate --gnss x.pos");
    EXPECT_EQ(r.exit_code, 2);
    r = test::run_command(dir, GEOTRAJ_EXE, "adjust --imu " + csv + " --gnss x.pos --set imu_axes=x,y,y");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "geotraj adjust: setting imu_axes=\"x,y,y\": sensor axis y is given twice; each of x, y, z must "
                     "be given once\n");
}

} // namespace
