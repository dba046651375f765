// `geotraj show MISSION [--solution ID]`: the summary of a solution — iterations,
// convergence, sigma0 and the global test, DGPS residual RMS and the rejected epochs, the
// estimated sensor errors with std in display units (client/report/display_units.hpp), the lever
// arm, accuracy figures (statistics of the trajectory's std, client/report/std_statistics.hpp) and
// the processing time — then every solution of the mission. Without --solution it shows the
// newest good solution, or, when every solution failed, the latest with its reason.
#include "client/cli/database_access.hpp"
#include "client/cli/gps_time_text.hpp"
#include "client/cli/time_arg.hpp"
#include "client/commands/command.hpp"
#include "client/report/display_units.hpp"
#include "client/report/input_figures.hpp"
#include "client/report/std_statistics.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct ShowOptions {
    DatabaseOptions db;
    std::string mission;
    std::optional<int64_t> solution_id;
    bool json = false;
};

// The solution to show: the given one (any status), else the newest ok one, else the latest.
storage::SolutionRow choose_solution(storage::Database &db, const storage::MissionRow &mission,
                                     std::optional<int64_t> solution_id) {
    const std::vector<storage::SolutionRow> all = storage::SolutionRepo(db).list(mission.id);
    if (solution_id) {
        for (const storage::SolutionRow &s : all) {
            if (s.id == *solution_id) {
                return s;
            }
        }
        return select_solution(db, mission, solution_id); // throws "mission 'X' has no solution N"
    }
    for (auto it = all.rbegin(); it != all.rend(); ++it) {
        if (it->status == storage::SolutionStatus::Ok) {
            return *it;
        }
    }
    if (all.empty()) {
        return select_solution(db, mission, std::nullopt); // throws "mission 'X' has no solution yet ..."
    }
    return all.back();
}

