// `geotraj export` on a database made through the worker's own code path
// (tests/support/processed_mission.hpp): every format read back and checked field by field
// against the stored trajectory (SBET and smrmsg through the reader that passes on the
// reference files), --from/--to/--rate honoured exactly, and every error case with its
// message and exit code 1.
#include "client/cli/time_arg.hpp"
#include "client/formats/sbet.hpp"
#include "client/formats/trajectory_csv.hpp"
#include "client/trajectory/map_frame.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "tests/support/processed_mission.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace geotraj {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr int64_t kWeekUs = nav::kSecondsPerWeek * nav::kMicrosPerSecond;

int run(const std::string &cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<double> split_numbers(const std::string &line, char sep) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, sep);) {
        v.push_back(std::stod(cell));
    }
    return v;
}

class ExportCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        flight_ = new test::Flight(test::short_survey_flight(150.0, 200.0, 2500.0));
        dir_ = new test::TempDir();
        db_path_ = dir_->file("geotraj.sqlite");
        storage::Database db(db_path_);
        const int64_t mission = test::store_flight(db, "flight-1", "SIM1", *flight_);
        const auto outcomes = test::run_queued_jobs(db);
        ASSERT_EQ(outcomes.size(), 1U);
        ASSERT_TRUE(outcomes[0].ok);
        adjusted_id_ = outcomes[0].solution_id;
        truth_id_ = test::store_truth_solution(db, mission, *flight_);
        test::store_flight(db, "waiting", "SIM2", *flight_);
        storage::SolutionRepo repo(db);
        adjusted_ = new std::vector<storage::TrajectoryEpochRow>(repo.epochs(adjusted_id_));
        truth_ = new std::vector<storage::TrajectoryEpochRow>(repo.epochs(truth_id_));
    }
    static void TearDownTestSuite() {
        delete adjusted_;
        delete truth_;
        delete dir_;
        delete flight_;
    }

    // Runs `geotraj export ARGS --db DB`; stdout and stderr go to out.txt and err.txt.
    int export_cmd(const std::string &args) const {
        const std::string cmd = std::string(GEOTRAJ_EXE) + " export " + args + " --db " + db_path_ + " > " +
                                tmp_.file("out.txt") + " 2> " + tmp_.file("err.txt");
        return run(cmd);
    }
    std::string err() const { return slurp(tmp_.file("err.txt")); }

    // The stored epochs with from <= utime <= to.
    static std::vector<storage::TrajectoryEpochRow> between(const std::vector<storage::TrajectoryEpochRow> &all,
                                                            int64_t from, int64_t to) {
        std::vector<storage::TrajectoryEpochRow> out;
        for (const auto &e : all) {
            if (e.utime >= from && e.utime <= to) {
                out.push_back(e);
            }
        }
        return out;
    }
    static double sow(int64_t utime) { return nav::utime_to_s(utime % kWeekUs); }
    static int week(int64_t utime) { return static_cast<int>(utime / kWeekUs); }

    static test::Flight *flight_;
    static test::TempDir *dir_;
    static std::string db_path_;
    static int64_t adjusted_id_, truth_id_;
    static std::vector<storage::TrajectoryEpochRow> *adjusted_, *truth_;
    test::TempDir tmp_;
};
test::Flight *ExportCli::flight_ = nullptr;
test::TempDir *ExportCli::dir_ = nullptr;
std::string ExportCli::db_path_;
int64_t ExportCli::adjusted_id_ = 0, ExportCli::truth_id_ = 0;
std::vector<storage::TrajectoryEpochRow> *ExportCli::adjusted_ = nullptr, *ExportCli::truth_ = nullptr;

