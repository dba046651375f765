// Accuracy of a solved trajectory against a truth trajectory: at every truth epoch within the
// solution's time span, the solution interpolated (position and velocity linearly, attitude
// by quaternion slerp) minus the truth.
#pragma once

#include "service/adjust/result.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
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

// The comparison made as the solution streams past, epoch by epoch in time order (an engine's
// sink): each truth epoch is compared once the solution epochs around it have come.
class TruthComparer {
public:
    explicit TruthComparer(const std::vector<nav::NavState> &truth) : truth_(truth) {}
    void add(const adjust::TrajectoryEpoch &epoch);
    // Throws std::runtime_error when no truth epoch lies within the solution.
    TruthComparison result() const;

private:
    // The sum of squares and the largest magnitude of each component of an error.
    struct Accumulator {
        Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
        Eigen::Vector3d max_abs = Eigen::Vector3d::Zero();
        void add(const Eigen::Vector3d &e) {
            sum_sq += e.cwiseAbs2();
            max_abs = max_abs.cwiseMax(e.cwiseAbs());
        }
        Eigen::Vector3d rms(int64_t n) const { return (sum_sq / static_cast<double>(n)).cwiseSqrt(); }
    };
    struct Sums {
        Accumulator pos, vel, rpy;
        Eigen::Vector3d norm_sq = Eigen::Vector3d::Zero();
        int64_t norm_n = 0;
    };
    // truth epoch t against the solution x there, with the std of solution epoch s
    void compare(const nav::NavState &t, const nav::NavState &x, const adjust::TrajectoryEpoch &s);

    const std::vector<nav::NavState> &truth_;
    std::size_t next_ = 0; // the first truth epoch not yet compared or skipped
    std::optional<adjust::TrajectoryEpoch> last_;
    int64_t first_solution_utime_ = 0;
    TruthComparison c_;
    Sums sums_;
};

// Throws std::runtime_error when no truth epoch lies within the solution.
TruthComparison compare_to_truth(const std::vector<nav::NavState> &truth,
                                 const std::vector<adjust::TrajectoryEpoch> &solution);

// A small table of the figures, several lines ending with '\n'.
std::string format_truth_table(const TruthComparison &c);

} // namespace geotraj::client
