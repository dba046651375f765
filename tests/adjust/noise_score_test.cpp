// The noise model's score (noise_score in noise_estimation.hpp: one backward pass of the
// disturbance smoother over the filter's innovations) against central differences of the
// filter's log-likelihood itself, on nodes of the error model over a manoeuvring flight: DGPS
// positions, position-and-velocity fixes, a float fix, a zero-velocity update, a rejected fix,
// a join and a break. Fisher's identity makes the score the likelihood's gradient for any data
// and any model, so the two must agree to the differences' own error.
#include "service/adjust/error_dynamics.hpp"
#include "service/adjust/noise_estimation.hpp"
#include "service/adjust/smoother_nodes.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace geotraj::adjust;

constexpr double kTauS = 60.0;

// The error model over one second (ten 0.1-s steps) of a banked, climbing turn whose heading
// and specific force change from node to node; in the nodes' scaled units (state_units).
struct Interval {
    ErrorMatrix Phi = ErrorMatrix::Identity();
    std::array<ErrorMatrix, kNoiseGroups> Q{};
};

Interval model_interval(int node) {
    NominalStep s;
    s.h_s = 0.1;
    s.w_ie_n = 7.292115e-5 * Eigen::Vector3d(std::cos(M_PI / 4), 0.0, -std::sin(M_PI / 4));
    s.w_en_n = Eigen::Vector3d(1e-5, -2e-5, 1e-5);
    Interval out;
    for (ErrorMatrix &q : out.Q) {
        q.setZero();
    }
    for (int i = 0; i < 10; ++i) {
        const double t = node + 0.1 * i;
        s.C_bn =
            (Eigen::AngleAxisd(0.2 * t, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(0.3 * std::sin(0.3 * t), Eigen::Vector3d::UnitX()))
                .toRotationMatrix();
        s.f_b = Eigen::Vector3d(0.4 + 0.5 * std::sin(t), -1.2, -10.1);
        s.f_n = s.C_bn * s.f_b;
        s.w_ib_b = Eigen::Vector3d(0.01, -0.02, 0.2);
        const ErrorTransition e = error_transition(s, kTauS);
        out.Phi = e.Phi * out.Phi;
        for (int g = 0; g < kNoiseGroups; ++g) {
            NoiseDensities unit{}; // group g alone, per unit density
            unit[g] = 1.0;
            out.Q[g] = e.Phi * out.Q[g] * e.Phi.transpose() + process_noise(e.Q, unit);
        }
    }
    const ErrorVector u = state_units();
    out.Phi = u.cwiseInverse().asDiagonal() * out.Phi * u.asDiagonal();
    for (ErrorMatrix &q : out.Q) {
        q = u.cwiseInverse().asDiagonal() * q * u.cwiseInverse().asDiagonal();
    }
    return out;
}

Observation fix(std::mt19937 &gen, int dim, bool fixed) {
    std::normal_distribution<double> n(0.0, 1.0);
    Observation o;
    o.dim = dim;
    o.fixed = fixed;
    o.H.block<3, 3>(0, 0).setIdentity();                                       // position, m
    o.H.block<3, 3>(0, 6) = 0.8 * Eigen::Matrix3d::Random() * 1e-5;            // lever arm x attitude
    o.H.block<3, 3>(0, kDgpsErrorStates) = 1e-2 * Eigen::Matrix3d::Identity(); // DGPS errors, cm
    o.var.head<3>() << 0.02 * 0.02, 0.02 * 0.02, 0.04 * 0.04;
    if (dim == 6) {
        o.H.block<3, 3>(3, 3) = 1e-2 * Eigen::Matrix3d::Identity(); // velocity, cm/s
        o.var.tail<3>().setConstant(0.01 * 0.01);
    }
    for (int i = 0; i < dim; ++i) {
        o.y[i] = 3.0 * std::sqrt(o.var[i]) * n(gen);
    }
    return o;
}

Observation zero_velocity() {
    Observation o;
    o.zero_velocity = true;
    o.H.block<3, 3>(0, 3) = 1e-2 * Eigen::Matrix3d::Identity();
    o.y.head<3>() << 0.01, -0.02, 0.005;
    o.var.head<3>().setConstant(0.005 * 0.005);
    return o;
}

struct Flight {
    std::vector<Node> nodes;
    FilterSettings settings;
};

Flight flight() {
    std::mt19937 gen(11);
    Flight f;
    for (int k = 0; k < 40; ++k) {
        Node n;
        n.kind = k == 0 ? NodeKind::Start : k == 17 ? NodeKind::Join : k == 28 ? NodeKind::Break : NodeKind::Step;
        n.utime = int64_t{1'000'000} * k;
        if (k > 0) {
            const Interval i = model_interval(k);
            n.Phi = i.Phi;
            if (n.kind == NodeKind::Step) {
                for (int g = kVrw; g <= kGyroBiasWalk; ++g) {
                    n.Q.imu[g] = i.Q[g].topLeftCorner<kDrivenStates, kDrivenStates>();
                }
                n.Q.dgps[0] = i.Q[kDgpsHorizontalWalk].bottomRightCorner<3, 3>();
                n.Q.dgps[1] = i.Q[kDgpsVerticalWalk].bottomRightCorner<3, 3>();
            } else if (n.kind == NodeKind::Break) {
                // as NodeBuilder makes one after 20 s without IMU data: fresh navigation states
                // (a prior, no noise group), the biases walking on and the DGPS errors decaying
                // over the gap, both with their groups' densities
                constexpr double gap_s = 20.0;
                n.Phi = ErrorMatrix::Identity();
                n.Phi.topLeftCorner<kSensorErrorStates, kSensorErrorStates>().setZero();
                n.Phi.bottomRightCorner<3, 3>() *= std::exp(-gap_s / kTauS);
                n.Q.fixed.topLeftCorner<kSensorErrorStates, kSensorErrorStates>() =
                    0.5 * Eigen::Matrix<double, kSensorErrorStates, kSensorErrorStates>::Identity();
                for (const int g : {kAccelBiasWalk, kGyroBiasWalk}) {
                    const int b = g == kAccelBiasWalk ? 9 : 12;
                    n.Q.imu[g].block<3, 3>(b, b) = gap_s * i.Q[g].block<3, 3>(b, b).diagonal().asDiagonal();
                }
                n.Q.dgps[0] = gap_s * i.Q[kDgpsHorizontalWalk].bottomRightCorner<3, 3>();
                n.Q.dgps[1] = gap_s * i.Q[kDgpsVerticalWalk].bottomRightCorner<3, 3>();
            }
        }
        if (k < 3) {
            n.obs.push_back(zero_velocity());
        }
        if (k % 5 != 4) { // an outage every fifth second
            n.obs.push_back(fix(gen, k % 3 == 0 ? 6 : 3, k != 9 && k != 10));
        }
        if (k == 21) {
            n.obs.back().rejected = true;
        }
        f.nodes.push_back(std::move(n));
    }
    f.settings.prior_P = ErrorMatrix::Identity();
    f.settings.prior_P.diagonal().segment<12>(kSensorErrorStates).setConstant(4.0);
    f.settings.dgps_tau_s = kTauS;
    // densities whose noise each moves the fixes' innovations by centimetres: an interval's
    // noise in its driven states of about 1 cm/s, 1 mrad, 1 mm/s^2 per second and 0.1 mrad/s
    const std::array<double, 4> units_per_interval{1.0, 100.0, 10.0, 1000.0};
    for (int g = kVrw; g <= kGyroBiasWalk; ++g) {
        const double per_unit = f.nodes[1].Q.imu[g].diagonal().segment<3>(Eigen::Index{3} * (g + 1)).maxCoeff();
        f.settings.q[g] = units_per_interval[g] * units_per_interval[g] / per_unit;
    }
    f.settings.q[kDgpsHorizontalWalk] = 0.3 / f.nodes[1].Q.dgps[0].diagonal().maxCoeff();
    f.settings.q[kDgpsVerticalWalk] = 0.3 / f.nodes[1].Q.dgps[1].diagonal().maxCoeff();
    f.settings.r = {1.3, 0.8, 1.1, 2.0, 1.5, 1.0};
    return f;
}

// ln L with component j of phi = ln theta moved by dphi
double log_likelihood(Flight f, int j, double dphi) {
    if (j < kNoiseGroups) {
        f.settings.q[j] *= std::exp(dphi);
    } else {
        f.settings.r[j - kNoiseGroups] *= std::exp(dphi);
    }
    return filter_nodes(f.nodes, f.settings);
}

TEST(NoiseScore, IsTheGradientOfTheFiltersLogLikelihood) {
    Flight f = flight();
    const NoiseScore s = noise_score(f.nodes, f.settings);
    EXPECT_DOUBLE_EQ(s.log_likelihood, log_likelihood(f, 0, 0.0));
    // central differences at h = 1e-4: truncation h^2/6 f''' and rounding eps |ln L| / h, about
    // 1e-9 of the gradient here
    constexpr double h = 1e-4;
    for (int j = 0; j < kNoiseGroups + kDgpsGroups; ++j) {
        const bool held = j >= kNoiseGroups + kHorizontalNotFixed; // not estimated: no gradient
        const double diff = (log_likelihood(f, j, h) - log_likelihood(f, j, -h)) / (2.0 * h);
        SCOPED_TRACE(j);
        if (held) {
            EXPECT_EQ(s.gradient[j], 0.0);
            continue;
        }
        EXPECT_GT(std::abs(diff), 0.1); // the data say something about every group
        EXPECT_NEAR(s.gradient[j], diff, 1e-7 * (1.0 + std::abs(diff)));
    }
    // the fixed fixes' components per group: horizontal, vertical, velocity
    int64_t horizontal = 0, vertical = 0, velocity = 0;
    for (const Node &n : f.nodes) {
        for (const Observation &o : n.obs) {
            if (o.zero_velocity || !o.fixed || o.rejected) {
                continue;
            }
            horizontal += 2;
            vertical += 1;
            velocity += o.dim == 6 ? 3 : 0;
        }
    }
    EXPECT_EQ(s.r_count[kHorizontal], horizontal);
    EXPECT_EQ(s.r_count[kVertical], vertical);
    EXPECT_EQ(s.r_count[kVelocity], velocity);
}

} // namespace
