// Opening geotrajd's database read-only and choosing the mission and solution of a command.
#include "client/cli/database_access.hpp"

#include "service/daemon_config.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"

#include <exception>
#include <stdexcept>
#include <system_error>

namespace geotraj::client {

void add_database_options(CLI::App &cmd, DatabaseOptions &opts) {
    cmd.add_option("--db", opts.db_path,
                   "SQLite database of geotrajd (default: `database` of --config, else of " +
                       std::string(service::kDefaultConfigPath) + ", else /var/lib/geotraj/geotraj.sqlite)");
    cmd.add_option("--config", opts.config_path, "geotrajd's YAML config, for the database path");
}

service::DaemonConfig load_client_config(const DatabaseOptions &opts) {
    if (!opts.config_path.empty()) {
        return service::load_config(opts.config_path);
    }
    std::error_code ec;
    if (std::filesystem::exists(service::kDefaultConfigPath, ec)) {
        return service::load_config(service::kDefaultConfigPath);
    }
    return service::load_config(""); // the defaults
}

std::filesystem::path resolve_database_path(const DatabaseOptions &opts) {
    return opts.db_path.empty() ? std::filesystem::path(load_client_config(opts).database)
                                : std::filesystem::path(opts.db_path);
}

std::unique_ptr<storage::Database> open_database(const DatabaseOptions &opts) {
    const std::filesystem::path path = resolve_database_path(opts);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        throw std::runtime_error("cannot open database " + path.string() + ": no such file");
    }
    try {
        return std::make_unique<storage::Database>(path, storage::OpenMode::ReadOnly);
    } catch (const std::exception &e) {
        throw std::runtime_error("cannot open database " + path.string() + ": " + e.what());
    }
}

storage::MissionRow find_mission(storage::Database &db, std::string_view name) {
    std::optional<storage::MissionRow> mission = storage::MissionRepo(db).find_by_name(name);
    if (!mission) {
        throw std::runtime_error("no mission named '" + std::string(name) + "' in " + db.path());
    }
    return *mission;
}

storage::SolutionRow select_solution(storage::Database &db, const storage::MissionRow &mission,
                                     std::optional<int64_t> solution_id) {
    storage::SolutionRepo solutions(db);
    const std::string who = "mission '" + mission.name + "'";
    if (solution_id) {
        std::optional<storage::SolutionRow> s = solutions.find(*solution_id);
        if (!s || s->mission_id != mission.id) {
            throw std::runtime_error(who + " has no solution " + std::to_string(*solution_id));
        }
        if (s->status != storage::SolutionStatus::Ok) {
            throw std::runtime_error("solution " + std::to_string(s->id) + " of " + who + " failed: " + s->message);
        }
        return *s;
    }
    const std::vector<storage::SolutionRow> all = solutions.list(mission.id);
    for (auto it = all.rbegin(); it != all.rend(); ++it) {
        if (it->status == storage::SolutionStatus::Ok) {
            return *it;
        }
    }
    if (all.empty()) {
        throw std::runtime_error(
            who + " has no solution yet (state: " + std::string(storage::to_string(mission.state)) + ")");
    }
    throw std::runtime_error(who + " has no good solution: the latest, " + std::to_string(all.back().id) +
                             ", failed: " + all.back().message);
}

} // namespace geotraj::client
