// Simulated DGPS fixes of the antenna along a ReferenceTrajectory: the exact antenna
// position (IMU centre + lever arm) plus white noise, an optional Gauss-Markov
// (time-correlated) error, outages and outliers; optionally the antenna velocity with noise.
// Epochs lie on the IMU time grid, the first at t = 0.
#pragma once

#include "service/nav/dgps_fix.hpp"
#include "service/sim/imu_simulator.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace geotraj::sim {

// A time interval [start_s, end_s) from the flight start, s.
struct TimeInterval {
    double start_s = 0.0;
    double end_s = 0.0;
};

struct DgpsSimConfig {
    double rate_hz = 1.0;                  // fix rate; its interval must be a multiple of the IMU interval
    double imu_rate_hz = 200.0;            // the IMU grid the epochs lie on (but for offset_us)
    int64_t t0_utime = kDefaultSimT0Utime; // utime of the flight start
    // The fixes' times after the flight start: j / rate_hz + offset_us. An offset that is not a
    // multiple of the IMU interval puts every fix between two IMU samples, as a receiver's clock
    // does; in [0, fix interval).
    int64_t offset_us = 0;
    uint64_t seed = 2;
    Eigen::Vector3d noise_std_ned_m{0.05, 0.05, 0.08};        // white noise N, E, D
    Eigen::Vector3d gm_sigma_ned_m = Eigen::Vector3d::Zero(); // time-correlated error, stationary std
    Eigen::Vector3d gm_tau_s{600.0, 600.0, 600.0};            // its correlation times
    std::vector<TimeInterval> outages;                        // no fixes in these intervals
    double outlier_fraction = 0.0;                            // probability of an outlier per fix
    double outlier_min_m = 1.0;                               // outlier size range (uniform), random direction
    double outlier_max_m = 5.0;
    Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero(); // antenna from the IMU centre, FRD, m
    bool with_velocity = false;
    Eigen::Vector3d vel_noise_std_ned_mps{0.01, 0.01, 0.02};
    int fix_type = 4; // geotraj::dgps_t::FIX_FIXED
    int num_sats = 12;
};

struct DgpsOutlier {
    std::size_t fix_index = 0; // index into DgpsSimResult::fixes
    int64_t utime = 0;
    Eigen::Vector3d offset_ned_m = Eigen::Vector3d::Zero(); // the error added on top of the noise
};

struct DgpsSimResult {
    std::vector<nav::DgpsFix> fixes;
    std::vector<DgpsOutlier> outliers;
};

// Reported standard deviations are the white and Gauss-Markov parts combined,
// sqrt(noise^2 + gm_sigma^2) per axis (outliers are not announced).
// Random draws (streams 10-13 of the seed, see sim_random.hpp; the IMU simulator uses 0-2, so
// one seed for both still gives independent errors) are made for every epoch of the grid, also
// inside outages, so an outage does not change the errors of the other fixes.
DgpsSimResult simulate_dgps(const ReferenceTrajectory &traj, const DgpsSimConfig &cfg);

} // namespace geotraj::sim
