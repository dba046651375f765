#include "client/report/report_data.hpp"

#include "client/report/series_thinning.hpp"
#include "service/nav/earth.hpp"
#include "storage/solution_repo.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <optional>

namespace geotraj::client {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
} // namespace

ReportData load_report_data(storage::Database &db, const storage::MissionSummary &mission,
                            const storage::SolutionRow &solution, int columns, int track_points) {
    storage::SolutionRepo repo(db);
    ReportData r;
    r.mission = mission;
    r.solution = solution;
    r.solutions = repo.list(mission.mission.id);
    r.residuals = repo.residuals(solution.id);
    r.sensor_errors = repo.sensor_errors(solution.id);
    r.columns = columns;

    const int64_t total = std::max<int64_t>(1, solution.trajectory_epochs);
    const int64_t track_stride = std::max<int64_t>(1, (total + track_points - 1) / track_points);
    r.track_stride = track_stride;
    SeriesThinner height(total, columns);
    std::array<SeriesThinner, 3> rpy{SeriesThinner(total, columns), SeriesThinner(total, columns),
                                     SeriesThinner(total, columns)};
    std::array<SeriesThinner, 3> std_pos = rpy;
    std::array<SeriesThinner, 3> std_rpy = rpy;
    std::array<double, 3> sum_pos{}, sum_rpy{};

    Eigen::Vector3d x0_e = Eigen::Vector3d::Zero();
    Eigen::Matrix3d C_en = Eigen::Matrix3d::Identity();
    std::optional<PlotPoint> last_track; // the last epoch, if not kept by the stride
    repo.for_each_epoch(solution.id, storage::TimeRange::all(), [&](const storage::TrajectoryEpochRow &e) {
        const nav::Geodetic g{e.lat_rad, e.lon_rad, e.h_m};
        if (r.epochs == 0) {
            r.first_utime = e.utime;
            x0_e = nav::geodetic_to_ecef(g);
            C_en = nav::C_ne(e.lat_rad, e.lon_rad).transpose();
        }
        r.last_utime = e.utime;
        // NED offset from the first epoch: C_e^n (x^e - x0^e)  (Groves eq. 2.150)
        const Eigen::Vector3d d_n = C_en * (nav::geodetic_to_ecef(g) - x0_e);
        const PlotPoint en{d_n.y(), d_n.x()};
        if (r.epochs % track_stride == 0) {
            r.track_en_m.push_back(en);
            last_track.reset();
        } else {
            last_track = en;
        }
        const double t_s = static_cast<double>(e.utime - r.first_utime) * 1e-6;
        height.add(t_s, e.h_m);
        for (int k = 0; k < 3; ++k) {
            rpy[k].add(t_s, e.rpy_rad[k] * kRadToDeg);
            std_pos[k].add(t_s, e.std_pos_ned_m[k]);
            std_rpy[k].add(t_s, e.std_rpy_rad[k] * kRadToDeg);
            sum_pos[k] += e.std_pos_ned_m[k];
            sum_rpy[k] += e.std_rpy_rad[k] * kRadToDeg;
            r.std_pos_max_m[k] = std::max(r.std_pos_max_m[k], e.std_pos_ned_m[k]);
            r.std_rpy_max_deg[k] = std::max(r.std_rpy_max_deg[k], e.std_rpy_rad[k] * kRadToDeg);
        }
        ++r.epochs;
    });
    if (last_track) {
        r.track_en_m.push_back(*last_track);
    }
    r.height_m = height.points();
    for (int k = 0; k < 3; ++k) {
        r.rpy_deg[k] = rpy[k].points();
        r.std_pos_ned_m[k] = std_pos[k].points();
        r.std_rpy_deg[k] = std_rpy[k].points();
        const double n = static_cast<double>(std::max<int64_t>(1, r.epochs));
        r.std_pos_mean_m[k] = sum_pos[k] / n;
        r.std_rpy_mean_deg[k] = sum_rpy[k] / n;
    }
    return r;
}

} // namespace geotraj::client
