// `geotraj status [--watch] [--json]`: geotrajd's heartbeat (status_t): open missions,
// message counters, the writer's queue and the jobs. Without --watch it prints the next
// heartbeat and exits; with --watch it prints every one until interrupted.
#include "client/cli/service_link.hpp"
#include "client/cli/time_arg.hpp"
#include "client/commands/command.hpp"

#include <geotraj/status_t.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace geotraj::client {

namespace {

struct StatusOptions {
    ServiceOptions service;
    bool watch = false;
    bool json = false;
    double timeout_s = 3.0;
};

nlohmann::json to_json(const geotraj::status_t &s) {
    nlohmann::json open = nlohmann::json::array();
    for (int i = 0; i < s.num_open; ++i) {
        open.push_back(
            {{"name", s.open_missions[static_cast<size_t>(i)]}, {"platform", s.open_sources[static_cast<size_t>(i)]}});
    }
    return {
        {"utime", s.utime},
        {"utc", format_utc_iso(s.utime)},
        {"uptime_s", s.uptime_s},
        {"open_missions", open},
        {"imu_received", s.imu_received},
        {"dgps_received", s.dgps_received},
        {"imu_stored", s.imu_stored},
        {"dgps_stored", s.dgps_stored},
        {"rejected",
         {{"undecodable", s.rejected_undecodable},
          {"invalid", s.rejected_invalid},
          {"duplicate", s.rejected_duplicate},
          {"conflicting", s.rejected_conflicting},
          {"out_of_order", s.rejected_out_of_order},
          {"implausible_time", s.rejected_implausible_time},
          {"no_mission", s.rejected_no_mission},
          {"queue_full", s.rejected_queue_full},
          {"source_not_allowed", s.rejected_source_not_allowed},
          {"control_not_allowed", s.rejected_control_not_allowed}}},
        {"missing_by_seq", s.missing_by_seq},
        {"imu_time_gaps", s.imu_time_gaps},
        {"queue_depth", s.queue_depth},
        {"jobs",
         {{"queued", s.jobs_queued}, {"running", s.jobs_running}, {"done", s.jobs_done}, {"failed", s.jobs_failed}}}};
}

std::string uptime_text(double s) {
    const auto total = static_cast<long long>(std::floor(s));
    char buf[64];
    std::snprintf(buf, sizeof buf, "%lldh %02lldm %02llds", total / 3600, total / 60 % 60, total % 60);
    return buf;
}

void print_text(const geotraj::status_t &s) {
    std::cout << "geotrajd up " << uptime_text(s.uptime_s) << ", heartbeat " << format_utc_iso(s.utime) << "\n";
    std::cout << "open missions: " << s.num_open << "\n";
    for (int i = 0; i < s.num_open; ++i) {
        std::cout << "  " << s.open_missions[static_cast<size_t>(i)] << " (platform "
                  << s.open_sources[static_cast<size_t>(i)] << ")\n";
    }
    std::cout << "received: " << s.imu_received << " IMU, " << s.dgps_received << " DGPS; stored: " << s.imu_stored
              << " IMU, " << s.dgps_stored << " DGPS\n";
    std::cout << "rejected: " << s.rejected_undecodable << " undecodable, " << s.rejected_invalid << " invalid, "
              << s.rejected_duplicate << " duplicate, " << s.rejected_conflicting << " conflicting, "
              << s.rejected_out_of_order << " out of order, " << s.rejected_implausible_time << " implausible time, "
              << s.rejected_no_mission << " outside a mission, " << s.rejected_queue_full << " queue full, "
              << s.rejected_source_not_allowed << " source not allowed, " << s.rejected_control_not_allowed
              << " control not allowed\n";
    std::cout << "missing by sequence number: " << s.missing_by_seq << "; IMU time gaps: " << s.imu_time_gaps << "\n";
    std::cout << "writer queue: " << s.queue_depth << " messages\n";
    std::cout << "jobs: " << s.jobs_queued << " queued, " << s.jobs_running << " running, " << s.jobs_done << " done, "
              << s.jobs_failed << " failed\n";
}

std::string seconds_text(double s) {
    std::ostringstream out;
    out << s;
    return out.str();
}

int run_status(const StatusOptions &o) {
    const ServiceEndpoint endpoint = resolve_endpoint(o.service);
    const auto lcm = connect(endpoint);
    Inbox<geotraj::status_t> inbox(*lcm, endpoint.status_channel);
    const auto timeout = std::chrono::milliseconds(std::llround(o.timeout_s * 1000.0));
    const std::string silence = "no heartbeat from geotrajd on " + endpoint.status_channel + " at " + endpoint.lcm_url +
                                " within " + seconds_text(o.timeout_s) + " s: is it running?";
    bool silent = false; // --watch: the silence was reported and not yet ended
    do {
        if (!pump_until(
                *lcm, [&] { return !inbox.messages().empty(); }, timeout)) {
            if (!o.watch) {
                throw std::runtime_error(silence);
            }
            if (!silent) {
                std::cerr << "geotraj status: " << silence << " (still watching)\n";
                silent = true;
            }
            continue;
        }
        silent = false;
        for (const geotraj::status_t &s : inbox.messages()) {
            if (o.json) {
                std::cout << to_json(s).dump(o.watch ? -1 : 2) << "\n"; // --watch: one object per line
            } else {
                print_text(s);
                if (o.watch) {
                    std::cout << "\n";
                }
            }
            std::cout.flush();
            if (!o.watch) {
                break;
            }
        }
        inbox.messages().clear();
    } while (o.watch);
    return 0;
}

} // namespace

Command add_status_command(CLI::App &app) {
    auto opts = std::make_shared<StatusOptions>();
    CLI::App *cmd =
        app.add_subcommand("status", "The heartbeat of geotrajd: open missions, message counters, queue and jobs");
    add_service_options(*cmd, opts->service);
    cmd->add_flag("--watch", opts->watch, "print every heartbeat until interrupted (Ctrl-C)");
    cmd->add_flag("--json", opts->json, "print JSON (with --watch: one object per line)");
    cmd->add_option("--timeout", opts->timeout_s, "seconds to wait for a heartbeat (default 3)")
        ->check(CLI::PositiveNumber);
    return {cmd, [opts] { return run_status(*opts); }};
}

} // namespace geotraj::client
