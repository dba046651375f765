// `geotraj simulate`: the LCM log holds OPEN, every IMU and DGPS message in time order and
// CLOSE, decodable and equal to the KF-GINS files written beside it; `geotraj adjust` on those
// files recovers the simulated flight (one with a turn: on a straight line alone heading is
// not observable, which the engine reports as an error).
#include "tests/support/temp_dir.hpp"

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>
#include <geotraj/mission_t.hpp>
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>

namespace {

int run(const std::string &cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int count_lines(const std::string &path) {
    std::ifstream in(path);
    int n = 0;
    for (std::string line; std::getline(in, line);) {
        ++n;
    }
    return n;
}

TEST(SimulateCli, LogFileHoldsTheFlightInTimeOrder) {
    const geotraj::test::TempDir dir;
    const std::string log_path = dir.file("flight.lcmlog");
    const std::string cmd = std::string(GEOTRAJ_EXE) +
                            " simulate --duration 240 --lines 2 --preset bias-only --seed 7" +
                            " --mission m1 --source P1 --lever-arm 0.1,-0.2,-1.0 --out " + log_path + " --truth " +
                            dir.file("truth.nav") + " --kfgins " + dir.file("kf") + " > " + dir.file("out.txt");
    ASSERT_EQ(run(cmd), 0) << cmd;

    lcm::LogFile log(log_path, "r");
    ASSERT_TRUE(log.good());
    int imu = 0, dgps = 0, events = 0;
    int64_t last_time = 0;
    geotraj::mission_t first, last;
    geotraj::imu_t imu_1000;
    for (const lcm::LogEvent *ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
        EXPECT_GE(ev->timestamp, last_time) << "event " << ev->eventnum;
        last_time = ev->timestamp;
        if (ev->channel == "GEOTRAJ_MISSION") {
            geotraj::mission_t m;
            ASSERT_GT(m.decode(ev->data, 0, ev->datalen), 0);
            (events == 0 ? first : last) = m;
        } else if (ev->channel == "GEOTRAJ_IMU") {
            geotraj::imu_t m;
            ASSERT_GT(m.decode(ev->data, 0, ev->datalen), 0);
            EXPECT_EQ(m.utime, ev->timestamp);
            EXPECT_EQ(m.seq, imu);
            if (imu == 1000) {
                imu_1000 = m;
            }
            ++imu;
        } else if (ev->channel == "GEOTRAJ_DGPS") {
            geotraj::dgps_t m;
            ASSERT_GT(m.decode(ev->data, 0, ev->datalen), 0);
            EXPECT_EQ(m.source, "P1");
            ++dgps;
        } else {
            ADD_FAILURE() << "unexpected channel " << ev->channel;
        }
        ++events;
    }
    EXPECT_EQ(imu, 240 * 200);
    EXPECT_EQ(dgps, 241);
    EXPECT_EQ(events, imu + dgps + 2);
    EXPECT_EQ(first.action, geotraj::mission_t::OPEN);
    EXPECT_EQ(first.mission, "m1");
    EXPECT_EQ(first.source, "P1");
    ASSERT_EQ(first.num_settings, 1);
    EXPECT_EQ(first.setting_keys[0], "lever_arm_m");
    EXPECT_EQ(last.action, geotraj::mission_t::CLOSE);

    // the same sample in the KF-GINS IMU file (printed with 16 significant digits)
    std::ifstream kf(dir.file("kf/imu.txt"));
    std::string line;
    for (int i = 0; i <= 1000; ++i) {
        std::getline(kf, line);
    }
    double sow, v[6];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf %lf", &sow, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]),
              7);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(v[k], imu_1000.dtheta[k], 1e-15 * std::abs(imu_1000.dtheta[k]) + 1e-22);
        EXPECT_NEAR(v[3 + k], imu_1000.dvel[k], 1e-15 * std::abs(imu_1000.dvel[k]) + 1e-22);
    }
    EXPECT_EQ(count_lines(dir.file("truth.nav")), 240 * 200 + 1);
    EXPECT_EQ(count_lines(dir.file("kf/gnss.txt")), 241);

    // the KF-GINS files through the engine: the flight comes back
    const std::string adjust = std::string(GEOTRAJ_EXE) + " adjust --imu " + dir.file("kf/imu.txt") + " --gnss " +
                               dir.file("kf/gnss.txt") + " --gps-week 2400 --set lever_arm_m=0.1,-0.2,-1.0 --truth " +
                               dir.file("truth.nav") + " > " + dir.file("adjust.txt");
    ASSERT_EQ(run(adjust), 0) << adjust;
    std::ifstream out(dir.file("adjust.txt"));
    double rms = -1.0;
    for (std::string l; std::getline(out, l);) {
        std::sscanf(l.c_str(), "  position rms 3D %lf", &rms);
    }
    std::printf("simulate -> adjust: position RMS 3D %.4f m against the simulator's truth\n", rms);
    EXPECT_GT(rms, 0.0);
    EXPECT_LT(rms, 0.05);
}

TEST(SimulateCli, UnknownPresetIsAUsageError) {
    const geotraj::test::TempDir dir;
    const std::string cmd = std::string(GEOTRAJ_EXE) + " simulate --preset consumer --out " + dir.file("x.lcmlog") +
                            " 2> " + dir.file("err.txt");
    EXPECT_EQ(run(cmd), 2);
    std::ifstream err(dir.file("err.txt"));
    const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("--preset"), std::string::npos) << text;
}

} // namespace
