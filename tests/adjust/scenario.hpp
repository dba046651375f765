// Simulated flights for the adjustment tests, and the errors of a solution against truth.
#pragma once

#include "service/adjust/adjustment.hpp"
#include "service/sim/dgps_simulator.hpp"
#include "service/sim/flight_plan.hpp"
#include "service/sim/imu_simulator.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <Eigen/Core>

#include <string>

namespace geotraj::test {

struct Flight {
    sim::ReferenceTrajectory traj;
    sim::ImuSimConfig imu_config;
    sim::ImuSimResult imu;
    sim::DgpsSimResult dgps;
    adjust::AdjustInput input() const;
};

// The survey flight of the tests: `lines` lines with 180 deg turns, `duration_s` in all.
sim::FlightPlan survey_plan(double duration_s, int lines);

Flight simulate_flight(const sim::FlightPlan &plan, const sim::ImuSimConfig &imu, const sim::DgpsSimConfig &dgps);

struct Accuracy {
    Eigen::Vector3d pos_rms_ned_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel_rms_ned_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d rpy_rms_deg = Eigen::Vector3d::Zero();
    double pos_rms_m = 0.0;   // 3D
    double vel_rms_mps = 0.0; // 3D
    double pos_max_m = 0.0;
    double normalized_rms = 0.0; // RMS of error/std over all epochs and the 9 components
    int epochs = 0;
};

// Errors of the solved trajectory against truth at every `stride`-th epoch.
Accuracy accuracy(const adjust::AdjustResult &result, const Flight &flight, int stride = 1);

std::string describe(const Accuracy &a);

} // namespace geotraj::test