TEST_F(ExportCli, CsvHasTheColumnsOfAdjustAndTheStoredValues) {
    const std::string out = tmp_.file("t.csv");
    ASSERT_EQ(export_cmd("flight-1 --solution " + std::to_string(adjusted_id_) + " --format csv --out " + out), 0)
        << err();
    EXPECT_EQ(err(), "") << "no progress bar when stderr is not a terminal";
    std::ifstream in(out);
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, client::kTrajectoryCsvHeader);
    std::size_t n = 0;
    for (; std::getline(in, line); ++n) {
        ASSERT_LT(n, adjusted_->size());
        const storage::TrajectoryEpochRow &e = (*adjusted_)[n];
        const std::vector<double> v = split_numbers(line, ',');
        ASSERT_EQ(v.size(), 21U) << line;
        EXPECT_EQ(static_cast<int64_t>(v[0]), e.utime);
        EXPECT_EQ(static_cast<int>(v[1]), week(e.utime));
        EXPECT_NEAR(v[2], sow(e.utime), 1e-7);
        EXPECT_NEAR(v[3], e.lat_rad * kRadToDeg, 0.6e-10);
        EXPECT_NEAR(v[4], e.lon_rad * kRadToDeg, 0.6e-10);
        EXPECT_NEAR(v[5], e.h_m, 0.6e-4);
        for (int k = 0; k < 3; ++k) {
            const auto i = static_cast<std::size_t>(k);
            EXPECT_NEAR(v[6 + i], e.vel_ned_mps[i], 0.6e-6);
            EXPECT_NEAR(std::remainder(v[9 + i] - e.rpy_rad[i] * kRadToDeg, 360.0), 0.0, 0.6e-8) << "rpy " << k;
            EXPECT_NEAR(v[12 + i], e.std_pos_ned_m[i], 1e-5 * e.std_pos_ned_m[i]);
            EXPECT_NEAR(v[15 + i], e.std_vel_ned_mps[i], 1e-5 * e.std_vel_ned_mps[i]);
            EXPECT_NEAR(v[18 + i], e.std_rpy_rad[i] * kRadToDeg, 1e-5 * e.std_rpy_rad[i] * kRadToDeg);
        }
    }
    EXPECT_EQ(n, adjusted_->size());
    EXPECT_GT(adjusted_->front().std_pos_ned_m[0], 0.0) << "a real solution, with std";
    EXPECT_EQ(slurp(tmp_.file("out.txt")),
              "solution " + std::to_string(adjusted_id_) + " of mission 'flight-1': 30001 of 30001 epochs from " +
                  "300000.000 s of GPS week 2400 (" + client::format_utc_iso(adjusted_->front().utime) +
                  ") to 300150.000 s of GPS week 2400 (" + client::format_utc_iso(adjusted_->back().utime) + ") -> " +
                  out + "\n");
}

TEST_F(ExportCli, SbetAndSmrmsgReadBackFieldByField) {
    const std::string out = tmp_.file("flight.sbet");
    ASSERT_EQ(export_cmd("flight-1 --solution " + std::to_string(adjusted_id_) + " --format sbet --json --out " + out),
              0)
        << err();
    const nlohmann::json summary = nlohmann::json::parse(slurp(tmp_.file("out.txt")));
    EXPECT_EQ(summary["smrmsg"], tmp_.file("flight.smrmsg"));
    EXPECT_EQ(summary["epochs"], adjusted_->size());
    EXPECT_EQ(summary["solution_id"], adjusted_id_);
    const std::vector<client::SbetRecord> sbet = client::read_sbet(out);
    const std::vector<client::SmrmsgRecord> smrmsg = client::read_smrmsg(tmp_.file("flight.smrmsg"));
    ASSERT_EQ(sbet.size(), adjusted_->size());
    ASSERT_EQ(smrmsg.size(), adjusted_->size());
    constexpr double kRadToArcmin = kRadToDeg * 60.0;
    for (std::size_t i = 0; i < sbet.size(); ++i) {
        const storage::TrajectoryEpochRow &e = (*adjusted_)[i];
        const client::SbetRecord &r = sbet[i];
        ASSERT_NEAR(r.time_sow_s, sow(e.utime), 1e-9) << i;
        EXPECT_EQ(r.lat_rad, e.lat_rad);
        EXPECT_EQ(r.lon_rad, e.lon_rad);
        EXPECT_EQ(r.alt_m, e.h_m);
        EXPECT_EQ(r.vel_x_mps, e.vel_ned_mps[0]); // north
        EXPECT_EQ(r.vel_y_mps, e.vel_ned_mps[1]); // east
        EXPECT_EQ(r.vel_z_mps, e.vel_ned_mps[2]); // down
        EXPECT_EQ(r.roll_rad, e.rpy_rad[0]);
        EXPECT_EQ(r.pitch_rad, e.rpy_rad[1]);
        EXPECT_EQ(r.heading_rad, nav::wrap_pi(e.rpy_rad[2]));
        EXPECT_EQ(r.wander_rad, 0.0);
        const client::SmrmsgRecord &m = smrmsg[i];
        EXPECT_EQ(m.time_sow_s, r.time_sow_s);
        EXPECT_EQ(m.std_north_m, e.std_pos_ned_m[0]);
        EXPECT_EQ(m.std_east_m, e.std_pos_ned_m[1]);
        EXPECT_EQ(m.std_down_m, e.std_pos_ned_m[2]);
        EXPECT_EQ(m.std_vel_north_mps, e.std_vel_ned_mps[0]);
        EXPECT_EQ(m.std_vel_east_mps, e.std_vel_ned_mps[1]);
        EXPECT_EQ(m.std_vel_down_mps, e.std_vel_ned_mps[2]);
        EXPECT_DOUBLE_EQ(m.std_roll_arcmin, e.std_rpy_rad[0] * kRadToArcmin);
        EXPECT_DOUBLE_EQ(m.std_pitch_arcmin, e.std_rpy_rad[1] * kRadToArcmin);
        EXPECT_DOUBLE_EQ(m.std_heading_arcmin, e.std_rpy_rad[2] * kRadToArcmin);
    }
}

