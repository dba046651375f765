// `geotraj missions`: the missions of the database with what they hold, as a table or JSON.
//
// state is one of recording, closed, processing, processed, failed — or aborted: a mission
// whose recording was abandoned (storage/mission.hpp) and that will not be processed.
// start/end are the first and last sample (IMU or DGPS); a mission without samples has none.
// --json prints an array of objects with the keys
//   name, id, platform, state, imu_samples, dgps_fixes, start_utime, end_utime (µs, GPS time
//   scale, or null), start_gps_week, start_gps_sow, start_utc, end_gps_week, end_gps_sow,
//   end_utc, opened_utime, closed_utime (or null), latest_solution (id of the newest solution
//   of any status, or null), latest_solution_status ("ok", "failed" or null),
//   latest_ok_solution (id or null).
#include "client/cli/database_access.hpp"
#include "client/cli/gps_time_text.hpp"
#include "client/cli/time_arg.hpp"
#include "client/commands/command.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

namespace {

struct MissionsOptions {
    DatabaseOptions db;
    bool json = false;
};

nlohmann::ordered_json optional_json(const std::optional<int64_t> &v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

void time_json(nlohmann::ordered_json &j, const std::string &prefix, const std::optional<int64_t> &utime) {
    j[prefix + "_utime"] = optional_json(utime);
    if (utime) {
        const GpsWeekSow g = gps_week_sow(*utime);
        j[prefix + "_gps_week"] = g.week;
        j[prefix + "_gps_sow"] = g.sow_s;
        j[prefix + "_utc"] = format_utc_iso(*utime);
    } else {
        j[prefix + "_gps_week"] = nullptr;
        j[prefix + "_gps_sow"] = nullptr;
        j[prefix + "_utc"] = nullptr;
    }
}

std::string cell_time_gps(const std::optional<int64_t> &utime) { return utime ? format_gps_week_sow(*utime) : "-"; }
std::string cell_time_utc(const std::optional<int64_t> &utime) { return utime ? format_utc_iso(*utime) : "-"; }

int run_missions(const MissionsOptions &o) {
    const std::unique_ptr<storage::Database> db = open_database(o.db);
    const std::vector<storage::MissionSummary> missions = storage::MissionRepo(*db).list();
    // The newest solution is ok exactly when it is also the newest ok one (two statuses only).
    std::vector<std::optional<std::string>> latest_status;
    for (const storage::MissionSummary &m : missions) {
        std::optional<std::string> status;
        if (m.latest_solution_id) {
            status = std::string(storage::to_string(m.latest_solution_id == m.latest_ok_solution_id
                                                        ? storage::SolutionStatus::Ok
                                                        : storage::SolutionStatus::Failed));
        }
        latest_status.push_back(status);
    }

    if (o.json) {
        nlohmann::ordered_json out = nlohmann::ordered_json::array();
        for (size_t i = 0; i < missions.size(); ++i) {
            const storage::MissionSummary &m = missions[i];
            nlohmann::ordered_json j;
            j["name"] = m.mission.name;
            j["id"] = m.mission.id;
            j["platform"] = m.mission.source;
            j["state"] = std::string(storage::to_string(m.mission.state));
            j["imu_samples"] = m.imu_count;
            j["dgps_fixes"] = m.dgps_count;
            time_json(j, "start", m.first_sample_utime());
            time_json(j, "end", m.last_sample_utime());
            j["opened_utime"] = m.mission.opened_utime;
            j["closed_utime"] = optional_json(m.mission.closed_utime);
            j["latest_solution"] = optional_json(m.latest_solution_id);
            j["latest_solution_status"] = latest_status[i] ? nlohmann::ordered_json(*latest_status[i]) : nullptr;
            j["latest_ok_solution"] = optional_json(m.latest_ok_solution_id);
            out.push_back(std::move(j));
        }
        std::cout << out.dump(2) << "\n";
        return 0;
    }

    std::printf("%-20s %-10s %-10s %-17s %-24s %-17s %-24s %9s %6s %s\n", "NAME", "PLATFORM", "STATE", "START (GPS)",
                "START (UTC)", "END (GPS)", "END (UTC)", "IMU", "DGPS", "LATEST SOLUTION");
    for (size_t i = 0; i < missions.size(); ++i) {
        const storage::MissionSummary &m = missions[i];
        std::string latest = "-";
        if (m.latest_solution_id) {
            latest = std::to_string(*m.latest_solution_id) + " (" + latest_status[i].value_or("?") + ")";
        }
        std::printf("%-20s %-10s %-10s %-17s %-24s %-17s %-24s %9lld %6lld %s\n", m.mission.name.c_str(),
                    m.mission.source.c_str(), std::string(storage::to_string(m.mission.state)).c_str(),
                    cell_time_gps(m.first_sample_utime()).c_str(), cell_time_utc(m.first_sample_utime()).c_str(),
                    cell_time_gps(m.last_sample_utime()).c_str(), cell_time_utc(m.last_sample_utime()).c_str(),
                    static_cast<long long>(m.imu_count), static_cast<long long>(m.dgps_count), latest.c_str());
    }
    return 0;
}

} // namespace

Command add_missions_command(CLI::App &app) {
    auto o = std::make_shared<MissionsOptions>();
    CLI::App *sub = app.add_subcommand(
        "missions", "List the missions: platform, state, first and last sample, sample counts, latest solution");
    add_database_options(*sub, o->db);
    sub->add_flag("--json", o->json, "Print a JSON array of objects (name, platform, state, imu_samples, ...)");
    return {sub, [o] { return run_missions(*o); }};
}

} // namespace geotraj::client
