// The trajectory CSV: the exact header, and values that read back to the printed precision.
#include "client/formats/trajectory_csv.hpp"
#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace geotraj;
constexpr double kDeg = M_PI / 180.0;

std::vector<double> split_numbers(const std::string &line) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
        v.push_back(std::stod(cell));
    }
    return v;
}

adjust::TrajectoryEpoch make_epoch(int64_t utime, double roll_deg, double pitch_deg, double yaw_deg) {
    adjust::TrajectoryEpoch e;
    e.state.utime = utime;
    e.state.pos = {-33.87012345678912 * kDeg, 151.21098765432198 * kDeg, 2000.123456};
    e.state.vel_n = {0.1234567, 69.9876543, -0.0123456};
    e.state.q_bn = nav::euler_to_quat({roll_deg * kDeg, pitch_deg * kDeg, yaw_deg * kDeg});
    e.std_pos_ned_m = {0.0171234, 0.0170123, 0.0201712};
    e.std_vel_ned_mps = {0.00123282, 0.0012127, 0.000629286};
    e.std_rpy_rad = Eigen::Vector3d(0.000297918, 0.000306733, 0.00296754) * kDeg;
    return e;
}

TEST(TrajectoryCsv, HeaderAndValuesReadBack) {
    const test::TempDir dir;
    const int64_t t0 = nav::gps_to_utime(2300, 604799.995);
    const std::vector<adjust::TrajectoryEpoch> traj = {
        make_epoch(t0, 1.23456789, -2.5, 90.12345678),
        make_epoch(t0 + 10000, -15.0, 3.25, -179.5), // crosses into week 2301
        make_epoch(t0 + 20000, 0.0, 0.0, 180.0),
    };
    const std::string path = dir.file("traj.csv");
    client::write_trajectory_csv(path, traj);

    std::ifstream in(path);
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, "utime_us,gps_week,gps_sow,lat_deg,lon_deg,height_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,"
                    "yaw_deg,std_n_m,std_e_m,std_d_m,std_vn_mps,std_ve_mps,std_vd_mps,std_roll_deg,std_pitch_deg,"
                    "std_yaw_deg");
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        rows.push_back(split_numbers(line));
    }
    ASSERT_EQ(rows.size(), 3u);
    const double expected_yaw[] = {90.12345678, -179.5, 180.0};
    const double expected_roll[] = {1.23456789, -15.0, 0.0};
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::vector<double> &r = rows[i];
        const adjust::TrajectoryEpoch &e = traj[i];
        ASSERT_EQ(r.size(), 21u);
        EXPECT_EQ(static_cast<int64_t>(r[0]), e.state.utime);
        EXPECT_EQ(nav::gps_to_utime(static_cast<int>(r[1]), r[2]), e.state.utime);
        EXPECT_NEAR(r[3], e.state.pos.lat_rad / kDeg, 0.51e-10);
        EXPECT_NEAR(r[4], e.state.pos.lon_rad / kDeg, 0.51e-10);
        EXPECT_NEAR(r[5], e.state.pos.h_m, 0.51e-4);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(r[6 + k], e.state.vel_n[k], 0.51e-6);
            EXPECT_NEAR(r[12 + k], e.std_pos_ned_m[k], 1e-6 * e.std_pos_ned_m[k]);
            EXPECT_NEAR(r[15 + k], e.std_vel_ned_mps[k], 1e-6 * e.std_vel_ned_mps[k]);
            EXPECT_NEAR(r[18 + k], e.std_rpy_rad[k] / kDeg, 1e-6 * e.std_rpy_rad[k] / kDeg);
        }
        EXPECT_NEAR(r[9], expected_roll[i], 1e-8);
        EXPECT_NEAR(r[11], expected_yaw[i], 1e-8);
        EXPECT_GT(r[11], -180.0);
        EXPECT_LE(r[11], 180.0);
    }
    EXPECT_NEAR(rows[0][10], -2.5, 1e-8);
    EXPECT_EQ(rows[0][1], 2300);
    EXPECT_EQ(rows[1][1], 2301);
    EXPECT_NEAR(rows[1][2], 0.005, 1e-9);
}

TEST(TrajectoryCsv, YawNearMinus180PrintsAsPlus180) {
    const adjust::TrajectoryEpoch e = make_epoch(0, 0.0, 0.0, -180.0 + 1e-12);
    const std::string row = client::trajectory_csv_row(e);
    const std::vector<double> r = split_numbers(row);
    EXPECT_NEAR(r[11], 180.0, 1e-8) << row;
}

TEST(TrajectoryCsv, UnwritablePath) {
    const test::TempDir dir;
    const std::string path = dir.file("no/such/dir/traj.csv");
    try {
        client::write_trajectory_csv(path, {});
        FAIL() << "no exception";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()), "cannot write " + path + ": No such file or directory");
    }
}

} // namespace
