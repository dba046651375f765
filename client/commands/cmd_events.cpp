// `geotraj events MISSION --times FILE`: the exterior orientation of a camera or scanner at
// each event time of the file (client/formats/event_times.hpp): the sensor's position with the lever
// arm applied and its omega/phi/kappa and roll/pitch/yaw with the boresight applied
// (client/trajectory/exterior_orientation.hpp), as CSV (client/formats/events_csv.hpp) on stdout or into --out.
// An event outside the solution fails the command naming its line.
// --crs: positions and omega/phi/kappa in the grid frame of a projected CRS (kappa from grid
// north), in the grid layout or, with --layout photogrammetry, the layout image-orientation
// imports take; --height: heights in that system. With --out, the CRS's WKT goes to a .prj
// file beside the CSV.
#include "client/cli/database_access.hpp"
#include "client/cli/output_file.hpp"
#include "client/commands/command.hpp"
#include "client/commands/map_frame_option.hpp"
#include "client/formats/event_times.hpp"
#include "client/formats/events_csv.hpp"
#include "client/trajectory/exterior_orientation.hpp"
#include "client/trajectory/trajectory_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace geotraj::client {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct EventsOptions {
    DatabaseOptions db;
    std::string mission;
    std::string times_path;
    std::optional<int> gps_week;
    std::vector<double> lever_arm_m;
    std::vector<double> boresight_deg;
    std::optional<int64_t> solution_id;
    std::string out_path;
    MapFrameSpec map;
    std::string layout = "full";
};

SensorMount mount_of(const EventsOptions &o) {
    SensorMount m;
    if (!o.lever_arm_m.empty()) {
        m.lever_arm_b_m = {o.lever_arm_m[0], o.lever_arm_m[1], o.lever_arm_m[2]};
    }
    if (!o.boresight_deg.empty()) {
        m.boresight = {o.boresight_deg[0] * kDegToRad, o.boresight_deg[1] * kDegToRad, o.boresight_deg[2] * kDegToRad};
    }
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(m.lever_arm_b_m[k])) {
            throw std::runtime_error("--lever-arm must be three finite numbers x,y,z (m, body FRD)");
        }
    }
    if (!std::isfinite(m.boresight.roll_rad) || !std::isfinite(m.boresight.pitch_rad) ||
        !std::isfinite(m.boresight.yaw_rad)) {
        throw std::runtime_error("--boresight must be three finite angles r,p,y (deg)");
    }
    return m;
}

int run_events(const EventsOptions &o) {
    const SensorMount mount = mount_of(o);
    if (o.layout != "full" && o.layout != "photogrammetry") {
        throw std::runtime_error("unknown --layout '" + o.layout + "': use full or photogrammetry");
    }
    const std::optional<MapFrame> frame = map_frame_of(o.map);
    const bool grid = frame && frame->projected();
    if (o.layout == "photogrammetry" && !grid) {
        throw std::runtime_error("--layout photogrammetry needs --crs: image orientations go in a projected CRS");
    }
    if (frame && !o.out_path.empty()) {
        check_prj_path(o.out_path);
    }
    const std::vector<EventTime> events = read_event_times(o.times_path, o.gps_week);
    const std::unique_ptr<storage::Database> db = open_database(o.db);
    const storage::MissionRow mission = find_mission(*db, o.mission);
    const storage::SolutionRow solution = select_solution(*db, mission, o.solution_id);
    TrajectoryReader trajectory(*db, solution, mission.name);

    std::ostringstream csv;
    csv << (!grid                          ? kEventsCsvHeader
            : o.layout == "photogrammetry" ? kEventsPhotogrammetryCsvHeader
                                           : kEventsGridCsvHeader)
        << "\n";
    int number = 0;
    for (const EventTime &e : events) {
        ++number;
        InterpolatedPose pose;
        try {
            pose = trajectory.pose_or_throw(e.utime, e.text, e.gps_sow);
        } catch (const std::runtime_error &ex) {
            throw std::runtime_error(o.times_path + " line " + std::to_string(e.line) + ": " + ex.what());
        }
        const ExteriorOrientation eo = exterior_orientation(pose.pos, pose.q_bn, mount);
        if (!frame) {
            csv << events_csv_row(number, e, pose, eo, eo.pos.h_m) << "\n";
            continue;
        }
        MapPoint map;
        try {
            map = frame->to_map(eo.pos);
        } catch (const std::runtime_error &ex) {
            throw std::runtime_error(o.times_path + " line " + std::to_string(e.line) + ": " + ex.what());
        }
        if (!grid) {
            csv << events_csv_row(number, e, pose, eo, map.height_m) << "\n";
        } else if (o.layout == "photogrammetry") {
            csv << events_photogrammetry_csv_row(number, e, grid_event(pose, eo, mount, map)) << "\n";
        } else {
            csv << events_grid_csv_row(number, e, eo, grid_event(pose, eo, mount, map)) << "\n";
        }
    }
    if (o.out_path.empty()) {
        std::cout << csv.str();
        return 0;
    }
    // Written under a temporary name and renamed when complete: no half-written file is left.
    OutputFile out(o.out_path);
    const std::string text = csv.str();
    std::fwrite(text.data(), 1, text.size(), out.get());
    out.check();
    out.commit();
    std::cout << number << " events of mission " << mission.name << " (solution " << solution.id << ") written to "
              << o.out_path;
    if (frame) {
        std::cout << " in " << frame->name() << ", WKT in " << write_prj(*frame, o.out_path);
    }
    std::cout << "\n";
    return 0;
}

} // namespace

Command add_events_command(CLI::App &app) {
    auto o = std::make_shared<EventsOptions>();
    CLI::App *sub = app.add_subcommand(
        "events", "Exterior orientation (position, omega/phi/kappa, roll/pitch/yaw) of a camera or scanner at "
                  "event times, as CSV");
    sub->add_option("mission", o->mission, "Mission name")->required();
    sub->add_option("--times", o->times_path,
                    "Event times, one a line: GPS seconds of week (with --gps-week) or UTC ISO 8601; '#' comments")
        ->required();
    sub->add_option("--gps-week", o->gps_week, "GPS week of seconds-of-week times")->check(CLI::Range(0, 100000));
    sub->add_option("--lever-arm", o->lever_arm_m, "Sensor projection centre minus IMU centre, x,y,z m (body FRD)")
        ->delimiter(',')
        ->expected(3);
    sub->add_option("--boresight", o->boresight_deg,
                    "Sensor mount frame to body rotation, roll,pitch,yaw deg (ZYX: C_s^b = Rz(y) Ry(p) Rx(r))")
        ->delimiter(',')
        ->expected(3);
    sub->add_option("--solution", o->solution_id, "Solution id (default: the newest good one)");
    sub->add_option("--out", o->out_path, "Write the CSV to this file (default: stdout)");
    add_map_frame_options(*sub, o->map);
    sub->add_option("--layout", o->layout,
                    "With --crs: full (every column) or photogrammetry (label,X,Y,Z,omega,phi,kappa and their std)");
    sub->footer("omega/phi/kappa: R = Rx(omega) Ry(phi) Rz(kappa) rotates the image frame (x forward, y left, z up) "
                "into local ENU at the sensor, or with --crs into the grid frame (x easting, y northing, z up): "
                "kappa then refers to grid north. A times-file line may carry a label after the time (an image "
                "name), used by the grid layouts.");
    add_database_options(*sub, o->db);
    return {sub, [o] { return run_events(*o); }};
}

} // namespace geotraj::client
