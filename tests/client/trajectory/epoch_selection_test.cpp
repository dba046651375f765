// Thinning the exported epochs: the epoch nearest to each multiple of 1/HZ, and the
// power-of-two decimation of the map tracks.
#include "client/trajectory/body_motion.hpp"
#include "client/trajectory/epoch_selection.hpp"
#include "service/nav/attitude.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace geotraj::client {
namespace {

// The selected epochs of a series, each with its stored neighbours.
std::vector<int64_t> select(const std::vector<int64_t> &t, double rate_hz) {
    const RateSelector rate(rate_hz);
    std::vector<int64_t> out;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const std::optional<int64_t> prev = i > 0 ? std::optional(t[i - 1]) : std::nullopt;
        const std::optional<int64_t> next = i + 1 < t.size() ? std::optional(t[i + 1]) : std::nullopt;
        if (rate.selects(t[i], prev, next)) {
            out.push_back(t[i]);
        }
    }
    return out;
}

TEST(RateSelector, NearestEpochToEachMultiple) {
    // epochs every 3 ms from 1 ms: 1, 4, 7, ..., 997 ms; at 100 Hz the nearest to 0, 10, ..., 1000 ms
    // (997 ms is within half a period of 1000 ms)
    std::vector<int64_t> t;
    for (int64_t us = 1000; us < 1'000'000; us += 3000) {
        t.push_back(us);
    }
    const std::vector<int64_t> got = select(t, 100.0);
    ASSERT_EQ(got.size(), 101U);
    for (std::size_t k = 0; k < got.size(); ++k) {
        const int64_t g = static_cast<int64_t>(k) * 10'000;
        // the nearest of the epochs (ties cannot happen: 3 ms steps, 1 ms offset)
        int64_t best = t.front();
        for (const int64_t x : t) {
            if (std::abs(x - g) < std::abs(best - g)) {
                best = x;
            }
        }
        EXPECT_EQ(got[k], best) << "multiple " << k;
    }
}

TEST(RateSelector, TiesGoToTheLaterEpochAndGapsSelectNothing) {
    // 250 Hz: the multiple 12 ms lies halfway between 11 and 13 ms and goes to the later one;
    // 8 and 16 ms are more than half a period (2 ms) from both
    EXPECT_EQ(select({11'000, 13'000}, 250.0), (std::vector<int64_t>{13'000}));
    // a gap of 10 s at 1 Hz: the nine multiples inside it are far from both epochs, which are
    // written once each
    EXPECT_EQ(select({0, 10'000'000}, 1.0), (std::vector<int64_t>{0, 10'000'000}));
    EXPECT_THROW(RateSelector(0.0), std::invalid_argument);
}

TEST(TrackThinner, EveryPowerOfTwoPlusTheLast) {
    TrackThinner<int> thin(100);
    for (int i = 0; i < 1001; ++i) {
        thin.add(i);
    }
    EXPECT_EQ(thin.stride(), 16U); // 1001 / 8 > 100 >= ceil(1001 / 16) = 63
    const std::vector<int> p = thin.points();
    ASSERT_EQ(p.size(), 63U + 1U);
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
        EXPECT_EQ(p[k], static_cast<int>(16 * k));
    }
    EXPECT_EQ(p.back(), 1000);

    TrackThinner<int> few(100);
    for (int i = 0; i < 100; ++i) {
        few.add(i);
    }
    EXPECT_EQ(few.points().size(), 100U); // no thinning needed
    EXPECT_EQ(few.points().back(), 99);
}

TEST(BodyMotion, ConstantRatesAndAcceleration) {
    // turning at a constant body rate w about an axis, accelerating along north
    const Eigen::Vector3d w_b(0.01, -0.02, 0.1);
    const Eigen::Vector3d acc_n(1.0, -0.5, 0.2);
    const Eigen::Quaterniond q0 = nav::euler_to_quat({0.1, -0.05, 2.0});
    std::vector<storage::TrajectoryEpochRow> e(3);
    for (int i = 0; i < 3; ++i) {
        const double t = 0.005 * i;
        const Eigen::Quaterniond q = q0 * nav::rotvec_to_quat(w_b * t); // C_b^n(t) = C_b^n(0) exp([w x] t)
        const nav::Euler rpy = nav::quat_to_euler(q);
        auto &r = e[static_cast<std::size_t>(i)];
        r.utime = 5000 * i;
        r.rpy_rad = {rpy.roll_rad, rpy.pitch_rad, rpy.yaw_rad};
        const Eigen::Vector3d v = Eigen::Vector3d(50, 10, 0) + acc_n * t;
        r.vel_ned_mps = {v.x(), v.y(), v.z()};
    }
    const BodyMotion m = body_motion(&e[0], e[1], &e[2]);
    const Eigen::Quaterniond q1 = nav::euler_to_quat({e[1].rpy_rad[0], e[1].rpy_rad[1], e[1].rpy_rad[2]});
    EXPECT_LT((m.rate_nb_b_radps - w_b).norm(), 1e-10);
    EXPECT_LT((m.accel_b_mps2 - q1.conjugate() * acc_n).norm(), 1e-9);
    // one-sided at the ends; a lone epoch has no motion
    EXPECT_LT((body_motion(nullptr, e[0], &e[1]).rate_nb_b_radps - w_b).norm(), 1e-10);
    EXPECT_EQ(body_motion(nullptr, e[0], nullptr).rate_nb_b_radps, Eigen::Vector3d::Zero());
}

} // namespace
} // namespace geotraj::client
