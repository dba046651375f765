// Accuracy of a solved trajectory against a truth trajectory: at every truth epoch within the
// solution's time span, the solution interpolated (position and velocity linearly, attitude
// by quaternion slerp) minus the truth.
#pragma once

#include "service/adjust/result.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace geotraj::client {

struct TruthComparison {
    int64_t epochs = 0; // truth epochs compared
    int64_t first_utime = 0;
    int64_t last_utime = 0;
    Eigen::Vector3d pos_rms_ned_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d pos_max_ned_m = Eigen::Vector3d::Zero(); // max |error|
    Eigen::Vector3d vel_rms_ned_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel_max_ned_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d rpy_rms_deg = Eigen::Vector3d::Zero(); // roll, pitch, yaw (modulo 360)
    Eigen::Vector3d rpy_max_deg = Eigen::Vector3d::Zero();
    double pos_rms_3d_m = 0.0; // sqrt of the summed squares of pos_rms_ned_m
    // Honesty of the std: RMS of error / std over the components of position, velocity and
    // attitude (1 when the std are right), and over all nine; 0 without std.
    Eigen::Vector3d normalized_rms_pva = Eigen::Vector3d::Zero();
    double normalized_rms = 0.0;
};

// Throws std::runtime_error when no truth epoch lies within the solution.
TruthComparison compare_to_truth(const std::vector<nav::NavState> &truth,
                                 const std::vector<adjust::TrajectoryEpoch> &solution);

// A small table of the figures, several lines ending with '\n'.
std::string format_truth_table(const TruthComparison &c);

} // namespace geotraj::client
