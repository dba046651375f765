// A solution: the result of one processing job — a summary, the trajectory at IMU rate
// with standard deviations, the DGPS residuals and the estimated IMU sensor errors.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace geotraj::storage {

enum class SolutionStatus { Ok, Failed };

std::string_view to_string(SolutionStatus status);           // "ok", "failed"
SolutionStatus parse_solution_status(std::string_view name); // throws Error for an unknown name

// What the adjustment found in and did with its input (adjust::PreparedInput).
struct SolutionInputRow {
    int64_t imu_gaps_bridged = 0;     // IMU gaps interpolated
    int64_t imu_gap_breaks = 0;       // IMU gaps too long to bridge: a new arc after each
    double imu_gap_longest_s = 0.0;   // longest time without IMU samples
    double imu_gap_total_s = 0.0;     // all the time without IMU samples
    double imu_clock_ppm = 0.0;       // the IMU's own intervals against its time stamps
    bool imu_clock_corrected = false; // the intervals were rescaled to the time stamps
    int64_t dgps_fixed = 0;           // fixes used, by geotraj.dgps_t FIX_*
    int64_t dgps_float = 0;
    int64_t dgps_code = 0; // FIX_DGPS
    int64_t dgps_single = 0;
    int64_t dgps_no_position = 0; // FIX_NONE records, never used
    int64_t dgps_outside_imu = 0; // fixes outside the IMU data, not used

    bool operator==(const SolutionInputRow &) const = default;
};

// Doubles that are not known are NaN (stored as NULL).
struct SolutionRow {
    int64_t id = 0;
    int64_t mission_id = 0;
    std::optional<int64_t> job_id;
    SolutionStatus status = SolutionStatus::Ok;
    std::string message;           // failure reason, or notes for a good solution
    int64_t created_utime = 0;     // machine clock when stored
    int64_t imu_samples = 0;       // IMU samples used
    int64_t imu_missing = 0;       // sequence gaps bridged
    int64_t dgps_epochs = 0;       // DGPS epochs used
    int64_t dgps_rejected = 0;     // DGPS epochs rejected as outliers
    int64_t trajectory_epochs = 0; // set by SolutionRepo::store to the number of epochs stored
    int iterations = 0;
    bool converged = false;
    double sigma0 = 0.0;                    // a-posteriori standard deviation of unit weight
    std::optional<bool> global_test_passed; // nullopt: not tested
    std::array<double, 3> residual_rms_ned_m{};
    std::array<double, 3> lever_arm_m{}; // antenna minus IMU centre, body FRD
    double processing_time_s = 0.0;
    // nullopt for a failed solution and for solutions stored before schema version 3
    std::optional<SolutionInputRow> input;

    bool operator==(const SolutionRow &) const = default;
};

// One epoch of the solved trajectory of the IMU centre.
struct TrajectoryEpochRow {
    int64_t utime = 0;
    double lat_rad = 0.0;
    double lon_rad = 0.0;
    double h_m = 0.0;
    std::array<double, 3> vel_ned_mps{};
    std::array<double, 3> rpy_rad{}; // roll, pitch, yaw; ZYX, C_b^n = Rz(yaw) Ry(pitch) Rx(roll)
    std::array<double, 3> std_pos_ned_m{};
    std::array<double, 3> std_vel_ned_mps{};
    std::array<double, 3> std_rpy_rad{};

    bool operator==(const TrajectoryEpochRow &) const = default;
};

// The DGPS position residual at one epoch (adjusted minus observed antenna position, lever arm applied; as
// adjust::DgpsResidual::v_ned_m).
struct DgpsResidualRow {
    int64_t utime = 0;
    std::array<double, 3> residual_ned_m{};
    std::array<double, 3> w_ned{}; // standardized residuals (w-test statistics)
    bool rejected = false;         // rejected as an outlier

    bool operator==(const DgpsResidualRow &) const = default;
};

// One estimated IMU sensor-error parameter, value and std in `unit` (SI), e.g.
// {"accel_bias_x", 1.2e-3, 4e-5, "m/s^2"}.
struct SensorErrorRow {
    std::string name;
    double value = 0.0;
    double std = 0.0;
    std::string unit;

    bool operator==(const SensorErrorRow &) const = default;
};

// Rows of sensor_errors whose name begins with this hold the smoother's noise model
// (adjust::AdjustSummary::noise) in the units of the settings: "noise_arw" in deg/sqrt(h).
inline constexpr std::string_view kNoiseModelPrefix = "noise_";

} // namespace geotraj::storage
