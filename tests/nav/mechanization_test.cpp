// The strapdown mechanization against independent references: a stationary IMU (closed
// form increments) and a flight made by a third-party simulator (gnss-ins-sim).
#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/mechanization.hpp"
#include "tests/nav/nav_error.hpp"
#include "tests/support/text_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace {

using namespace geotraj::nav;
using geotraj::test::nav_error;
using geotraj::test::NavError;
constexpr double kDeg = std::numbers::pi / 180.0;

const char *scheme_name(Scheme s) { return s == Scheme::TwoSample ? "two-sample" : "paper eq. 5-6"; }

// ---- stationary IMU ------------------------------------------------------------------

struct StationaryResult {
    double max_pos_m = 0.0;
    double max_att_rad = 0.0;
    double max_vel_mps = 0.0;
};

// An IMU at rest on the earth senses exactly w_ib^b = C_nb w_ie^n and f^b = -C_nb g^n, so its
// increments are these times dt (no approximation); the mechanization must stay put.
StationaryResult run_stationary(Scheme scheme, const Euler &att, double lat, double h, double rate_hz,
                                double duration_s) {
    NavState truth;
    truth.pos = {lat, 0.3, h};
    truth.q_bn = euler_to_quat(att);
    const Eigen::Matrix3d C_nb = truth.q_bn.toRotationMatrix().transpose();
    ImuSample s;
    s.dt_s = 1.0 / rate_hz;
    s.dtheta_b = C_nb * earth_rate_n(lat) * s.dt_s;
    s.dvel_b = -C_nb * Eigen::Vector3d(0.0, 0.0, normal_gravity(lat, h)) * s.dt_s;

    InsState ins = ins_start(truth);
    StationaryResult r;
    const auto n = static_cast<int64_t>(duration_s * rate_hz);
    for (int64_t k = 1; k <= n; ++k) {
        s.utime = k * static_cast<int64_t>(1e6 / rate_hz);
        mechanize(ins, s, scheme);
        if (k % 100 == 0 || k == n) {
            truth.utime = s.utime;
            const NavError e = nav_error(ins.nav, truth);
            r.max_pos_m = std::max(r.max_pos_m, e.pos_ned_m.norm());
            r.max_vel_mps = std::max(r.max_vel_mps, e.vel_ned_mps.norm());
            r.max_att_rad = std::max(r.max_att_rad, e.att_rad);
        }
    }
    return r;
}

TEST(Mechanization, StationaryOneHourStaysPut) {
    for (Scheme scheme : {Scheme::TwoSample, Scheme::PaperSimpson}) {
        const StationaryResult r = run_stationary(scheme, {0.01, -0.02, 1.2}, 48.78 * kDeg, 300.0, 100.0, 3600.0);
        std::printf("stationary 1 h, 100 Hz, %-14s: max pos %.3g m, vel %.3g m/s, att %.3g rad\n", scheme_name(scheme),
                    r.max_pos_m, r.max_vel_mps, r.max_att_rad);
        if (scheme == Scheme::TwoSample) {
            EXPECT_LT(r.max_pos_m, 1e-3);
            EXPECT_LT(r.max_att_rad, 1e-6);
        }
    }
}

TEST(Mechanization, StationaryAtOtherLatitudesAndAttitudes) {
    for (double lat_deg : {-60.0, 0.0, 75.0}) {
        const StationaryResult r =
            run_stationary(Scheme::TwoSample, {3.0 * kDeg, 10.0 * kDeg, -2.5}, lat_deg * kDeg, 0.0, 200.0, 1200.0);
        EXPECT_LT(r.max_pos_m, 1e-3) << "lat " << lat_deg;
        EXPECT_LT(r.max_att_rad, 1e-6) << "lat " << lat_deg;
    }
}

// ---- gnss-ins-sim dev-southern-ew ---------------------------------------------------

struct GnssInsSim {
    std::vector<std::vector<double>> truth; // t lat lon h vn ve vd roll pitch yaw (deg)
    std::vector<std::vector<double>> imu;   // t dtheta xyz dvel xyz
};

NavState truth_row(const std::vector<double> &r) {
    NavState x;
    x.utime = std::llround(r[0] * 1e6);
    x.pos = {r[1] * kDeg, r[2] * kDeg, r[3]};
    x.vel_n = {r[4], r[5], r[6]};
    x.q_bn = euler_to_quat({r[7] * kDeg, r[8] * kDeg, r[9] * kDeg});
    return x;
}

struct DriftPoint {
    double t_s;
    double pos_m;
    double att_deg;
};