nlohmann::ordered_json number_or_null(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json array_json(const std::array<double, 3> &a) {
    return nlohmann::ordered_json::array({number_or_null(a[0]), number_or_null(a[1]), number_or_null(a[2])});
}

nlohmann::ordered_json statistic_json(const StdStatistic &s, double factor) {
    return {{"mean", s.mean * factor},
            {"rms", s.rms * factor},
            {"min", s.min * factor},
            {"max", s.max * factor},
            {"max_utime", s.max_utime}};
}

nlohmann::ordered_json component_json(const std::array<StdStatistic, 3> &c, const char *const names[3], double factor) {
    nlohmann::ordered_json j;
    for (size_t k = 0; k < 3; ++k) {
        j[names[k]] = statistic_json(c[k], factor);
    }
    return j;
}

DisplayParameter display(const storage::SensorErrorRow &r) {
    return to_display_units(adjust::EstimatedParameter{r.name, r.value, r.std, r.unit});
}

bool is_lever_arm(const storage::SensorErrorRow &r) { return r.name.rfind("lever_arm", 0) == 0; }
bool is_noise_model(const storage::SensorErrorRow &r) { return r.name.rfind(storage::kNoiseModelPrefix, 0) == 0; }

std::string num(double v, const char *format) {
    if (!std::isfinite(v)) {
        return "-";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

struct ShownSolution {
    storage::MissionRow mission;
    storage::SolutionRow solution;
    std::vector<storage::SolutionRow> all;
    std::vector<storage::SensorErrorRow> sensor_errors;
    std::vector<int64_t> rejected_utimes;
    std::optional<TrajectoryStdStatistics> accuracy; // ok solutions with a trajectory
};

nlohmann::ordered_json show_json(const ShownSolution &v) {
    const storage::SolutionRow &s = v.solution;
    nlohmann::ordered_json j;
    j["mission"] = {{"name", v.mission.name},
                    {"id", v.mission.id},
                    {"platform", v.mission.source},
                    {"state", std::string(storage::to_string(v.mission.state))}};
    nlohmann::ordered_json sj;
    sj["id"] = s.id;
    sj["status"] = std::string(storage::to_string(s.status));
    sj["message"] = s.message;
    sj["created_utime"] = s.created_utime;
    sj["created_utc"] = format_utc_iso(s.created_utime);
    sj["job_id"] = s.job_id ? nlohmann::ordered_json(*s.job_id) : nullptr;
    sj["imu_samples"] = s.imu_samples;
    sj["imu_missing"] = s.imu_missing;
    sj["dgps_epochs"] = s.dgps_epochs;
    sj["dgps_rejected"] = s.dgps_rejected;
    sj["trajectory_epochs"] = s.trajectory_epochs;
    sj["iterations"] = s.iterations;
    sj["converged"] = s.converged;
    sj["sigma0"] = number_or_null(s.sigma0);
    sj["global_test_passed"] = s.global_test_passed ? nlohmann::ordered_json(*s.global_test_passed) : nullptr;
    sj["residual_rms_ned_m"] = array_json(s.residual_rms_ned_m);
    sj["rejected_epochs_utime"] = v.rejected_utimes;
    sj["lever_arm_m"] = array_json(s.lever_arm_m);
    sj["processing_time_s"] = number_or_null(s.processing_time_s);
    sj["input_figures"] = s.input ? input_figures_json(input_figures(*s.input)) : nullptr;
    j["solution"] = std::move(sj);
    nlohmann::ordered_json errors = nlohmann::ordered_json::array();
    nlohmann::ordered_json noise = nlohmann::ordered_json::array();
    for (const storage::SensorErrorRow &r : v.sensor_errors) {
        if (is_noise_model(r)) {
            noise.push_back({{"name", r.name.substr(storage::kNoiseModelPrefix.size())},
                             {"value", r.value},
                             {"std", r.std},
                             {"unit", r.unit}});
        } else {
            errors.push_back(parameter_json(adjust::EstimatedParameter{r.name, r.value, r.std, r.unit}));
        }
    }
    j["sensor_errors"] = std::move(errors);
    j["noise_model"] = std::move(noise);
    if (v.accuracy) {
        static const char *const ned[3] = {"n", "e", "d"};
        static const char *const rpy[3] = {"roll", "pitch", "yaw"};
        const TrajectoryStdStatistics &a = *v.accuracy;
        j["accuracy"] = {{"epochs", a.epochs},
                         {"std_pos_m", component_json(a.pos_ned_m, ned, 1.0)},
                         {"std_pos_horizontal_m", statistic_json(a.pos_horizontal_m, 1.0)},
                         {"std_vel_mps", component_json(a.vel_ned_mps, ned, 1.0)},
                         {"std_rpy_deg", component_json(a.rpy_rad, rpy, kRadToDeg)}};
    } else {
        j["accuracy"] = nullptr;
    }
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const storage::SolutionRow &r : v.all) {
        list.push_back({{"id", r.id},
                        {"status", std::string(storage::to_string(r.status))},
                        {"created_utime", r.created_utime},
                        {"created_utc", format_utc_iso(r.created_utime)},
                        {"message", r.message}});
    }
    j["solutions"] = std::move(list);
    return j;
}

void print_statistic(const char *label, const StdStatistic &s, double factor, const char *unit) {
    std::printf("  %-22s %10.4f %10.4f %10.4f %10.4f  %s  (max at %s)\n", label, s.mean * factor, s.rms * factor,
                s.min * factor, s.max * factor, unit, format_gps_week_sow(s.max_utime).c_str());
}

void print_text(const ShownSolution &v) {
    const storage::SolutionRow &s = v.solution;
    std::printf("mission %s (platform %s, state %s)\n", v.mission.name.c_str(), v.mission.source.c_str(),
                std::string(storage::to_string(v.mission.state)).c_str());
    if (s.status == storage::SolutionStatus::Failed) {
        std::printf("solution %lld FAILED (stored %s): %s\n", static_cast<long long>(s.id),
                    format_utc_iso(s.created_utime).c_str(), s.message.c_str());
        std::printf("processing time: %s s\n", num(s.processing_time_s, "%.3f").c_str());
    } else {
        std::printf("solution %lld: ok (stored %s)\n", static_cast<long long>(s.id),
                    format_utc_iso(s.created_utime).c_str());
        std::printf("input: %lld IMU samples (%lld missing, bridged), %lld DGPS epochs; %lld trajectory epochs\n",
                    static_cast<long long>(s.imu_samples), static_cast<long long>(s.imu_missing),
                    static_cast<long long>(s.dgps_epochs), static_cast<long long>(s.trajectory_epochs));
        if (s.input) {
            for (const std::string &line : input_figure_lines(input_figures(*s.input))) {
                std::printf("  %s\n", line.c_str());
            }
        }
        std::printf("iterations: %d, converged: %s\n", s.iterations, s.converged ? "yes" : "NO");
        std::printf("sigma0: %s; global test: %s\n", num(s.sigma0, "%.4f").c_str(),
                    !s.global_test_passed ? "not made" : (*s.global_test_passed ? "passed" : "FAILED"));
        std::printf("DGPS residual RMS N/E/D: %s %s %s m; rejected epochs: %lld of %lld\n",
                    num(s.residual_rms_ned_m[0], "%.4f").c_str(), num(s.residual_rms_ned_m[1], "%.4f").c_str(),
                    num(s.residual_rms_ned_m[2], "%.4f").c_str(), static_cast<long long>(s.dgps_rejected),
                    static_cast<long long>(s.dgps_epochs));
        for (const int64_t t : v.rejected_utimes) {
            std::printf("  rejected at %s (%s)\n", format_gps_week_sow(t).c_str(), format_utc_iso(t).c_str());
        }
        std::printf("lever arm (antenna minus IMU centre, body FRD): %s %s %s m\n",
                    num(s.lever_arm_m[0], "%.4f").c_str(), num(s.lever_arm_m[1], "%.4f").c_str(),
                    num(s.lever_arm_m[2], "%.4f").c_str());
        bool header = false, noise_header = false;
        for (const storage::SensorErrorRow &r : v.sensor_errors) {
            if (is_noise_model(r)) {
                if (!noise_header) {
                    std::printf("noise model of the smoother (value +- std):\n");
                    noise_header = true;
                }
                std::printf("  %-27s %12.5g +- %-10.3g %s\n", r.name.substr(storage::kNoiseModelPrefix.size()).c_str(),
                            r.value, r.std, r.unit.c_str());
                continue;
            }
            if (!header) {
                std::printf("estimated sensor errors (value +- std):\n");
                header = true;
            }
            const DisplayParameter d = display(r);
            std::printf("  %-16s %+12.5g +- %-10.3g %s%s\n", d.name.c_str(), d.value, d.std, d.unit.c_str(),
                        is_lever_arm(r) ? " (lever arm)" : "");
        }
        if (!header) {
            std::printf("estimated sensor errors: none\n");
        }
        if (v.accuracy) {
            const TrajectoryStdStatistics &a = *v.accuracy;
            std::printf("accuracy: std over %lld epochs        mean        rms        min        max\n",
                        static_cast<long long>(a.epochs));
            print_statistic("position north", a.pos_ned_m[0], 1.0, "m");
            print_statistic("position east", a.pos_ned_m[1], 1.0, "m");
            print_statistic("position down", a.pos_ned_m[2], 1.0, "m");
            print_statistic("position horizontal", a.pos_horizontal_m, 1.0, "m");
            print_statistic("velocity north", a.vel_ned_mps[0], 1.0, "m/s");
            print_statistic("velocity east", a.vel_ned_mps[1], 1.0, "m/s");
            print_statistic("velocity down", a.vel_ned_mps[2], 1.0, "m/s");
            print_statistic("roll", a.rpy_rad[0], kRadToDeg, "deg");
            print_statistic("pitch", a.rpy_rad[1], kRadToDeg, "deg");
            print_statistic("yaw", a.rpy_rad[2], kRadToDeg, "deg");
        }
        std::printf("processing time: %s s\n", num(s.processing_time_s, "%.3f").c_str());
        if (!s.message.empty()) {
            std::printf("note: %s\n", s.message.c_str());
        }
    }
    std::printf("solutions of mission %s:\n", v.mission.name.c_str());
    std::printf("  %6s  %-6s  %-24s  %s\n", "ID", "STATUS", "STORED (UTC)", "MESSAGE");
    for (const storage::SolutionRow &r : v.all) {
        std::printf("  %6lld  %-6s  %-24s  %s\n", static_cast<long long>(r.id),
                    std::string(storage::to_string(r.status)).c_str(), format_utc_iso(r.created_utime).c_str(),
                    r.message.c_str());
    }
}

int run_show(const ShowOptions &o) {
    const std::unique_ptr<storage::Database> db = open_database(o.db);
    ShownSolution v;
    v.mission = find_mission(*db, o.mission);
    v.solution = choose_solution(*db, v.mission, o.solution_id);
    storage::SolutionRepo repo(*db);
    v.all = repo.list(v.mission.id);
    if (v.solution.status == storage::SolutionStatus::Ok) {
        v.sensor_errors = repo.sensor_errors(v.solution.id);
        for (const storage::DgpsResidualRow &r : repo.residuals(v.solution.id)) {
            if (r.rejected) {
                v.rejected_utimes.push_back(r.utime);
            }
        }
        StdStatisticsAccumulator acc;
        repo.for_each_epoch(v.solution.id, storage::TimeRange::all(),
                            [&acc](const storage::TrajectoryEpochRow &e) { acc.add(e); });
        const TrajectoryStdStatistics stats = acc.result();
        if (stats.epochs > 0) {
            v.accuracy = stats;
        }
    }
    if (o.json) {
        std::cout << show_json(v).dump(2) << "\n";
    } else {
        print_text(v);
    }
    return 0;
}

} // namespace

Command add_show_command(CLI::App &app) {
    auto o = std::make_shared<ShowOptions>();
    CLI::App *sub = app.add_subcommand("show", "The summary of a mission's solution and the list of its solutions");
    sub->add_option("mission", o->mission, "Mission name")->required();
    sub->add_option("--solution", o->solution_id, "Solution id (default: the newest good one)");
    add_database_options(*sub, o->db);
    sub->add_flag("--json", o->json, "Print one JSON object");
    return {sub, [o] { return run_show(*o); }};
}

} // namespace geotraj::client