TEST_F(ExportCli, SbetBodyAccelerationAndRateMatchTheSimulatorTruth) {
    // the truth solution (the newest good one: no --solution) against the reference trajectory
    const std::string out = tmp_.file("truth.sbet");
    ASSERT_EQ(export_cmd("flight-1 --format sbet --out " + out + " --smrmsg " + tmp_.file("std.bin")), 0) << err();
    const std::vector<client::SbetRecord> sbet = client::read_sbet(out);
    ASSERT_EQ(sbet.size(), truth_->size());
    EXPECT_EQ(client::read_smrmsg(tmp_.file("std.bin")).size(), truth_->size());
    EXPECT_FALSE(std::filesystem::exists(tmp_.file("truth.smrmsg")));
    // Central differences over +-5 ms: error h^2/6 |d^3/dt^3| on the smooth parts; at the ends of
    // the simulator's turn-rate ramps the roll acceleration jumps, and the epoch there gets up
    // to h/4 of the jump. Checked apart: epochs within 10 ms of a segment boundary.
    auto near_boundary = [&](double t_s) {
        for (const sim::FlightSegment &seg : flight_->traj.path().segments) {
            if (std::abs(t_s - seg.t0_s) < 0.0101) {
                return true;
            }
        }
        return false;
    };
    double max_acc = 0.0, max_rate = 0.0, max_acc_err = 0.0, max_rate_err = 0.0, max_rate_err_boundary = 0.0;
    for (std::size_t i = 0; i < sbet.size(); ++i) {
        const double t_s = nav::utime_to_s((*truth_)[i].utime - flight_->imu_config.t0_utime);
        const sim::TrueState x = flight_->traj.at(t_s);
        const Eigen::Vector3d acc_b = x.C_bn.transpose() * x.accel_n;
        const client::SbetRecord &r = sbet[i];
        const Eigen::Vector3d acc(r.acc_x_mps2, r.acc_y_mps2, r.acc_z_mps2);
        const Eigen::Vector3d rate(r.rate_x_radps, r.rate_y_radps, r.rate_z_radps);
        max_acc = std::max(max_acc, acc_b.norm());
        max_rate = std::max(max_rate, x.w_nb_b.norm());
        max_acc_err = std::max(max_acc_err, (acc - acc_b).norm());
        if (i == 0 || i + 1 == sbet.size() || near_boundary(t_s)) { // one-sided at the ends
            max_rate_err_boundary = std::max(max_rate_err_boundary, (rate - x.w_nb_b).norm());
        } else {
            max_rate_err = std::max(max_rate_err, (rate - x.w_nb_b).norm());
        }
    }
    std::printf("SBET body motion against truth: acceleration max %.3f m/s^2, error max %.2e m/s^2; rate max %.4f "
                "rad/s, error max %.2e rad/s (%.2e at the ramp ends)\n",
                max_acc, max_acc_err, max_rate, max_rate_err, max_rate_err_boundary);
    EXPECT_GT(max_acc, 1.0) << "a flight with turns";
    EXPECT_GT(max_rate, 0.01);
    EXPECT_LT(max_acc_err, 1e-4);
    EXPECT_LT(max_rate_err, 1e-6);
    EXPECT_LT(max_rate_err_boundary, 2e-4);
}