// Free-inertial run from the true initial state; the position error at the requested
// times and the largest attitude error over the flight.
std::vector<DriftPoint> free_inertial(const GnssInsSim &d, Scheme scheme, const Eigen::Vector3d &gyro_bias_radps,
                                      const Eigen::Vector3d &accel_bias_mps2, double *max_att_deg) {
    InsState ins = ins_start(truth_row(d.truth[0]));
    std::vector<DriftPoint> out;
    *max_att_deg = 0.0;
    ImuErrors bias;
    bias.gyro_bias_radps = gyro_bias_radps;
    bias.accel_bias_mps2 = accel_bias_mps2;
    for (std::size_t k = 0; k < d.imu.size(); ++k) {
        const auto &r = d.imu[k];
        ImuSample s;
        s.utime = std::llround(r[0] * 1e6);
        s.dt_s = 0.01;
        s.dtheta_b = {r[1], r[2], r[3]};
        s.dvel_b = {r[4], r[5], r[6]};
        mechanize(ins, s, bias, scheme);
        const NavState truth = truth_row(d.truth[k + 1]); // truth row k+1 is the end of IMU row k
        const NavError e = nav_error(ins.nav, truth);
        *max_att_deg = std::max(*max_att_deg, e.att_rad / kDeg);
        const long centi = std::lround(r[0] * 100.0);
        if (centi == 6000 || centi == 30000 || k + 1 == d.imu.size()) {
            out.push_back({r[0], e.pos_ned_m.norm(), e.att_rad / kDeg});
        }
    }
    return out;
}

class GnssInsSimFlight : public ::testing::Test {
protected:
    // A failure in SetUpTestSuite would make ctest report the tests as skipped: missing data
    // is recorded here and fails every test in SetUp.
    static void SetUpTestSuite() {
        try {
            const std::string dir = geotraj::test::shared_data("gnss-ins-sim/dev-southern-ew/");
            data_ = new GnssInsSim;
            data_->truth = geotraj::test::read_numeric_table(dir + "truth.txt.gz");
            data_->imu = geotraj::test::read_numeric_table(dir + "imu-perfect.txt.gz");
            errors_ =
                new std::vector<std::vector<double>>(geotraj::test::read_numeric_table(dir + "imu-errors.txt.gz"));
        } catch (const std::exception &e) {
            setup_error_ = e.what();
        }
    }
    static void TearDownTestSuite() {
        delete data_;
        delete errors_;
    }
    void SetUp() override { ASSERT_TRUE(setup_error_.empty()) << setup_error_; }
    static GnssInsSim *data_;
    static std::vector<std::vector<double>> *errors_;
    static std::string setup_error_;
};
GnssInsSim *GnssInsSimFlight::data_ = nullptr;
std::vector<std::vector<double>> *GnssInsSimFlight::errors_ = nullptr;
std::string GnssInsSimFlight::setup_error_;

TEST_F(GnssInsSimFlight, PerfectImuDriftWithinBounds) {
    ASSERT_EQ(data_->imu.size(), 50800u);
    ASSERT_EQ(data_->truth.size(), 50801u);
    for (Scheme scheme : {Scheme::TwoSample, Scheme::PaperSimpson}) {
        double max_att_deg = 0.0;
        const auto pts = free_inertial(*data_, scheme, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), &max_att_deg);
        ASSERT_EQ(pts.size(), 3u);
        std::printf("gnss-ins-sim imu-perfect, %-14s: pos err %.3g m @60 s, %.3g m @300 s, %.3g m @%.0f s; "
                    "max att err %.3g deg\n",
                    scheme_name(scheme), pts[0].pos_m, pts[1].pos_m, pts[2].pos_m, pts[2].t_s, max_att_deg);
        if (scheme == Scheme::TwoSample) {
            EXPECT_LT(pts[0].pos_m, 1e-3);
            EXPECT_LT(pts[1].pos_m, 0.10);
            EXPECT_LT(pts[2].pos_m, 0.5);
            EXPECT_LT(max_att_deg, 1e-4);
        }
    }
}

TEST_F(GnssInsSimFlight, ErrorImuWithDocumentedBiasesRemoved) {
    GnssInsSim d;
    d.truth = data_->truth;
    d.imu = *errors_;
    // the biases documented in the data set's README
    const Eigen::Vector3d b_g(-1.45444104332861e-06, 2.90888208665722e-06, -9.69627362219072e-07);
    const Eigen::Vector3d b_a(-0.0002941995, 0.000588399, -0.000196133);
    double max_att_deg = 0.0;
    const auto pts = free_inertial(d, Scheme::TwoSample, b_g, b_a, &max_att_deg);
    std::printf("gnss-ins-sim imu-errors minus biases: pos err %.3g m @60 s, %.3g m @300 s, %.3g m @end\n",
                pts[0].pos_m, pts[1].pos_m, pts[2].pos_m);
    EXPECT_LT(pts[0].pos_m, 0.3);
}

} // namespace
