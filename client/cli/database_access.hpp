// How a client command finds and opens the database geotrajd writes, and picks the mission
// and solution the user named. The file is always opened read-only.
#pragma once

#include "service/daemon_config.hpp"
#include "storage/database.hpp"
#include "storage/mission.hpp"
#include "storage/solution.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace geotraj::client {

struct DatabaseOptions {
    std::string db_path;     // --db FILE
    std::string config_path; // --config FILE (geotrajd's YAML config)
};

// Registers --db FILE and --config FILE on a subcommand.
void add_database_options(CLI::App &cmd, DatabaseOptions &opts);

// geotrajd's config as the client sees it: --config; else geotrajd's installed config
// (/etc/geotraj/geotrajd.yaml) when it exists; else geotrajd's defaults.
service::DaemonConfig load_client_config(const DatabaseOptions &opts);

// The database file: --db; else the `database` key of --config; else that of geotrajd's
// installed config (/etc/geotraj/geotrajd.yaml) when it exists; else geotrajd's default
// /var/lib/geotraj/geotraj.sqlite.
std::filesystem::path resolve_database_path(const DatabaseOptions &opts);

// Opens the resolved file read-only. Throws std::runtime_error("cannot open database FILE:
// <reason>") when it is missing, not a geotraj database or of a newer schema.
std::unique_ptr<storage::Database> open_database(const DatabaseOptions &opts);

// Throws std::runtime_error("no mission named 'X' in FILE").
storage::MissionRow find_mission(storage::Database &db, std::string_view name);

// The solution a command works on: `solution_id` when given (it must belong to the mission),
// else the newest solution with status ok. Throws std::runtime_error with one sentence:
// "mission 'X' has no solution yet (state: recording)", "mission 'X' has no solution N",
// "mission 'X' has no good solution: the latest, N, failed: <reason>", or, for a given
// failed solution, "solution N of mission 'X' failed: <reason>".
storage::SolutionRow select_solution(storage::Database &db, const storage::MissionRow &mission,
                                     std::optional<int64_t> solution_id);

} // namespace geotraj::client