TEST_F(ExportCli, GeojsonIsTheThinnedGroundTrack) {
    const std::string out = tmp_.file("track.geojson");
    ASSERT_EQ(export_cmd("flight-1 --solution " + std::to_string(adjusted_id_) +
                         " --format geojson --max-points 1000 --out " + out),
              0)
        << err();
    const nlohmann::json j = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(j["type"], "Feature");
    EXPECT_EQ(j["geometry"]["type"], "LineString");
    EXPECT_EQ(j["properties"]["mission"], "flight-1");
    EXPECT_EQ(j["properties"]["solution_id"], adjusted_id_);
    EXPECT_EQ(j["properties"]["start"]["utime"], adjusted_->front().utime);
    EXPECT_EQ(j["properties"]["end"]["utime"], adjusted_->back().utime);
    EXPECT_EQ(j["properties"]["epochs"], adjusted_->size());
    const auto &coords = j["geometry"]["coordinates"];
    // 30,001 epochs (the start and 150 s at 200 Hz): every 32nd, epochs 0, 32, ..., 29984 (the
    // smallest power of two giving at most 1000 points), plus the last
    const std::size_t stride = 32;
    ASSERT_EQ(adjusted_->size(), 150U * 200U + 1U);
    ASSERT_EQ(coords.size(), 938U + 1U);
    EXPECT_EQ(j["properties"]["points"], coords.size());
    for (std::size_t p = 0; p < coords.size(); ++p) {
        const std::size_t i = p + 1 == coords.size() ? adjusted_->size() - 1 : p * stride;
        const storage::TrajectoryEpochRow &e = (*adjusted_)[i];
        ASSERT_EQ(coords[p].size(), 3U);
        EXPECT_NEAR(coords[p][0].get<double>(), e.lon_rad * kRadToDeg, 0.6e-8) << p; // lon first (RFC 7946)
        EXPECT_NEAR(coords[p][1].get<double>(), e.lat_rad * kRadToDeg, 0.6e-8) << p;
        EXPECT_NEAR(coords[p][2].get<double>(), e.h_m, 0.6e-3) << p;
    }
}

TEST_F(ExportCli, KmlAtOneHertzBetweenUtcTimes) {
    const int64_t t0 = flight_->imu_config.t0_utime; // the flight start; the first epoch is 5 ms later
    // UTC ISO-8601 of GPS t0 + 20 s and + 80 s
    const std::string from_utc = client::format_utc_iso(t0 + 20'000'000);
    const std::string to_utc = client::format_utc_iso(t0 + 80'000'000);
    const std::string out = tmp_.file("track.kml");
    ASSERT_EQ(export_cmd("flight-1 --solution " + std::to_string(adjusted_id_) + " --format kml --rate 1 --from " +
                         from_utc + " --to " + to_utc + " --out " + out),
              0)
        << err();
    const std::string kml = slurp(out);
    EXPECT_NE(kml.find("<kml xmlns=\"http://www.opengis.net/kml/2.2\">"), std::string::npos);
    EXPECT_NE(kml.find("<name>flight-1</name>"), std::string::npos);
    const std::size_t a = kml.find("<coordinates>") + std::string("<coordinates>").size();
    const std::size_t b = kml.find("</coordinates>");
    ASSERT_LT(a, b);
    std::stringstream ss(kml.substr(a, b - a));
    std::vector<std::vector<double>> coords;
    for (std::string tuple; ss >> tuple;) {
        coords.push_back(split_numbers(tuple, ','));
    }
    const client::MapFrame egm96(client::MapFrameSpec{"", "egm96"});
    // t0 is on a whole second: the epochs at t0 + 20, 21, ..., 80 s (--to inclusive)
    ASSERT_EQ(t0 % 1'000'000, 0);
    ASSERT_EQ(coords.size(), 61U);
    for (std::size_t p = 0; p < coords.size(); ++p) {
        const auto it = std::find_if(adjusted_->begin(), adjusted_->end(), [&](const auto &e) {
            return e.utime == t0 + static_cast<int64_t>(20 + p) * 1'000'000;
        });
        ASSERT_NE(it, adjusted_->end());
        ASSERT_EQ(coords[p].size(), 3U);
        EXPECT_NEAR(coords[p][0], it->lon_rad * kRadToDeg, 0.6e-8);
        EXPECT_NEAR(coords[p][1], it->lat_rad * kRadToDeg, 0.6e-8);
        // KML altitudes are above mean sea level: EGM96 (the geoid checked in map_frame_test.cpp)
        EXPECT_NEAR(coords[p][2], egm96.to_map(nav::Geodetic{it->lat_rad, it->lon_rad, it->h_m}).height_m, 0.6e-3);
    }
}

