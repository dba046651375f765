// `geotraj process MISSION [--set key=value ...] [--wait]`: asks geotrajd over LCM to
// (re)process a closed mission (mission_t REPROCESS with the overrides as settings). geotrajd
// queues a new job and keeps every earlier solution. The command confirms the job in the
// database; with --wait it blocks until the job's solution is published and prints it. The
// request's source names the requester (--as, by default the user's login name): geotrajd acts
// on it only when that name is in its recorder.control_sources (or the list is empty).
#include "client/cli/adjust_config_file.hpp"
#include "client/cli/database_access.hpp"
#include "client/cli/progress.hpp"
#include "client/cli/service_link.hpp"
#include "client/cli/time_arg.hpp"
#include "client/commands/command.hpp"
#include "service/adjust/adjust_config.hpp"
#include "storage/clock.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"

#include <geotraj/mission_t.hpp>
#include <geotraj/solution_t.hpp>

#include <nlohmann/json.hpp>

#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace geotraj::client {

namespace {

using namespace std::chrono_literals;

struct ProcessOptions {
    ServiceOptions service;
    std::string mission;
    std::vector<std::string> settings; // key=value
    bool wait = false;
    bool json = false;
    double timeout_s = -1.0; // < 0: the default of the mode
    std::string requester;   // empty: the login name
};

// The name of the user running the command (the passwd entry of the effective uid).
std::string login_name() {
    if (const passwd *pw = getpwuid(geteuid()); pw != nullptr && pw->pw_name != nullptr && *pw->pw_name != '\0') {
        return pw->pw_name;
    }
    return "uid" + std::to_string(geteuid());
}

std::string seconds_text(double s) {
    std::ostringstream out;
    out << s;
    return out.str();
}

// The --set overrides as (key, value), each checked by the engine's own parser.
storage::Settings checked_settings(const std::vector<std::string> &key_values) {
    adjust::AdjustConfig config;
    storage::Settings settings;
    for (const std::string &kv : key_values) {
        apply_key_value(config, kv); // throws naming the key
        const size_t eq = kv.find('=');
        settings[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    adjust::validate(config);
    return settings;
}

geotraj::mission_t reprocess_request(const storage::MissionRow &mission, const storage::Settings &settings,
                                     const std::string &requester) {
    geotraj::mission_t msg{};
    msg.utime = storage::system_clock_utime();
    msg.mission = mission.name;
    msg.source = requester; // for REPROCESS the source names who asks (service/recorder/source_filter.hpp)
    msg.action = geotraj::mission_t::REPROCESS;
    msg.num_settings = static_cast<int32_t>(settings.size());
    for (const auto &[key, value] : settings) {
        msg.setting_keys.push_back(key);
        msg.setting_values.push_back(value);
    }
    return msg;
}

nlohmann::json solution_json(const geotraj::solution_t &s) {
    nlohmann::json errors = nlohmann::json::array();
    for (size_t i = 0; i < static_cast<size_t>(s.num_errors); ++i) {
        errors.push_back({{"name", s.error_names[i]}, {"value", s.error_values[i]}, {"std", s.error_std[i]}});
    }
    return {{"mission", s.mission},
            {"solution_id", s.solution_id},
            {"status", s.status == geotraj::solution_t::STATUS_OK ? "ok" : "failed"},
            {"message", s.message},
            {"imu_samples", s.imu_samples},
            {"imu_missing", s.imu_missing},
            {"dgps_epochs", s.dgps_epochs},
            {"dgps_rejected", s.dgps_rejected},
            {"trajectory_epochs", s.trajectory_epochs},
            {"chunk_count", s.chunk_count},
            {"iterations", s.iterations},
            {"converged", s.converged},
            {"sigma0", s.sigma0},
            {"residual_rms_ned_m", {s.residual_rms_ned_m[0], s.residual_rms_ned_m[1], s.residual_rms_ned_m[2]}},
            {"sensor_errors", errors},
            {"processing_time_s", s.processing_time_s}};
}

void print_solution(const geotraj::solution_t &s) {
    std::cout << "mission " << s.mission << ": solution " << s.solution_id << " "
              << (s.status == geotraj::solution_t::STATUS_OK ? "ok" : "FAILED") << "\n";
    if (!s.message.empty()) {
        std::cout << "  " << s.message << "\n";
    }
    if (s.status != geotraj::solution_t::STATUS_OK) {
        return;
    }
    std::cout << "  " << s.iterations << " iterations, " << (s.converged ? "converged" : "NOT converged") << ", sigma0 "
              << s.sigma0 << "\n";
    std::cout << "  IMU samples " << s.imu_samples << " (missing " << s.imu_missing << "), DGPS epochs "
              << s.dgps_epochs << " (rejected " << s.dgps_rejected << "), trajectory epochs " << s.trajectory_epochs
              << " in " << s.chunk_count << " chunks\n";
    std::cout << "  DGPS residual RMS N/E/D: " << s.residual_rms_ned_m[0] << " / " << s.residual_rms_ned_m[1] << " / "
              << s.residual_rms_ned_m[2] << " m\n";
    std::cout << "  processing time " << s.processing_time_s << " s (geotraj show " << s.mission
              << " for the sensor errors and accuracy)\n";
}

int run_process(const ProcessOptions &o) {
    const storage::Settings settings = checked_settings(o.settings);
    const auto db = open_database(o.service.db);
    const storage::MissionRow mission = find_mission(*db, o.mission);
    if (mission.state == storage::MissionState::Recording) {
        throw std::runtime_error("mission '" + mission.name + "' is still recording: it is processed when it closes");
    }
    storage::JobQueue jobs(*db);
    int64_t last_job_id = 0;
    for (const storage::JobRow &j : jobs.jobs_of(mission.id)) {
        last_job_id = std::max(last_job_id, j.id);
    }

    const ServiceEndpoint endpoint = resolve_endpoint(o.service);
    const auto lcm = connect(endpoint);
    Inbox<geotraj::solution_t> solutions(*lcm, endpoint.solution_channel); // before asking: miss nothing
    const geotraj::mission_t request =
        reprocess_request(mission, settings, o.requester.empty() ? login_name() : o.requester);
    if (lcm->publish(endpoint.mission_channel, &request) != 0) {
        throw std::runtime_error("publishing the request on " + endpoint.mission_channel + " failed");
    }

    const double timeout_s = o.timeout_s >= 0.0 ? o.timeout_s : (o.wait ? 3600.0 : 30.0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(std::llround(timeout_s * 1e3));
    const auto left = [&] {
        return std::max(
            0ms, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
    };
    // geotrajd queues the job in the database; a read-only connection sees each commit.
    std::optional<storage::JobRow> job;
    const auto find_job = [&] {
        for (const storage::JobRow &j : jobs.jobs_of(mission.id)) {
            if (j.id > last_job_id) {
                job = j;
            }
        }
        return job.has_value();
    };
    if (!pump_until(*lcm, find_job, left())) {
        throw std::runtime_error("geotrajd did not queue the request within " + seconds_text(timeout_s) +
                                 " s: is it running and listening on " + endpoint.mission_channel + " at " +
                                 endpoint.lcm_url + " (geotraj status)?");
    }
    if (!o.wait) {
        if (o.json) {
            std::cout << nlohmann::json{{"mission", mission.name}, {"job_id", job->id}, {"settings", settings}}.dump(2)
                      << "\n";
        } else {
            std::cout << "mission " << mission.name << ": job " << job->id << " queued\n";
        }
        return 0;
    }

    // Wait for the job to end, then for its solution_t (published right after the store).
    // On a terminal, a line with the job's state and the seconds waited.
    std::unique_ptr<Progress> progress;
    std::optional<storage::JobState> shown_state;
    const auto started = std::chrono::steady_clock::now();
    const auto job_finished = [&] {
        const int64_t job_id = job->id;
        job = jobs.find(job_id);
        if (!job) {
            throw std::runtime_error("job " + std::to_string(job_id) + " of mission '" + mission.name +
                                     "' is no longer in the database");
        }
        if (job->state != shown_state) {
            shown_state = job->state;
            progress.reset(); // ends the previous line
            progress = std::make_unique<Progress>(
                "job " + std::to_string(job->id) + " " + std::string(storage::to_string(job->state)), 0, "s waited");
        }
        progress->update(
            std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - started).count());
        return job->state == storage::JobState::Done || job->state == storage::JobState::Failed;
    };
    const bool finished = pump_until(*lcm, job_finished, left());
    progress.reset();
    if (!finished) {
        throw std::runtime_error("job " + std::to_string(job->id) + " of mission '" + mission.name +
                                 "' did not finish within " + seconds_text(timeout_s) + " s (it is " +
                                 std::string(storage::to_string(job->state)) + ")");
    }
    const auto published = [&]() -> const geotraj::solution_t * {
        for (const geotraj::solution_t &s : solutions.messages()) {
            if (s.mission == mission.name && job->solution_id && s.solution_id == *job->solution_id) {
                return &s;
            }
        }
        return nullptr;
    };
    if (!pump_until(
            *lcm, [&] { return published() != nullptr; }, std::min(left(), std::chrono::milliseconds(30s)))) {
        throw std::runtime_error("job " + std::to_string(job->id) + " of mission '" + mission.name + "' ended " +
                                 std::string(storage::to_string(job->state)) +
                                 " but its solution was not received on " + endpoint.solution_channel +
                                 (job->error_message.empty() ? "" : ": " + job->error_message));
    }
    const geotraj::solution_t &s = *published();
    if (o.json) {
        std::cout << solution_json(s).dump(2) << "\n";
    } else {
        print_solution(s);
    }
    if (s.status != geotraj::solution_t::STATUS_OK) {
        throw std::runtime_error("processing mission '" + mission.name + "' failed: " + s.message);
    }
    return 0;
}

} // namespace

Command add_process_command(CLI::App &app) {
    auto opts = std::make_shared<ProcessOptions>();
    CLI::App *cmd = app.add_subcommand(
        "process", "Ask geotrajd to (re)process a mission with other settings; earlier solutions are kept");
    cmd->add_option("mission", opts->mission, "mission name")->required();
    add_service_options(*cmd, opts->service);
    cmd->add_option("--set", opts->settings, "override one engine setting for this run, key=value (repeatable)");
    cmd->add_flag("--wait", opts->wait, "block until the solution is published and print its summary");
    cmd->add_flag("--json", opts->json, "print JSON");
    cmd->add_option(
        "--as", opts->requester,
        "the name the request is sent under (geotrajd's recorder.control_sources; default: your login name)");
    cmd->add_option("--timeout", opts->timeout_s,
                    "seconds to wait for geotrajd (default 30; with --wait 3600, for the whole job)")
        ->check(CLI::NonNegativeNumber);
    return {cmd, [opts] { return run_process(*opts); }};
}

} // namespace geotraj::client
