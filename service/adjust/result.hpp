// What an adjustment returns: the trajectory at the output rate with standard deviations,
// the estimated unknowns with theirs, the DGPS residuals and the quality figures.
#pragma once

#include "service/adjust/noise_model.hpp"
#include "service/adjust/problem.hpp"
#include "service/adjust/static_periods.hpp"
#include "service/nav/imu_errors.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace geotraj::adjust {

// One epoch of the solved trajectory of the IMU centre.
struct TrajectoryEpoch {
    nav::NavState state;
    Eigen::Vector3d std_pos_ned_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d std_vel_ned_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d std_rpy_rad = Eigen::Vector3d::Zero(); // roll, pitch, yaw
};

// The residual of one DGPS epoch after the adjustment.
struct DgpsResidual {
    int64_t utime = 0;
    Eigen::Vector3d v_ned_m = Eigen::Vector3d::Zero(); // adjusted minus observed antenna position, NED
    Eigen::Vector3d w = Eigen::Vector3d::Zero();       // standardized residuals (w-test statistics)
    double test_statistic = 0.0;                       // v^T Qvv^-1 v of the epoch, chi^2(3 or 6)
    bool rejected = false;                             // rejected as an outlier
};

// One estimated sensor error or lever-arm component.
struct EstimatedParameter {
    std::string name;
    double value = 0.0;
    double std = 0.0;
    std::string unit;
};

// The biases of one arc (per-arc bias model): accelerometer m/s^2, then gyro rad/s.
struct ArcBias {
    int64_t start_utime = 0;
    Eigen::Matrix<double, 6, 1> value = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> std = Eigen::Matrix<double, 6, 1>::Zero();
};

// What the adjustment found in its input and did with it (prepare_input).
struct InputFigures {
    int64_t imu_gaps_bridged = 0;   // IMU gaps interpolated
    int64_t imu_gap_breaks = 0;     // IMU gaps too long to bridge: a new arc after each
    double imu_gap_longest_s = 0.0; // longest time without IMU samples
    double imu_gap_total_s = 0.0;   // all the time without IMU samples
    double imu_clock_ppm = 0.0;     // the IMU's own intervals against its time stamps
    bool imu_clock_corrected = false;
    int64_t dgps_fixed = 0; // fixes used, by geotraj.dgps_t FIX_*
    int64_t dgps_float = 0;
    int64_t dgps_code = 0; // FIX_DGPS
    int64_t dgps_single = 0;
    int64_t dgps_no_position = 0; // FIX_NONE records, never used
    int64_t dgps_outside_imu = 0; // fixes outside the IMU data, not used
};

// How continuous the delivered trajectory is (continuity.hpp computes it).
struct ContinuitySummary {
    double max_position_step_m = 0.0; // largest position step the velocity does not explain
    int64_t max_position_step_utime = 0;
    double max_velocity_kink_mps = 0.0;
    double max_attitude_kink_rad = 0.0;
    double max_position_std_step_m = 0.0;
};

struct AdjustSummary {
    bool converged = false;
    int iterations = 0;
    int rejection_rounds = 0;
    int arcs = 0;
    int unknowns = 0;
    int64_t observations = 0; // DGPS components plus continuity pseudo-observations
    int64_t redundancy = 0;
    double sigma0 = 0.0;                // a-posteriori standard deviation of unit weight
    double global_test_statistic = 0.0; // v^T P v
    double global_test_lower = 0.0;     // chi^2 acceptance interval at global_test_alpha
    double global_test_upper = 0.0;
    bool global_test_passed = false;
    bool std_scaled_by_sigma0 = false; // true when the reported std were multiplied by sigma0
    Eigen::Vector3d residual_rms_ned_m = Eigen::Vector3d::Zero(); // over accepted DGPS epochs
    int dgps_epochs = 0;
    int dgps_rejected = 0;
    int64_t imu_samples = 0;
    int64_t imu_missing = 0;
    std::vector<ImuGap> imu_gaps; // bridged and breaking gaps (problem.hpp)
    InputFigures input;
    std::string alignment_method;
    // Where the vehicle stood still (static_periods.hpp) and the smoother's zero-velocity
    // updates there (zupt_std_mps).
    std::vector<TimeSpan> static_periods;
    int64_t zupt_used = 0;
    int64_t zupt_rejected = 0;
    // The gyro bias the static periods show when the gyros are too poor to show the earth rate,
    // rad/s: where the biases start and the centre of their prior (rest_rates.hpp).
    std::optional<Eigen::Vector3d> gyro_bias_at_rest_radps;
    // The smoother's noise model in the units of the settings (arw_deg_per_sqrt_h,
    // vrw_mps_per_sqrt_h, gyro/accel bias instability at bias_correlation_time_s, and the DGPS
    // std factors): estimated from the data (noise_model estimate) or as set.
    std::string noise_model; // "estimated", "fixed", or empty without the smoother
    int noise_iterations = 0;
    bool noise_converged = false;
    // The grade whose typical figures the estimate started from because the data fit them
    // better than the settings' values ("" = from the settings'; smoother.hpp).
    std::string noise_start;
    std::vector<EstimatedParameter> noise;
    int smoother_runs = 0;                    // relinearizations of the smoother (smoother.hpp)
    double smoother_largest_correction = 0.0; // of its last run, in std
    std::string imu_grade;                    // the preset the solution used ("" = the settings as given)
    ContinuitySummary continuity;
    int64_t trajectory_epochs = 0; // epochs the output pass delivered (to AdjustResult.trajectory or the sink)
    std::string message;           // notes for the user (convergence, bridged gaps)
    double processing_time_s = 0.0;
    double mechanization_time_s = 0.0; // share of the time spent in passes over the IMU data
    double solve_time_s = 0.0;         // share spent forming and solving the normal equations
    double smoother_time_s = 0.0;      // share spent in the smoother (both of its passes)
    double output_time_s = 0.0;        // share spent in the output pass, the trajectory's sink included
};

struct AdjustResult {
    AdjustSummary summary;
    std::vector<TrajectoryEpoch> trajectory; // empty when run_adjustment was given a sink
    std::vector<DgpsResidual> residuals;
    nav::ImuErrors sensor_errors;
    Eigen::Vector3d lever_arm_m = Eigen::Vector3d::Zero();
    std::vector<EstimatedParameter> parameters; // sensor errors in their fixed order, then lever arm
    std::vector<ArcBias> arc_biases;            // per-arc biases over time (per-arc bias model)
    NoiseModel noise_model;                     // the smoother's, in SI densities (summary.noise shows it)
    NoiseModelStd noise_model_std;
};

} // namespace geotraj::adjust