TEST_F(ExportCli, FromToAndRateAreHonouredExactly) {
    const int64_t t0 = flight_->imu_config.t0_utime;
    const int64_t from = t0 + 10'002'500; // between two epochs: the next one is the first
    const int64_t to = t0 + 40'000'000;   // on an epoch: it is the last
    char args[256];
    std::snprintf(args, sizeof args, "--from %.4f --to %.1f --gps-week %d", sow(from), sow(to), week(from));
    const std::string out = tmp_.file("part.csv");
    ASSERT_EQ(
        export_cmd("flight-1 --solution " + std::to_string(adjusted_id_) + " --format csv " + args + " --out " + out),
        0)
        << err();
    const std::vector<storage::TrajectoryEpochRow> expected = between(*adjusted_, from, to);
    ASSERT_EQ(expected.size(), 30U * 200U);
    std::vector<int64_t> got;
    std::ifstream in(out);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        got.push_back(std::stoll(line.substr(0, line.find(','))));
    }
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_EQ(got.front(), t0 + 10'005'000);
    EXPECT_EQ(got.back(), to);
    for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i], expected[i].utime) << i;
    }

    // --rate 10 without --gps-week (the solution's week): exactly the epochs on 100 ms
    const std::string sbet = tmp_.file("part.sbet");
    std::snprintf(args, sizeof args, "--from %.4f --to %.1f", sow(from), sow(to));
    ASSERT_EQ(export_cmd("flight-1 --format sbet --rate 10 " + std::string(args) + " --out " + sbet), 0) << err();
    const std::vector<client::SbetRecord> records = client::read_sbet(sbet);
    ASSERT_EQ(records.size(), 300U); // 10.1, 10.2, ..., 40.0 s
    for (std::size_t i = 0; i < records.size(); ++i) {
        const int64_t utime = t0 + 10'100'000 + static_cast<int64_t>(i) * 100'000;
        ASSERT_NEAR(records[i].time_sow_s, sow(utime), 1e-9) << i;
        const auto &e = *std::find_if(truth_->begin(), truth_->end(), [&](const auto &x) { return x.utime == utime; });
        EXPECT_EQ(records[i].lat_rad, e.lat_rad) << "the stored epoch, not interpolated";
    }

    // --rate 3: the stored epoch nearest to every multiple of 1/3 s (multiples of 1/3 s since
    // the GPS epoch are whole seconds plus 0, 1/3, 2/3)
    const std::string csv3 = tmp_.file("rate3.csv");
    ASSERT_EQ(export_cmd("flight-1 --format csv --rate 3 " + std::string(args) + " --out " + csv3), 0) << err();
    std::vector<int64_t> at3;
    std::ifstream in3(csv3);
    std::getline(in3, line);
    while (std::getline(in3, line)) {
        at3.push_back(std::stoll(line.substr(0, line.find(','))));
    }
    std::vector<int64_t> want3;
    for (int64_t k = (from * 3 + 999'999) / 1'000'000; k * 1'000'000 <= to * 3; ++k) {
        const long double g = static_cast<long double>(k) * 1e6L / 3.0L;             // µs
        const auto nearest = static_cast<int64_t>(std::llround(g / 5000.0L)) * 5000; // epochs every 5 ms
        if (nearest >= from && nearest <= to) {
            want3.push_back(nearest);
        }
    }
    ASSERT_EQ(want3.size(), 90U);
    EXPECT_EQ(at3, want3);
}

