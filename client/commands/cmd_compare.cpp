// `geotraj compare MISSION --truth TRUTH.nav [--solution ID] [--json]`: the accuracy of a
// stored solution against a truth trajectory (e.g. the simulator's, from `geotraj simulate
// --truth`): RMS and maximum errors of position, velocity and attitude, the same figures
// `geotraj adjust --truth` prints.
#include "client/cli/database_access.hpp"
#include "client/commands/command.hpp"
#include "client/formats/truth_nav.hpp"
#include "client/report/adjust_report.hpp"
#include "client/trajectory/stored_trajectory.hpp"
#include "client/trajectory/truth_comparison.hpp"
#include "service/nav/time.hpp"
#include "storage/solution_repo.hpp"

#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace geotraj::client {

namespace {

struct CompareOptions {
    DatabaseOptions db;
    std::string mission;
    std::optional<int64_t> solution_id;
    std::string truth_path;
    std::optional<int> gps_week;
    bool json = false;
};

int run_compare(const CompareOptions &o) {
    const auto db = open_database(o.db);
    const storage::MissionRow mission = find_mission(*db, o.mission);
    const storage::SolutionRow solution = select_solution(*db, mission, o.solution_id);
    const std::vector<adjust::TrajectoryEpoch> trajectory =
        to_trajectory(storage::SolutionRepo(*db).epochs(solution.id));
    if (trajectory.empty()) {
        throw std::runtime_error("solution " + std::to_string(solution.id) + " of mission '" + mission.name +
                                 "' has no trajectory epochs");
    }
    // Times of a truth file without a week column are taken in the solution's GPS week.
    const int week = o.gps_week.value_or(static_cast<int>(nav::gps_week_of(trajectory.front().state.utime)));
    const TruthComparison c = compare_to_truth(read_truth_nav(o.truth_path, week), trajectory);
    if (o.json) {
        nlohmann::ordered_json j;
        j["mission"] = mission.name;
        j["solution_id"] = solution.id;
        j["truth"] = truth_comparison_json(c);
        std::cout << j.dump(2) << "\n";
    } else {
        std::cout << "mission " << mission.name << ", solution " << solution.id << ", against " << o.truth_path << "\n"
                  << format_truth_table(c);
    }
    return 0;
}

} // namespace

Command add_compare_command(CLI::App &app) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App *cmd =
        app.add_subcommand("compare", "Accuracy of a stored solution against a truth trajectory (RMS and max errors)");
    cmd->add_option("mission", o->mission, "mission name")->required();
    cmd->add_option("--truth", o->truth_path, "truth .nav file (11 columns, or 10 without the week)")->required();
    cmd->add_option("--gps-week", o->gps_week,
                    "GPS week of a truth file without a week column (default: the "
                    "solution's)")
        ->check(CLI::Range(0, 100000));
    cmd->add_option("--solution", o->solution_id, "solution id (default: the newest good one)");
    cmd->add_flag("--json", o->json, "print JSON");
    add_database_options(*cmd, o->db);
    return {cmd, [o] { return run_compare(*o); }};
}

} // namespace geotraj::client
