// Simulated strapdown IMU output along a ReferenceTrajectory: the exact increments
//   dtheta_b(t_k) = integral of w_ib^b over (t_k - dt, t_k],  dvel_b(t_k) = integral of f^b,
// both in the instantaneous body frame (raw increments, as the sensor outputs them, no
// coning/sculling compensation), computed by Gauss-Legendre quadrature split at the path's
// segment boundaries (the integrands are analytic inside a segment, so the rule converges
// to rounding level), then corrupted by the sensor-error model:
//   raw = apply_imu_errors(truth, constant errors + Gauss-Markov bias) + white noise.
#pragma once

#include "service/nav/imu_errors.hpp"
#include "service/nav/imu_sample.hpp"
#include "service/nav/time.hpp"
#include "service/sim/quadrature.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace geotraj::sim {

// Unit conversions for the datasheet units of IMU errors (to SI).
inline constexpr double kRadpsPerDegph = kDegToRad / 3600.0;           // deg/h -> rad/s
inline constexpr double kRadPerSqrtsPerDegPerSqrth = kDegToRad / 60.0; // deg/sqrt(h) -> rad/sqrt(s)
inline constexpr double kMpsPerSqrtsPerMpsPerSqrth = 1.0 / 60.0;       // m/s/sqrt(h) -> m/s/sqrt(s)
inline constexpr double kMps2PerMilliGal = 1e-5;                       // mGal -> m/s^2
inline constexpr double kPerPpm = 1e-6;                                // ppm -> 1

// Default start of simulated data: GPS week 2400, 300000 s of week (7 January 2026),
// the value of gps_to_utime(2400, 300000.0).
inline constexpr int64_t kDefaultSimT0Utime = (2400 * nav::kSecondsPerWeek + 300'000) * nav::kMicrosPerSecond;

struct ImuSimConfig {
    double rate_hz = 200.0;                // sample rate; 1e6/rate_hz must be a whole number of µs
    int64_t t0_utime = kDefaultSimT0Utime; // utime of the flight start t = 0
    uint64_t seed = 1;                     // all draws come from this seed (sim_random.hpp)
    int quadrature_points = 4;             // Gauss-Legendre points per piece of an interval

    // Constant (turn-on) errors, drawn per axis from N(0, std) unless `errors` is given.
    double accel_bias_std_mps2 = 0.0;
    double gyro_bias_std_radps = 0.0;
    double accel_scale_std = 0.0; // dimensionless (1 ppm = 1e-6)
    double gyro_scale_std = 0.0;
    std::optional<nav::ImuErrors> errors; // explicit constant errors (incl. g-sensitivity), no draws

    // Bias instability: per axis a first-order Gauss-Markov process with stationary std sigma
    // and correlation time tau, b_{k+1} = exp(-dt/tau) b_k + sigma sqrt(1 - exp(-2 dt/tau)) w_k:
    // the exact discretization of db/dt = -b/tau + sqrt(2 sigma^2/tau) w(t), whose transition is
    // exp(-dt/tau) and whose process noise keeps the variance at sigma^2; started from N(0, sigma^2).
    // The bias of sample k is held constant over its interval.
    double accel_bias_gm_sigma_mps2 = 0.0;
    double gyro_bias_gm_sigma_radps = 0.0;
    double accel_bias_gm_tau_s = 3600.0;
    double gyro_bias_gm_tau_s = 3600.0;

    // White noise on the increments: std ARW sqrt(dt) (rad) and VRW sqrt(dt) (m/s) per sample.
    double gyro_arw_rad_per_sqrts = 0.0;
    double accel_vrw_mps_per_sqrts = 0.0;

    bool record_gm_history = false; // keep the Gauss-Markov bias of every sample
};

// The errors the simulator actually realized.
struct ImuSimReport {
    nav::ImuErrors errors; // the constant errors (drawn or given)
    int64_t samples = 0;
    double dt_s = 0.0;
    // The Gauss-Markov bias part (add errors.*_bias for the total bias) over the first and
    // the last sample, and, if recorded, over every sample.
    Eigen::Vector3d accel_gm_first_mps2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_gm_last_mps2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_gm_first_radps = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_gm_last_radps = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> accel_gm_mps2;
    std::vector<Eigen::Vector3d> gyro_gm_radps;
};

struct ImuSimResult {
    std::vector<nav::ImuSample> samples; // sample k = 1..K ends at t_k = k dt; utime = t0_utime + round(t_k 1e6)
    ImuSimReport report;
};

// Presets (error fields only; rate, start time and seed keep their defaults):
//  "navigation"    ARW 0.003 deg/sqrt(h), VRW 0.03 m/s/sqrt(h), bias 0.027 deg/h, 15 mGal,
//                  scale factors 300 ppm, correlation time 4 h
//  "tactical-mems" ARW 0.1 deg/sqrt(h), VRW 0.1 m/s/sqrt(h), bias 25 deg/h, 200 mGal,
//                  scale factors 1000 ppm, correlation time 1 h
//  "bias-only"     the navigation constant biases and scale factors, no noise, no wander
//  "perfect"       no errors
// For navigation and tactical-mems the datasheet bias is used twice per axis: as the std of a
// constant turn-on bias and as the sigma of the Gauss-Markov instability around it; scale
// factors are drawn from N(0, scale). Throws std::invalid_argument for an unknown name.
ImuSimConfig imu_preset(std::string_view name);
std::vector<std::string> imu_preset_names();

// Simulates the whole flight, every sample handed to `sink` in time order (no storage).
ImuSimReport simulate_imu(const ReferenceTrajectory &traj, const ImuSimConfig &cfg,
                          const std::function<void(const nav::ImuSample &)> &sink);
// The same, collected in a vector (1 h at 200 Hz is 720,000 samples, 50 MB).
ImuSimResult simulate_imu(const ReferenceTrajectory &traj, const ImuSimConfig &cfg);

// The exact (error-free) increments over (t_begin_s, t_begin_s + dt_s], integrated with `rule`
// on each piece between segment boundaries; utime is left for the caller.
nav::ImuSample true_imu_increment(const ReferenceTrajectory &traj, double t_begin_s, double dt_s,
                                  const GaussLegendre &rule);

} // namespace geotraj::sim