TEST_F(ExportCli, ProgressBarOnATerminalOnly) {
    // under script(1) stderr is a pseudo-terminal: the bar is drawn, ending at 100 %
    const std::string out = tmp_.file("t.csv");
    const std::string inner = std::string(GEOTRAJ_EXE) + " export flight-1 --format csv --db " + db_path_ + " --out " +
                              out + " > " + tmp_.file("stdout.txt");
    const std::string cmd = "script -qec '" + inner + "' /dev/null > " + tmp_.file("tty.txt");
    ASSERT_EQ(run(cmd), 0) << cmd;
    const std::string tty = slurp(tmp_.file("tty.txt"));
    const std::string total = std::to_string(truth_->size());
    EXPECT_NE(tty.find("\rexport [########################] 100.0%  " + total + "/" + total + " epochs"),
              std::string::npos)
        << tty;
    EXPECT_EQ(slurp(tmp_.file("stdout.txt")).find('\r'), std::string::npos) << "stdout is not the terminal";
    std::filesystem::remove(out);
    std::filesystem::remove(tmp_.file("stdout.txt"));
    std::filesystem::remove(tmp_.file("tty.txt"));
}

TEST_F(ExportCli, ErrorsAreOneSentenceAndExitCodeOne) {
    const std::string out = tmp_.file("x.out");
    const std::string t0 = std::to_string(sow(flight_->imu_config.t0_utime));
    struct Case {
        std::string args;
        std::string message;
    };
    const std::string sol = " --solution " + std::to_string(adjusted_id_);
    const std::vector<Case> cases = {
        {"flight-1 --format las --out " + out, "unknown format 'las': use csv, sbet, geojson or kml"},
        {"flight-1 --format csv --from 300100 --to 300050" + sol + " --out " + out,
         "--from 300100 (300100.000 s of GPS week 2400 (" + client::format_utc_iso(nav::gps_to_utime(2400, 300100)) +
             ")) is after --to 300050 (300050.000 s of GPS week 2400 (" +
             client::format_utc_iso(nav::gps_to_utime(2400, 300050)) + "))"},
        {"flight-1 --format csv --from 301000 --to 302000" + sol + " --out " + out,
         "no trajectory epochs from 301000.000 s of GPS week 2400 (" +
             client::format_utc_iso(nav::gps_to_utime(2400, 301000)) + ") to 302000.000 s of GPS week 2400 (" +
             client::format_utc_iso(nav::gps_to_utime(2400, 302000)) + "): solution " + std::to_string(adjusted_id_) +
             " of mission 'flight-1' covers 300000.000 s of GPS week 2400 (" +
             client::format_utc_iso(adjusted_->front().utime) + ") to 300150.000 s of GPS week 2400 (" +
             client::format_utc_iso(adjusted_->back().utime) + ")"},
        {"flight-1 --format sbet --out " + tmp_.file("no/such/dir/x.sbet"),
         "cannot write " + tmp_.file("no/such/dir/x.sbet") + ": No such file or directory"},
        {"flight-1 --format kml --out " + tmp_.file("no/such/dir/x.kml"),
         "cannot write " + tmp_.file("no/such/dir/x.kml") + ": No such file or directory"},
        {"flight-1 --format csv --smrmsg " + out + ".smrmsg --out " + out, "--smrmsg goes with --format sbet only"},
        {"flight-9 --format csv --out " + out, "no mission named 'flight-9' in " + db_path_},
        {"waiting --format csv --out " + out, "mission 'waiting' has no solution yet (state: closed)"},
        {"flight-1 --format csv --solution 999 --out " + out, "mission 'flight-1' has no solution 999"},
        {"flight-1 --format csv --from 12:00 --out " + out, ""}, // parse_time_arg's own sentence
    };
    for (const Case &c : cases) {
        EXPECT_EQ(export_cmd(c.args), 1) << c.args;
        const std::string e = err();
        if (c.message.empty()) {
            EXPECT_EQ(e.rfind("geotraj export: bad time '12:00'", 0), 0U) << e;
        } else {
            EXPECT_EQ(e, "geotraj export: " + c.message + "\n") << c.args;
        }
        EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
    }
    // nothing but the two files this test wrote itself
    for (const auto &f : std::filesystem::directory_iterator(tmp_.path())) {
        EXPECT_TRUE(f.path().filename() == "out.txt" || f.path().filename() == "err.txt") << f.path();
    }
    EXPECT_EQ(t0, "300000.000000");
}

} // namespace
} // namespace geotraj
