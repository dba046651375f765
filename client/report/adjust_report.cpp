#include "client/report/adjust_report.hpp"

#include "client/report/display_units.hpp"
#include "client/report/input_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace geotraj::client {

namespace {

double static_duration_s(const adjust::AdjustSummary &s) {
    double total = 0.0;
    for (const adjust::TimeSpan &p : s.static_periods) {
        total += static_cast<double>(p.end_utime - p.begin_utime) * 1e-6;
    }
    return total;
}

constexpr double kRadpsToDegph = 180.0 / M_PI * 3600.0;
constexpr double kDeg = M_PI / 180.0;

bool is_lever_arm(const adjust::EstimatedParameter &p) { return p.name.rfind("lever_arm", 0) == 0; }

nlohmann::ordered_json vector_json(const Eigen::Vector3d &v) {
    return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

[[gnu::format(printf, 1, 2)]] std::string printf_string(const char *format, ...) {
    char buf[512];
    std::va_list args;
    va_start(args, format);
    const int n = std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    return std::string(buf, n > 0 ? std::min(static_cast<std::size_t>(n), sizeof buf - 1) : 0);
}

} // namespace

std::string format_adjust_summary(const adjust::AdjustResult &result, const adjust::AdjustConfig &config) {
    const adjust::AdjustSummary &s = result.summary;
    std::string out;
    out += printf_string("input: %lld IMU samples, %d DGPS epochs\n", static_cast<long long>(s.imu_samples),
                         s.dgps_epochs);
    if (s.imu_missing > 0) {
        out += printf_string("  %lld IMU samples missing, bridged by interpolation\n",
                             static_cast<long long>(s.imu_missing));
    }
    for (const std::string &line : input_figure_lines(s.input)) {
        out += "  " + line + "\n";
    }
    out += printf_string("model: %d arcs, %d unknowns, sensor errors %s, initial values from %s\n", s.arcs, s.unknowns,
                         adjust::to_string(config.sensor_errors).c_str(), s.alignment_method.c_str());
    if (!adjust::is_identity(config.imu_mounting)) {
        const Eigen::Vector3d e = config.imu_mounting.euler_rad / kDeg;
        out += printf_string("imu mounting: sensor axes %s, then roll %g, pitch %g, yaw %g deg into body FRD (lever "
                             "arm, attitude and sensor errors are the body's)\n",
                             adjust::format_imu_axes(config.imu_mounting.axes_sb).c_str(), e.x(), e.y(), e.z());
    }
    if (!s.static_periods.empty()) {
        out += printf_string("static periods: %zu, %.1f s in all; zero-velocity updates: %lld (%lld rejected)\n",
                             s.static_periods.size(), static_duration_s(s), static_cast<long long>(s.zupt_used),
                             static_cast<long long>(s.zupt_rejected));
    }
    if (s.gyro_bias_at_rest_radps) {
        const Eigen::Vector3d b = *s.gyro_bias_at_rest_radps / kDeg * 3600.0;
        out += printf_string("gyro bias at rest: %.1f %.1f %.1f deg/h (the gyros do not show the earth rate: the "
                             "biases start there)\n",
                             b.x(), b.y(), b.z());
    }
    out += printf_string("iterations: %d, converged: %s, rejection rounds: %d\n", s.iterations,
                         s.converged ? "yes" : "NO", s.rejection_rounds);
    out += printf_string("sigma0: %.4f (redundancy %lld); global test %s: v'Pv %.2f, accepted range [%.2f, %.2f]%s\n",
                         s.sigma0, static_cast<long long>(s.redundancy), s.global_test_passed ? "passed" : "FAILED",
                         s.global_test_statistic, s.global_test_lower, s.global_test_upper,
                         s.std_scaled_by_sigma0 ? "; std scaled by sigma0" : "");
    out += printf_string("DGPS residual rms N/E/D: %.4f %.4f %.4f m; rejected epochs: %d of %d\n",
                         s.residual_rms_ned_m.x(), s.residual_rms_ned_m.y(), s.residual_rms_ned_m.z(), s.dgps_rejected,
                         s.dgps_epochs);
    bool sensor_header = false;
    bool lever_header = false;
    for (const adjust::EstimatedParameter &p : result.parameters) {
        const bool lever = is_lever_arm(p);
        if (!lever && !sensor_header) {
            out += "estimated sensor errors:\n";
            sensor_header = true;
        }
        if (lever && !lever_header) {
            out += "estimated lever arm (body FRD):\n";
            lever_header = true;
        }
        const DisplayParameter d = to_display_units(p);
        out += printf_string("  %-14s %+12.5g +- %-10.3g %s\n", d.name.c_str(), d.value, d.std, d.unit.c_str());
    }
    if (!sensor_header) {
        out += "estimated sensor errors: none (sensor_errors = none)\n";
    }
    if (!s.noise_model.empty()) {
        out += printf_string(
            "noise model (%s%s%s):\n", s.noise_model.c_str(),
            s.imu_grade.empty() ? "" : (", from the " + s.imu_grade + " preset").c_str(),
            s.noise_model == "estimated"
                ? printf_string("%s in %d steps, %s",
                                s.noise_start.empty()
                                    ? ""
                                    : (", started from the " + s.noise_start + " grade's noise figures").c_str(),
                                s.noise_iterations, s.noise_converged ? "converged" : "NOT converged")
                      .c_str()
                : "");
        for (const adjust::EstimatedParameter &p : s.noise) {
            out += printf_string("  %-27s %12.5g +- %-10.3g %s\n", p.name.c_str(), p.value, p.std, p.unit.c_str());
        }
    }
    const adjust::ContinuitySummary &c = s.continuity;
    out += printf_string("continuity: largest position step the velocity does not explain %.3f mm; velocity kink "
                         "%.3f mm/s, attitude kink %.2g deg, position std step %.3f mm\n",
                         c.max_position_step_m * 1e3, c.max_velocity_kink_mps * 1e3, c.max_attitude_kink_rad / kDeg,
                         c.max_position_std_step_m * 1e3);
    if (!result.arc_biases.empty()) {
        out += printf_string("  biases estimated per arc (%zu arcs): the values above are mission means; "
                             "per-arc values with --json\n",
                             result.arc_biases.size());
    }
    out +=
        printf_string("processing time: %.3f s (mechanization %.3f s, solve %.3f s, smoother %.3f s, output %.3f s)\n",
                      s.processing_time_s, s.mechanization_time_s, s.solve_time_s, s.smoother_time_s, s.output_time_s);
    if (!s.message.empty()) {
        out += "note: " + s.message + "\n";
    }
    return out;
}

nlohmann::ordered_json adjust_summary_json(const adjust::AdjustResult &result, const adjust::AdjustConfig &config) {
    const adjust::AdjustSummary &s = result.summary;
    nlohmann::ordered_json j;
    j["converged"] = s.converged;
    j["iterations"] = s.iterations;
    j["rejection_rounds"] = s.rejection_rounds;
    j["arcs"] = s.arcs;
    j["unknowns"] = s.unknowns;
    j["observations"] = s.observations;
    j["redundancy"] = s.redundancy;
    j["sigma0"] = s.sigma0;
    j["global_test"] = {{"statistic", s.global_test_statistic},
                        {"lower", s.global_test_lower},
                        {"upper", s.global_test_upper},
                        {"passed", s.global_test_passed}};
    j["std_scaled_by_sigma0"] = s.std_scaled_by_sigma0;
    j["sensor_errors"] = adjust::to_string(config.sensor_errors);
    j["imu_mounting"] = {{"axes", adjust::format_imu_axes(config.imu_mounting.axes_sb)},
                         {"euler_deg", vector_json(config.imu_mounting.euler_rad / kDeg)}};
    j["alignment_method"] = s.alignment_method;
    nlohmann::ordered_json spans = nlohmann::ordered_json::array();
    for (const adjust::TimeSpan &p : s.static_periods) {
        spans.push_back({p.begin_utime, p.end_utime});
    }
    j["static_periods"] = {{"spans_utime_us", spans},
                           {"duration_s", static_duration_s(s)},
                           {"zupt_used", s.zupt_used},
                           {"zupt_rejected", s.zupt_rejected},
                           {"gyro_bias_at_rest_deg_per_h", s.gyro_bias_at_rest_radps
                                                               ? vector_json(*s.gyro_bias_at_rest_radps / kDeg * 3600.0)
                                                               : nlohmann::ordered_json(nullptr)}};
    nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
    for (const adjust::ImuGap &g : s.imu_gaps) {
        gaps.push_back({{"after_utime_us", g.after_utime},
                        {"missing", g.missing},
                        {"duration_s", g.duration_s},
                        {"bridged", g.bridged}});
    }
    j["imu"] = {{"samples", s.imu_samples}, {"missing", s.imu_missing}, {"gaps", gaps}};
    j["input_figures"] = input_figures_json(s.input);
    j["dgps"] = {{"epochs", s.dgps_epochs},
                 {"rejected", s.dgps_rejected},
                 {"residual_rms_ned_m", vector_json(s.residual_rms_ned_m)}};
    nlohmann::ordered_json params = nlohmann::ordered_json::array();
    for (const adjust::EstimatedParameter &p : result.parameters) {
        params.push_back(parameter_json(p));
    }
    j["parameters"] = params;
    nlohmann::ordered_json arc_biases = nlohmann::ordered_json::array();
    for (const adjust::ArcBias &b : result.arc_biases) {
        const Eigen::Vector3d accel_mgal = b.value.head<3>() * 1e5;
        const Eigen::Vector3d accel_std_mgal = b.std.head<3>() * 1e5;
        const Eigen::Vector3d gyro_deg_per_h = b.value.tail<3>() * kRadpsToDegph;
        const Eigen::Vector3d gyro_std_deg_per_h = b.std.tail<3>() * kRadpsToDegph;
        arc_biases.push_back({{"start_utime_us", b.start_utime},
                              {"accel_bias_mgal", vector_json(accel_mgal)},
                              {"accel_bias_std_mgal", vector_json(accel_std_mgal)},
                              {"gyro_bias_deg_per_h", vector_json(gyro_deg_per_h)},
                              {"gyro_bias_std_deg_per_h", vector_json(gyro_std_deg_per_h)}});
    }
    j["arc_biases"] = arc_biases;
    j["continuity"] = {{"max_position_step_m", s.continuity.max_position_step_m},
                       {"max_position_step_utime_us", s.continuity.max_position_step_utime},
                       {"max_velocity_kink_mps", s.continuity.max_velocity_kink_mps},
                       {"max_attitude_kink_deg", s.continuity.max_attitude_kink_rad / kDeg},
                       {"max_position_std_step_m", s.continuity.max_position_std_step_m}};
    if (!s.noise_model.empty()) {
        nlohmann::ordered_json noise = nlohmann::ordered_json::array();
        for (const adjust::EstimatedParameter &p : s.noise) {
            noise.push_back({{"name", p.name}, {"value", p.value}, {"std", p.std}, {"unit", p.unit}});
        }
        j["noise_model"] = {{"source", s.noise_model},
                            {"imu_grade", s.imu_grade},
                            {"start", s.noise_start.empty() ? "settings" : s.noise_start},
                            {"smoother_runs", s.smoother_runs},
                            {"smoother_largest_correction_std", s.smoother_largest_correction},
                            {"iterations", s.noise_iterations},
                            {"converged", s.noise_converged},
                            {"components", noise}};
    }
    j["lever_arm_m"] = vector_json(result.lever_arm_m);
    j["lever_arm_estimated"] = config.estimate_lever_arm || result.lever_arm_m != config.lever_arm_m;
    j["time_s"] = {{"processing", s.processing_time_s},
                   {"mechanization", s.mechanization_time_s},
                   {"solve", s.solve_time_s},
                   {"smoother", s.smoother_time_s},
                   {"output", s.output_time_s}};
    j["message"] = s.message;
    j["trajectory_epochs"] = result.summary.trajectory_epochs;
    return j;
}

nlohmann::ordered_json truth_comparison_json(const TruthComparison &c) {
    return {{"epochs", c.epochs},
            {"first_utime_us", c.first_utime},
            {"last_utime_us", c.last_utime},
            {"pos_rms_ned_m", vector_json(c.pos_rms_ned_m)},
            {"pos_max_ned_m", vector_json(c.pos_max_ned_m)},
            {"pos_rms_3d_m", c.pos_rms_3d_m},
            {"vel_rms_ned_mps", vector_json(c.vel_rms_ned_mps)},
            {"vel_max_ned_mps", vector_json(c.vel_max_ned_mps)},
            {"rpy_rms_deg", vector_json(c.rpy_rms_deg)},
            {"rpy_max_deg", vector_json(c.rpy_max_deg)},
            {"normalized_rms", c.normalized_rms},
            {"normalized_rms_pos_vel_att", vector_json(c.normalized_rms_pva)}};
}

} // namespace geotraj::client
