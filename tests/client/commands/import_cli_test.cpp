// `geotraj import kfgins`: the KF-GINS files `geotraj simulate --kfgins` writes, imported,
// give the same LCM log as the simulation itself (the same samples within the files' printed
// precision, in time order, OPEN first and CLOSE last); bad files fail with the file and
// line and leave no output file.
#include "tests/support/temp_dir.hpp"

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>
#include <geotraj/mission_t.hpp>
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

int run(const std::string &cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string &path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Log {
    std::vector<std::string> channels;
    std::vector<int64_t> times;
    std::vector<geotraj::mission_t> missions;
    std::vector<geotraj::imu_t> imu;
    std::vector<geotraj::dgps_t> dgps;
};

Log read_log(const std::string &path) {
    Log out;
    lcm::LogFile log(path, "r");
    EXPECT_TRUE(log.good()) << path;
    if (!log.good()) {
        return out;
    }
    for (const lcm::LogEvent *ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
        out.channels.push_back(ev->channel);
        out.times.push_back(ev->timestamp);
        if (ev->channel == "GEOTRAJ_MISSION") {
            geotraj::mission_t m;
            EXPECT_GT(m.decode(ev->data, 0, ev->datalen), 0);
            out.missions.push_back(m);
        } else if (ev->channel == "GEOTRAJ_IMU") {
            geotraj::imu_t m;
            EXPECT_GT(m.decode(ev->data, 0, ev->datalen), 0);
            EXPECT_EQ(m.utime, ev->timestamp);
            out.imu.push_back(m);
        } else if (ev->channel == "GEOTRAJ_DGPS") {
            geotraj::dgps_t m;
            EXPECT_GT(m.decode(ev->data, 0, ev->datalen), 0);
            EXPECT_EQ(m.utime, ev->timestamp);
            out.dgps.push_back(m);
        } else {
            ADD_FAILURE() << "unexpected channel " << ev->channel;
        }
    }
    return out;
}

// |a - b| within a relative 1e-15 (16 significant digits printed) or an absolute floor.
void expect_close(double a, double b, double rel, double abs, const char *what, std::size_t i) {
    EXPECT_LE(std::abs(a - b), rel * std::abs(b) + abs) << what << " of sample " << i << ": " << a << " vs " << b;
}

class ImportKfgins : public ::testing::Test {
protected:
    void SetUp() override {
        const std::string cmd = std::string(GEOTRAJ_EXE) +
                                " simulate --duration 120 --lines 1 --preset tactical-mems --seed 3 --mission m1"
                                " --source P1 --out " +
                                dir.file("a.lcmlog") + " --kfgins " + dir.file("kf") + " > " + dir.file("sim.txt");
        ASSERT_EQ(run(cmd), 0) << cmd;
    }
    std::string import_cmd(const std::string &imu, const std::string &gnss, const std::string &out) const {
        return std::string(GEOTRAJ_EXE) + " import kfgins --imu " + imu + " --gnss " + gnss +
               " --gps-week 2400 --mission m1 --source P1 --out " + out + " > " + dir.file("out.txt") + " 2> " +
               dir.file("err.txt");
    }
    const geotraj::test::TempDir dir;
};

TEST_F(ImportKfgins, GivesTheSameSamplesAsTheSimulation) {
    const std::string cmd = import_cmd(dir.file("kf/imu.txt"), dir.file("kf/gnss.txt"), dir.file("b.lcmlog"));
    ASSERT_EQ(run(cmd), 0) << cmd << "\n" << slurp(dir.file("err.txt"));
    EXPECT_EQ(slurp(dir.file("err.txt")), "") << "no progress bar when stderr is not a terminal";
    const Log a = read_log(dir.file("a.lcmlog"));
    const Log b = read_log(dir.file("b.lcmlog"));

    ASSERT_EQ(b.imu.size(), 120u * 200u);
    ASSERT_EQ(b.dgps.size(), 121u);
    ASSERT_EQ(b.imu.size(), a.imu.size());
    ASSERT_EQ(b.dgps.size(), a.dgps.size());
    EXPECT_EQ(b.channels, a.channels) << "the same order of messages";
    EXPECT_EQ(b.times, a.times);
    for (std::size_t i = 1; i < b.times.size(); ++i) {
        ASSERT_GE(b.times[i], b.times[i - 1]) << "event " << i;
    }
    ASSERT_EQ(b.missions.size(), 2u);
    EXPECT_EQ(b.channels.front(), "GEOTRAJ_MISSION");
    EXPECT_EQ(b.channels.back(), "GEOTRAJ_MISSION");
    EXPECT_EQ(b.missions[0].action, geotraj::mission_t::OPEN);
    EXPECT_EQ(b.missions[1].action, geotraj::mission_t::CLOSE);
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(b.missions[k].mission, "m1");
        EXPECT_EQ(b.missions[k].source, "P1");
        EXPECT_EQ(b.missions[k].utime, a.missions[k].utime);
    }
    for (std::size_t i = 0; i < b.imu.size(); ++i) {
        const geotraj::imu_t &x = b.imu[i], &y = a.imu[i];
        ASSERT_EQ(x.utime, y.utime) << i;
        EXPECT_EQ(x.seq, static_cast<int64_t>(i));
        EXPECT_EQ(x.seq, y.seq);
        EXPECT_EQ(x.source, "P1");
        for (int k = 0; k < 3; ++k) { // printed with %.15e: 16 significant digits
            expect_close(x.dtheta[k], y.dtheta[k], 1e-15, 1e-30, "dtheta", i);
            expect_close(x.dvel[k], y.dvel[k], 1e-15, 1e-30, "dvel", i);
        }
        expect_close(x.dt, y.dt, 0.0, 1e-12, "dt", i); // times printed to the microsecond
    }
    for (std::size_t i = 0; i < b.dgps.size(); ++i) {
        const geotraj::dgps_t &x = b.dgps[i], &y = a.dgps[i];
        ASSERT_EQ(x.utime, y.utime) << i;
        EXPECT_EQ(x.seq, y.seq);
        EXPECT_EQ(x.source, "P1");
        expect_close(x.lat_deg, y.lat_deg, 0.0, 0.5e-11 + 1e-13, "lat_deg", i); // %.11f
        expect_close(x.lon_deg, y.lon_deg, 0.0, 0.5e-11 + 1e-13, "lon_deg", i);
        expect_close(x.height_m, y.height_m, 0.0, 0.5e-6 + 1e-9, "height_m", i); // %.6f
        expect_close(x.std_n_m, y.std_n_m, 0.0, 0.5e-4 + 1e-9, "std_n_m", i);    // %.4f
        expect_close(x.std_e_m, y.std_e_m, 0.0, 0.5e-4 + 1e-9, "std_e_m", i);
        expect_close(x.std_d_m, y.std_d_m, 0.0, 0.5e-4 + 1e-9, "std_d_m", i);
        EXPECT_EQ(x.fix_type, geotraj::dgps_t::FIX_FIXED);
        EXPECT_FALSE(x.has_velocity); // 7-column GNSS file
    }
    const std::string out = slurp(dir.file("out.txt"));
    EXPECT_NE(out.find("24000 IMU samples, 121 DGPS fixes, 24123 log events"), std::string::npos) << out;
}

