#include "service/worker/solution_message.hpp"

namespace geotraj::worker {

geotraj::solution_t solution_message(const std::string &mission, int64_t solution_id, const storage::SolutionRow &row,
                                     const std::vector<storage::SensorErrorRow> &errors, int32_t chunk_count,
                                     int64_t utime) {
    geotraj::solution_t s;
    s.utime = utime;
    s.mission = mission;
    s.solution_id = solution_id;
    s.status =
        row.status == storage::SolutionStatus::Ok ? geotraj::solution_t::STATUS_OK : geotraj::solution_t::STATUS_FAILED;
    s.message = row.message;
    s.imu_samples = row.imu_samples;
    s.imu_missing = row.imu_missing;
    s.dgps_epochs = static_cast<int32_t>(row.dgps_epochs);
    s.dgps_rejected = static_cast<int32_t>(row.dgps_rejected);
    s.trajectory_epochs = row.trajectory_epochs;
    s.chunk_count = chunk_count;
    s.iterations = row.iterations;
    s.converged = row.converged;
    s.sigma0 = row.sigma0;
    for (size_t k = 0; k < 3; ++k) {
        s.residual_rms_ned_m[k] = row.residual_rms_ned_m[k];
    }
    s.num_errors = static_cast<int32_t>(errors.size());
    for (const storage::SensorErrorRow &e : errors) {
        s.error_names.push_back(e.name);
        s.error_values.push_back(e.value);
        s.error_std.push_back(e.std);
    }
    s.processing_time_s = row.processing_time_s;
    return s;
}

} // namespace geotraj::worker
