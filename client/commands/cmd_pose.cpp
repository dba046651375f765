// `geotraj pose MISSION --at T`: position, velocity and attitude of the IMU centre with their
// std at any time T of a stored solution (client/trajectory/trajectory_interpolation.hpp), T in GPS
// seconds of week (with --gps-week) or UTC ISO 8601. Reads only the epochs around T.
// --crs / --height add the position in the user's map frame (client/trajectory/map_frame.hpp).
#include "client/cli/database_access.hpp"
#include "client/cli/gps_time_text.hpp"
#include "client/cli/time_arg.hpp"
#include "client/commands/command.hpp"
#include "client/commands/map_frame_option.hpp"
#include "client/formats/pose_json.hpp"
#include "client/trajectory/trajectory_reader.hpp"

#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace geotraj::client {

namespace {

struct PoseOptions {
    DatabaseOptions db;
    std::string mission;
    std::string at;
    std::optional<int> gps_week;
    std::optional<int64_t> solution_id;
    bool json = false;
    MapFrameSpec map;
};

int run_pose(const PoseOptions &o) {
    const std::optional<MapFrame> frame = map_frame_of(o.map);
    const std::unique_ptr<storage::Database> db = open_database(o.db);
    const storage::MissionRow mission = find_mission(*db, o.mission);
    const storage::SolutionRow solution = select_solution(*db, mission, o.solution_id);
    const int64_t utime = parse_time_arg(o.at, o.gps_week);
    const bool as_sow = is_gps_sow_text(o.at);
    TrajectoryReader trajectory(*db, solution, mission.name);
    const InterpolatedPose pose = trajectory.pose_or_throw(utime, o.at, as_sow);
    if (o.json) {
        nlohmann::ordered_json j;
        j["mission"] = mission.name;
        j["solution"] = solution.id;
        j.update(pose_json(pose));
        if (frame) {
            j.update(map_pose_json(frame->to_map(pose.pos), frame->projected(), frame->name()));
        }
        std::cout << j.dump(2) << "\n";
    } else {
        std::cout << "mission " << mission.name << ", solution " << solution.id << "\n" << format_pose(pose);
        if (frame) {
            std::cout << format_map_pose(frame->to_map(pose.pos), frame->projected(), frame->name());
        }
    }
    return 0;
}

} // namespace

Command add_pose_command(CLI::App &app) {
    auto o = std::make_shared<PoseOptions>();
    CLI::App *sub = app.add_subcommand(
        "pose", "Position, velocity and attitude with their std at a time T, interpolated in a stored solution");
    sub->add_option("mission", o->mission, "Mission name")->required();
    sub->add_option("--at", o->at, "The time: GPS seconds of week (with --gps-week) or UTC, 2026-01-05T12:34:56.5Z")
        ->required();
    sub->add_option("--gps-week", o->gps_week, "GPS week of a seconds-of-week time")->check(CLI::Range(0, 100000));
    sub->add_option("--solution", o->solution_id, "Solution id (default: the newest good one)");
    add_database_options(*sub, o->db);
    sub->add_flag("--json", o->json, "Print one JSON object");
    add_map_frame_options(*sub, o->map);
    return {sub, [o] { return run_pose(*o); }};
}

} // namespace geotraj::client