TEST_F(ImportKfgins, GnssVelocityColumnsBecomeTheFixVelocity) {
    const std::string gnss =
        dir.write("gnss13.txt", "300000.0 45.1 7.2 500.0 0.02 0.02 0.05 60.5 -1.25 0.5 0.01 0.01 0.02\n"
                                "300001.0 45.1005 7.2 500.1 0.02 0.02 0.05 60.0 -1.0 0.25 0.01 0.01 0.02\n");
    ASSERT_EQ(run(import_cmd(dir.file("kf/imu.txt"), gnss, dir.file("v.lcmlog"))), 0) << slurp(dir.file("err.txt"));
    const Log v = read_log(dir.file("v.lcmlog"));
    ASSERT_EQ(v.dgps.size(), 2U);
    EXPECT_TRUE(v.dgps[0].has_velocity);
    EXPECT_EQ(v.dgps[0].utime, int64_t{2400} * 604'800'000'000 + 300'000'000'000);
    EXPECT_DOUBLE_EQ(v.dgps[0].lat_deg, 45.1);
    EXPECT_DOUBLE_EQ(v.dgps[1].lat_deg, 45.1005);
    EXPECT_EQ(v.dgps[0].vel_ned[0], 60.5);
    EXPECT_EQ(v.dgps[0].vel_ned[1], -1.25);
    EXPECT_EQ(v.dgps[0].vel_ned[2], 0.5);
    EXPECT_EQ(v.dgps[1].std_vel_ned_mps[2], 0.02);
    EXPECT_EQ(v.dgps[1].seq, 1);
    // the fix at the first IMU sample's start opens the mission
    EXPECT_EQ(v.missions.front().utime, v.dgps[0].utime);
    EXPECT_EQ(v.channels[1], "GEOTRAJ_DGPS");
}

