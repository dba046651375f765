#include "service/worker/solution_rows.hpp"

#include "service/nav/attitude.hpp"

#include <cmath>
#include <limits>

namespace geotraj::worker {

storage::SolutionRow summary_row(const adjust::AdjustResult &result, int64_t mission_id, int64_t job_id) {
    const adjust::AdjustSummary &s = result.summary;
    storage::SolutionRow row;
    row.mission_id = mission_id;
    row.job_id = job_id;
    row.status = storage::SolutionStatus::Ok;
    row.message = s.message;
    row.imu_samples = s.imu_samples;
    row.imu_missing = s.imu_missing;
    row.dgps_epochs = s.dgps_epochs;
    row.dgps_rejected = s.dgps_rejected;
    row.iterations = s.iterations;
    row.converged = s.converged;
    row.sigma0 = s.sigma0;
    row.global_test_passed = s.global_test_passed;
    for (int k = 0; k < 3; ++k) {
        row.residual_rms_ned_m[static_cast<size_t>(k)] = s.residual_rms_ned_m[k];
        row.lever_arm_m[static_cast<size_t>(k)] = result.lever_arm_m[k];
    }
    row.processing_time_s = s.processing_time_s;
    const adjust::InputFigures &f = s.input;
    storage::SolutionInputRow in;
    in.imu_gaps_bridged = f.imu_gaps_bridged;
    in.imu_gap_breaks = f.imu_gap_breaks;
    in.imu_gap_longest_s = f.imu_gap_longest_s;
    in.imu_gap_total_s = f.imu_gap_total_s;
    in.imu_clock_ppm = f.imu_clock_ppm;
    in.imu_clock_corrected = f.imu_clock_corrected;
    in.dgps_fixed = f.dgps_fixed;
    in.dgps_float = f.dgps_float;
    in.dgps_code = f.dgps_code;
    in.dgps_single = f.dgps_single;
    in.dgps_no_position = f.dgps_no_position;
    in.dgps_outside_imu = f.dgps_outside_imu;
    row.input = in;
    return row;
}

storage::SolutionRow failed_row(int64_t mission_id, int64_t job_id, const std::string &reason, double seconds) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    storage::SolutionRow row;
    row.mission_id = mission_id;
    row.job_id = job_id;
    row.status = storage::SolutionStatus::Failed;
    row.message = reason;
    row.sigma0 = kNaN;
    row.residual_rms_ned_m = {kNaN, kNaN, kNaN};
    row.lever_arm_m = {kNaN, kNaN, kNaN};
    row.processing_time_s = seconds;
    return row;
}

storage::TrajectoryEpochRow epoch_row(const adjust::TrajectoryEpoch &epoch) {
    storage::TrajectoryEpochRow row;
    row.utime = epoch.state.utime;
    row.lat_rad = epoch.state.pos.lat_rad;
    row.lon_rad = epoch.state.pos.lon_rad;
    row.h_m = epoch.state.pos.h_m;
    const nav::Euler e = nav::quat_to_euler(epoch.state.q_bn);
    row.rpy_rad = {e.roll_rad, e.pitch_rad, e.yaw_rad};
    for (int k = 0; k < 3; ++k) {
        const auto i = static_cast<size_t>(k);
        row.vel_ned_mps[i] = epoch.state.vel_n[k];
        row.std_pos_ned_m[i] = epoch.std_pos_ned_m[k];
        row.std_vel_ned_mps[i] = epoch.std_vel_ned_mps[k];
        row.std_rpy_rad[i] = epoch.std_rpy_rad[k];
    }
    return row;
}

std::vector<storage::DgpsResidualRow> residual_rows(const adjust::AdjustResult &result) {
    std::vector<storage::DgpsResidualRow> rows;
    rows.reserve(result.residuals.size());
    for (const adjust::DgpsResidual &r : result.residuals) {
        storage::DgpsResidualRow row;
        row.utime = r.utime;
        for (int k = 0; k < 3; ++k) {
            row.residual_ned_m[static_cast<size_t>(k)] = r.v_ned_m[k];
            row.w_ned[static_cast<size_t>(k)] = r.w[k];
        }
        row.rejected = r.rejected;
        rows.push_back(row);
    }
    return rows;
}

std::vector<storage::SensorErrorRow> sensor_error_rows(const adjust::AdjustResult &result) {
    std::vector<storage::SensorErrorRow> rows;
    rows.reserve(result.parameters.size());
    for (const adjust::EstimatedParameter &p : result.parameters) {
        rows.push_back({p.name, p.value, p.std, p.unit});
    }
    // the smoother's noise model, in the units of the settings, under names of their own
    for (const adjust::EstimatedParameter &p : result.summary.noise) {
        rows.push_back({std::string(storage::kNoiseModelPrefix) + p.name, p.value, p.std, p.unit});
    }
    return rows;
}

} // namespace geotraj::worker
