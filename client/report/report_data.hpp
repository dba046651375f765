// What `geotraj report` shows, read from the database: the mission, the chosen solution and
// the other solutions of the mission, the trajectory thinned to plot curves
// (series_thinning.hpp), the DGPS residuals and the sensor errors. Curves are in the units
// of the report: seconds since the first epoch, metres, degrees.
#pragma once

#include "client/report/svg_plot.hpp"
#include "storage/mission.hpp"
#include "storage/solution.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace geotraj::storage {
class Database;
}

namespace geotraj::client {

struct ReportData {
    storage::MissionSummary mission;
    storage::SolutionRow solution;
    std::vector<storage::SolutionRow> solutions; // of the mission, oldest first

    int64_t epochs = 0; // trajectory epochs read
    int64_t first_utime = 0;
    int64_t last_utime = 0;

    // x = east, y = north of the IMU centre from the first epoch, m (local level frame of
    // the first epoch); every k-th epoch, at most `track_points`, and the last one.
    std::vector<PlotPoint> track_en_m;
    // x = s since first_utime; M4-thinned (series_thinning.hpp) to `columns` groups.
    std::vector<PlotPoint> height_m;
    std::array<std::vector<PlotPoint>, 3> rpy_deg;       // roll, pitch, yaw
    std::array<std::vector<PlotPoint>, 3> std_pos_ned_m; // N, E, D
    std::array<std::vector<PlotPoint>, 3> std_rpy_deg;

    // Over all epochs.
    std::array<double, 3> std_pos_mean_m{}, std_pos_max_m{};
    std::array<double, 3> std_rpy_mean_deg{}, std_rpy_max_deg{};

    std::vector<storage::DgpsResidualRow> residuals;
    std::vector<storage::SensorErrorRow> sensor_errors; // SI units, as stored

    int columns = 0;          // groups per time curve
    int64_t track_stride = 1; // the ground track shows every track_stride-th epoch
};

// Reads one pass over the trajectory (memory independent of its length).
ReportData load_report_data(storage::Database &db, const storage::MissionSummary &mission,
                            const storage::SolutionRow &solution, int columns = 900, int track_points = 4000);

} // namespace geotraj::client