// A logger's dropout and twice-written rows: the duplicates are not imported, the sample after
// the dropout keeps the nominal interval (the recorder and the engine see a gap to bridge, not
// one increment over it), and the import says so.
TEST_F(ImportKfgins, DropoutsAndDuplicatesAreFoundAndReported) {
    std::stringstream in(slurp(dir.file("kf/imu.txt")));
    std::string kept;
    int n = 0;
    int duplicates = 0;
    for (std::string line; std::getline(in, line); ++n) {
        if (n >= 3000 && n < 3100) {
            continue; // 0.5 s lost at 200 Hz
        }
        kept += line + "\n";
        if (n % 1000 == 7) {
            kept += line + "\n";
            ++duplicates;
        }
    }
    const std::string imu = dir.write("gap_imu.txt", kept);
    ASSERT_EQ(run(import_cmd(imu, dir.file("kf/gnss.txt"), dir.file("g.lcmlog"))), 0) << slurp(dir.file("err.txt"));
    const Log a = read_log(dir.file("a.lcmlog"));
    const Log g = read_log(dir.file("g.lcmlog"));
    ASSERT_EQ(g.imu.size(), a.imu.size() - 100);
    EXPECT_EQ(g.imu[3000].utime - g.imu[2999].utime, 505'000);
    EXPECT_NEAR(g.imu[3000].dt, 0.005, 1e-9) << "the increment after the dropout covers one nominal interval";
    const std::string out = slurp(dir.file("out.txt"));
    EXPECT_NE(out.find(imu + ": " + std::to_string(n - 100 + duplicates) + " rows, nominal interval 0.005000 s; " +
                       std::to_string(duplicates) +
                       " exact duplicates dropped; 1 gaps (longest 0.500 s, 0.500 s in all)"),
              std::string::npos)
        << out;
}

TEST_F(ImportKfgins, BadLineIsAnErrorWithItsLineAndNoOutput) {
    std::string imu = slurp(dir.file("kf/imu.txt"));
    std::size_t pos = 0;
    for (int line = 1; line < 1234; ++line) { // the start of line 1234
        pos = imu.find('\n', pos) + 1;
    }
    imu.replace(pos, imu.find(' ', pos) - pos, "300006.17x");
    const std::string bad = dir.write("bad_imu.txt", imu);
    const std::string out = dir.file("out/b.lcmlog");
    std::filesystem::create_directory(dir.file("out"));
    EXPECT_EQ(run(import_cmd(bad, dir.file("kf/gnss.txt"), out)), 1);
    EXPECT_EQ(slurp(dir.file("err.txt")), "geotraj import: " + bad + ":1234: not a number: '300006.17x'\n");
    EXPECT_TRUE(std::filesystem::is_empty(dir.file("out"))) << "no output file, no temporary file";

    // an existing log is left as it was
    dir.write("out/b.lcmlog", "old");
    const std::string gnss = dir.write("bad_gnss.txt", slurp(dir.file("kf/gnss.txt")) + "300200.0 1 2\n");
    EXPECT_EQ(run(import_cmd(dir.file("kf/imu.txt"), gnss, out)), 1);
    EXPECT_EQ(slurp(dir.file("err.txt")),
              "geotraj import: " + gnss + ":122: expected 7 numbers, found 3 (line 1 has 7)\n");
    EXPECT_EQ(slurp(out), "old");
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.file("out")), {}), 1);
}

TEST_F(ImportKfgins, MissingInputAndUnwritableOutputAreErrors) {
    EXPECT_EQ(run(import_cmd(dir.file("none.txt"), dir.file("kf/gnss.txt"), dir.file("b.lcmlog"))), 1);
    EXPECT_EQ(slurp(dir.file("err.txt")),
              "geotraj import: cannot open " + dir.file("none.txt") + ": No such file or directory\n");
    EXPECT_FALSE(std::filesystem::exists(dir.file("b.lcmlog")));

    const std::string out = dir.file("no/such/dir/b.lcmlog");
    EXPECT_EQ(run(import_cmd(dir.file("kf/imu.txt"), dir.file("kf/gnss.txt"), out)), 1);
    EXPECT_EQ(slurp(dir.file("err.txt")), "geotraj import: cannot write " + out + ": No such file or directory\n");
}

TEST_F(ImportKfgins, MissingRequiredOptionIsAUsageError) {
    const std::string cmd = std::string(GEOTRAJ_EXE) + " import kfgins --imu " + dir.file("kf/imu.txt") + " --gnss " +
                            dir.file("kf/gnss.txt") + " --mission m --out " + dir.file("b.lcmlog") + " 2> " +
                            dir.file("err.txt");
    EXPECT_EQ(run(cmd), 2);
    EXPECT_NE(slurp(dir.file("err.txt")).find("--gps-week"), std::string::npos) << slurp(dir.file("err.txt"));
}

} // namespace
