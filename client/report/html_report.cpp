#include "client/report/html_report.hpp"

#include "client/cli/time_arg.hpp"
#include "client/formats/html_escape.hpp"
#include "client/report/display_units.hpp"
#include "client/report/input_figures.hpp"
#include "client/report/series_thinning.hpp"
#include "client/report/svg_plot.hpp"
#include "service/nav/time.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace geotraj::client {

namespace {

constexpr const char *kColors[3] = {"#1f77b4", "#ff7f0e", "#2ca02c"};
constexpr const char *kRejectedColor = "#d62728";
constexpr const char *kTimeLabel = "time since the first epoch (s)";
constexpr int kRejectedRowsShown = 100;

std::string number(double v, int decimals) {
    if (!std::isfinite(v)) {
        return "n/a";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::string number_g(double v) {
    if (!std::isfinite(v)) {
        return "n/a";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

std::string triple(const std::array<double, 3> &v, int decimals) {
    return number(v[0], decimals) + " / " + number(v[1], decimals) + " / " + number(v[2], decimals);
}

// UTC ISO-8601 and GPS week / seconds of week.
std::string time_text(int64_t utime) {
    return format_utc_iso(utime) + " (GPS week " + std::to_string(nav::gps_week_of(utime)) + ", " +
           number(nav::gps_sow_of(utime), 3) + " s)";
}

std::string optional_time_text(const std::optional<int64_t> &utime) { return utime ? time_text(*utime) : "n/a"; }

// A two-column table of already escaped cells.
class KeyValueTable {
public:
    explicit KeyValueTable(std::string css_id) : id_(std::move(css_id)) {}
    void row(const std::string &key, const std::string &value_html) {
        rows_ += "<tr><th>" + html_escape(key) + "</th><td>" + value_html + "</td></tr>\n";
    }
    std::string html() const { return "<table id=\"" + id_ + "\" class=\"kv\">\n" + rows_ + "</table>\n"; }

private:
    std::string id_;
    std::string rows_;
};

// Inserts a break (NaN) between neighbours more than 180 deg apart, so that a yaw curve
// crossing +-180 deg is not drawn across the plot.
std::vector<PlotPoint> break_at_wrap(const std::vector<PlotPoint> &points) {
    std::vector<PlotPoint> out;
    out.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (i > 0 && std::abs(points[i].y - points[i - 1].y) > 180.0) {
            out.push_back({points[i].x, std::nan("")});
        }
        out.push_back(points[i]);
    }
    return out;
}

// The start of the 360 deg window yaw is drawn in: of the boundaries -180, -170, ... 170 deg
// the one the curve passes least often (fewest points within 5 deg of it), -180 on a tie.
// North-south survey lines then do not flicker between +180 and -180 deg.
double yaw_window_start_deg(const std::vector<PlotPoint> &yaw_deg) {
    int best_k = 0;
    int best_count = -1;
    for (int k = 0; k < 36; ++k) {
        const double w = -180.0 + 10.0 * k;
        int near = 0;
        for (const PlotPoint &p : yaw_deg) {
            const double d = std::remainder(p.y - w, 360.0);
            near += std::abs(d) < 5.0 ? 1 : 0;
        }
        if (best_count < 0 || near < best_count) {
            best_k = k;
            best_count = near;
        }
    }
    return -180.0 + 10.0 * best_k;
}

// Yaw in [w, w + 360) deg.
std::vector<PlotPoint> yaw_in_window(std::vector<PlotPoint> yaw_deg, double w) {
    for (PlotPoint &p : yaw_deg) {
        p.y = w + std::fmod(std::fmod(p.y - w, 360.0) + 360.0, 360.0);
    }
    return yaw_deg;
}

std::string figure(const SvgPlot &plot, const std::string &caption) {
    return "<figure>\n" + plot.render() + "<figcaption>" + html_escape(caption) + "</figcaption>\n</figure>\n";
}

std::string summary_tables(const ReportData &d) {
    const storage::MissionRow &m = d.mission.mission;
    const storage::SolutionRow &s = d.solution;
    std::string out = "<section id=\"summary\">\n<h2>Summary</h2>\n<div class=\"tables\">\n";

    KeyValueTable mission("mission-table");
    mission.row("mission", html_escape(m.name));
    mission.row("platform", html_escape(m.source));
    mission.row("state", html_escape(std::string(storage::to_string(m.state))));
    mission.row("IMU samples", std::to_string(d.mission.imu_count));
    mission.row("DGPS fixes", std::to_string(d.mission.dgps_count));
    mission.row("first sample", html_escape(optional_time_text(d.mission.first_sample_utime())));
    mission.row("last sample", html_escape(optional_time_text(d.mission.last_sample_utime())));
    out += "<div>\n<h3>Mission</h3>\n" + mission.html() + "</div>\n";

    KeyValueTable sol("solution-table");
    sol.row("solution", std::to_string(s.id));
    sol.row("status", html_escape(std::string(storage::to_string(s.status))));
    sol.row("computed", html_escape(time_text(s.created_utime)));
    sol.row("iterations", std::to_string(s.iterations) + (s.converged ? ", converged" : ", NOT converged"));
    sol.row("sigma0", number(s.sigma0, 4));
    sol.row("global test",
            s.global_test_passed ? (*s.global_test_passed ? "passed" : "<strong>FAILED</strong>") : "not tested");
    sol.row("DGPS residual RMS N / E / D (m)", triple(s.residual_rms_ned_m, 4));
    sol.row("lever arm x / y / z (m, body FRD)", triple(s.lever_arm_m, 3));
    sol.row("processing time (s)", number(s.processing_time_s, 1));
    sol.row("IMU samples used", std::to_string(s.imu_samples));
    sol.row("IMU samples missing (bridged)", std::to_string(s.imu_missing));
    sol.row("DGPS epochs used", std::to_string(s.dgps_epochs));
    sol.row("DGPS epochs rejected", std::to_string(s.dgps_rejected));
    if (s.input) {
        for (const std::string &line : input_figure_lines(input_figures(*s.input))) {
            const std::size_t colon = line.find(": ");
            sol.row(html_escape(line.substr(0, colon)), html_escape(line.substr(colon + 2)));
        }
    }
    sol.row("trajectory epochs", std::to_string(s.trajectory_epochs));
    if (d.epochs > 0) {
        sol.row("trajectory from", html_escape(time_text(d.first_utime)));
        sol.row("trajectory to", html_escape(time_text(d.last_utime)));
    }
    if (!s.message.empty()) {
        sol.row("notes", html_escape(s.message));
    }
    out += "<div>\n<h3>Solution</h3>\n" + sol.html() + "</div>\n";

    out += "<div>\n<h3>Accuracy (standard deviations over all epochs)</h3>\n<table id=\"accuracy-table\">\n";
    out += "<tr><th></th><th>mean</th><th>max</th></tr>\n";
    const char *pos_names[3] = {"north (m)", "east (m)", "down (m)"};
    const char *att_names[3] = {"roll (deg)", "pitch (deg)", "yaw (deg)"};
    for (int k = 0; k < 3; ++k) {
        out += std::string("<tr><th>position ") + pos_names[k] + "</th><td>" + number(d.std_pos_mean_m[k], 4) +
               "</td><td>" + number(d.std_pos_max_m[k], 4) + "</td></tr>\n";
    }
    for (int k = 0; k < 3; ++k) {
        out += std::string("<tr><th>attitude ") + att_names[k] + "</th><td>" + number(d.std_rpy_mean_deg[k], 5) +
               "</td><td>" + number(d.std_rpy_max_deg[k], 5) + "</td></tr>\n";
    }
    out += "</table>\n</div>\n</div>\n</section>\n";
    return out;
}

std::string trajectory_plots(const ReportData &d) {
    std::string out = "<section id=\"trajectory\">\n<h2>Trajectory</h2>\n";

    SvgPlot track("plot-ground-track", "Ground track", "east of the first epoch (m)", "north of the first epoch (m)",
                  900, 620);
    track.set_equal_axes(true);
    track.add_line("IMU centre", kColors[0], d.track_en_m);
    if (!d.track_en_m.empty()) {
        track.add_markers("start", kRejectedColor, {d.track_en_m.front()}, "start");
    }
    out += figure(track, "Ground track of the IMU centre, east and north in metres from the first epoch (equal "
                         "scales).");

    SvgPlot height("plot-height", "Height", kTimeLabel, "ellipsoidal height (m)");
    height.add_line("height (WGS84)", kColors[0], d.height_m);
    out += figure(height, "Ellipsoidal height (WGS84) of the IMU centre.");

    SvgPlot rp("plot-roll-pitch", "Roll and pitch", kTimeLabel, "angle (deg)");
    rp.add_line("roll", kColors[0], d.rpy_deg[0]);
    rp.add_line("pitch", kColors[1], d.rpy_deg[1]);
    out += figure(rp, "Roll and pitch of the body frame (FRD) against local level (NED).");

    const double w = yaw_window_start_deg(d.rpy_deg[2]);
    SvgPlot yaw("plot-yaw", "Yaw", kTimeLabel, "yaw (deg)");
    yaw.set_y_range(w, w + 360.0);
    yaw.set_y_tick_step(90.0);
    yaw.add_line("yaw", kColors[2], break_at_wrap(yaw_in_window(d.rpy_deg[2], w)));
    out += figure(yaw, "Yaw (heading) from north, drawn from " + number(w, 0) + " to " + number(w + 360.0, 0) +
                           " deg (the 360 deg window whose edge the curve crosses least often; add or subtract 360 "
                           "deg for the usual range).");
    out += "</section>\n";

    out += "<section id=\"accuracy\">\n<h2>Standard deviations</h2>\n";
    SvgPlot sp("plot-std-position", "Position standard deviation", kTimeLabel, "std (m)");
    const char *ned[3] = {"north", "east", "down"};
    for (int k = 0; k < 3; ++k) {
        sp.add_line(ned[k], kColors[k], d.std_pos_ned_m[k]);
    }
    out += figure(sp, "Standard deviation of the position, north / east / down.");
    SvgPlot sa("plot-std-attitude", "Attitude standard deviation", kTimeLabel, "std (deg)");
    const char *rpy[3] = {"roll", "pitch", "yaw"};
    for (int k = 0; k < 3; ++k) {
        sa.add_line(rpy[k], kColors[k], d.std_rpy_deg[k]);
    }
    out += figure(sa, "Standard deviation of roll, pitch and yaw.");
    out += "</section>\n";
    return out;
}

std::string residual_section(const ReportData &d) {
    std::string out = "<section id=\"residuals\">\n<h2>DGPS residuals</h2>\n";
    const int64_t t0 = d.first_utime;
    const auto t_of = [&](int64_t utime) { return static_cast<double>(utime - t0) * 1e-6; };
    int64_t accepted = 0;
    std::vector<double> rejected_t;
    for (const storage::DgpsResidualRow &r : d.residuals) {
        if (r.rejected) {
            rejected_t.push_back(t_of(r.utime));
        } else {
            ++accepted;
        }
    }
    std::array<SeriesThinner, 3> thin{SeriesThinner(accepted, d.columns), SeriesThinner(accepted, d.columns),
                                      SeriesThinner(accepted, d.columns)};
    for (const storage::DgpsResidualRow &r : d.residuals) {
        if (!r.rejected) {
            for (int k = 0; k < 3; ++k) {
                thin[k].add(t_of(r.utime), r.residual_ned_m[k]);
            }
        }
    }
    SvgPlot plot("plot-residuals", "DGPS residuals", kTimeLabel, "residual (m)", 900, 340);
    const char *ned[3] = {"north", "east", "down"};
    for (int k = 0; k < 3; ++k) {
        plot.add_line(ned[k], kColors[k], thin[k].points());
    }
    plot.add_vertical_marks("rejected epoch", kRejectedColor, rejected_t, "rejected");
    out +=
        figure(plot, "Residuals v (adjusted minus observed DGPS antenna position, lever arm applied) at the accepted "
                     "epochs; "
                     "dashed red lines mark the " +
                         std::to_string(rejected_t.size()) + " rejected epochs (their residuals are listed below).");

    out += "<h3>Rejected epochs</h3>\n";
    if (rejected_t.empty()) {
        out += "<p>No DGPS epoch was rejected.</p>\n";
    } else {
        out += "<table id=\"rejected-table\">\n<tr><th>time (s)</th><th>GPS time</th><th>residual N / E / D "
               "(m)</th><th>w-test N / E / D</th></tr>\n";
        int shown = 0;
        for (const storage::DgpsResidualRow &r : d.residuals) {
            if (!r.rejected) {
                continue;
            }
            if (shown++ == kRejectedRowsShown) {
                break;
            }
            out += "<tr><td>" + number(t_of(r.utime), 3) + "</td><td>" + html_escape(time_text(r.utime)) + "</td><td>" +
                   triple(r.residual_ned_m, 3) + "</td><td>" + triple(r.w_ned, 1) + "</td></tr>\n";
        }
        out += "</table>\n";
        if (rejected_t.size() > static_cast<std::size_t>(kRejectedRowsShown)) {
            out += "<p>... and " + std::to_string(rejected_t.size() - kRejectedRowsShown) + " more.</p>\n";
        }
    }
    out += "</section>\n";
    return out;
}

std::string sensor_error_section(const ReportData &d) {
    std::string out = "<section id=\"sensor-errors\">\n<h2>Sensor errors</h2>\n";
    const bool only_noise_model =
        std::all_of(d.sensor_errors.begin(), d.sensor_errors.end(),
                    [](const storage::SensorErrorRow &e) { return e.name.rfind(storage::kNoiseModelPrefix, 0) == 0; });
    if (d.sensor_errors.empty() || only_noise_model) {
        return out + "<p>The solution estimated no sensor errors.</p>\n</section>\n";
    }
    std::vector<DisplayParameter> shown;
    std::string noise;
    for (const storage::SensorErrorRow &e : d.sensor_errors) {
        if (e.name.rfind(storage::kNoiseModelPrefix, 0) == 0) {
            noise += "<tr><td>" + html_escape(e.name.substr(storage::kNoiseModelPrefix.size())) + "</td><td>" +
                     number_g(e.value) + "</td><td>" + number_g(e.std) + "</td><td>" + html_escape(e.unit) +
                     "</td></tr>\n";
            continue;
        }
        shown.push_back(to_display_units(adjust::EstimatedParameter{e.name, e.value, e.std, e.unit}));
    }
    if (!noise.empty()) {
        out += "<h3>Noise model of the smoother</h3>\n<table id=\"noise-model-table\">\n<tr><th>component</th>"
               "<th>value</th><th>std</th><th>unit</th></tr>\n" +
               noise + "</table>\n";
    }
    out += "<table id=\"sensor-error-table\">\n<tr><th>parameter</th><th>estimate</th><th>std</th><th>unit</th>"
           "<th>|estimate| / std</th></tr>\n";
    for (const DisplayParameter &p : shown) {
        out += "<tr><td>" + html_escape(p.name) + "</td><td>" + number_g(p.value) + "</td><td>" + number_g(p.std) +
               "</td><td>" + html_escape(p.unit) + "</td><td>" +
               number(p.std > 0.0 ? std::abs(p.value) / p.std : std::nan(""), 1) + "</td></tr>\n";
    }
    out += "</table>\n";

    // One error-bar plot per unit: estimates in different units do not share an axis.
    std::vector<std::string> units;
    for (const DisplayParameter &p : shown) {
        if (std::find(units.begin(), units.end(), p.unit) == units.end()) {
            units.push_back(p.unit);
        }
    }
    for (std::size_t u = 0; u < units.size(); ++u) {
        std::vector<std::string> names;
        std::vector<double> values, stds;
        for (const DisplayParameter &p : shown) {
            if (p.unit == units[u]) {
                names.push_back(p.name);
                values.push_back(p.value);
                stds.push_back(p.std);
            }
        }
        const int width = std::min(900, 160 + 130 * static_cast<int>(names.size()));
        SvgPlot plot("plot-sensor-errors-" + std::to_string(u + 1), "Sensor errors in " + units[u], "parameter",
                     "estimate (" + units[u] + ")", width, 280);
        plot.set_x_categories(names);
        plot.add_error_bars("estimate +- std", kColors[0], values, stds);
        out += figure(plot, "Estimated sensor errors in " + units[u] + " with their standard deviation.");
    }
    out += "</section>\n";
    return out;
}

std::string solutions_section(const ReportData &d) {
    std::string out = "<section id=\"solutions\">\n<h2>Solutions of this mission</h2>\n<table id=\"solutions-table\">\n"
                      "<tr><th>solution</th><th>status</th><th>computed</th><th>iterations</th><th>sigma0</th>"
                      "<th>rejected / DGPS epochs</th><th>notes</th></tr>\n";
    for (const storage::SolutionRow &s : d.solutions) {
        out += std::string(s.id == d.solution.id ? "<tr class=\"shown\">" : "<tr>") + "<td>" + std::to_string(s.id) +
               (s.id == d.solution.id ? " (this report)" : "") + "</td><td>" +
               html_escape(std::string(storage::to_string(s.status))) + "</td><td>" +
               html_escape(format_utc_iso(s.created_utime)) + "</td><td>" + std::to_string(s.iterations) + "</td><td>" +
               number(s.sigma0, 4) + "</td><td>" + std::to_string(s.dgps_rejected) + " / " +
               std::to_string(s.dgps_epochs) + "</td><td>" + html_escape(s.message) + "</td></tr>\n";
    }
    out += "</table>\n</section>\n";
    return out;
}

constexpr const char *kStyle = R"(body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 960px; }
h1 { font-size: 1.5em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
h3 { font-size: 1.05em; }
table { border-collapse: collapse; margin: 0.4em 0 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; vertical-align: top; }
td { font-variant-numeric: tabular-nums; }
table.kv th { background: #f4f4f4; font-weight: normal; }
tr.shown { background: #eef4ff; }
figure { margin: 0.5em 0 1.5em 0; }
figcaption { font-size: 0.85em; color: #555; }
svg.plot { display: block; border: 1px solid #eee; }
p.note { font-size: 0.85em; color: #555; }
)";

} // namespace

std::string render_html_report(const ReportData &d) {
    const std::string name = html_escape(d.mission.mission.name);
    std::string out;
    out.reserve(512 * 1024);
    out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    out += "<meta name=\"generator\" content=\"geotraj report\">\n";
    out +=
        "<title>geotraj report: " + name + "</title>\n<style>\n" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
    out += "<h1>geotraj report: " + name + "</h1>\n";
    out += "<p>Solution " + std::to_string(d.solution.id) + " of mission " + name + " (platform " +
           html_escape(d.mission.mission.source) + "), " + std::to_string(d.epochs) + " trajectory epochs.</p>\n";
    out += summary_tables(d);
    out += trajectory_plots(d);
    out += residual_section(d);
    out += sensor_error_section(d);
    out += solutions_section(d);
    out += "<p class=\"note\">Plots are thinned for display: the epochs of each time curve are split into " +
           std::to_string(d.columns) +
           " consecutive groups of equal size, of each group the first, lowest, highest and last value are drawn "
           "(the curve covers the same pixels as one through every epoch); the ground track shows one epoch in " +
           std::to_string(d.track_stride) + ". The numbers in the tables use every epoch.</p>\n";
    out += "</body>\n</html>\n";
    return out;
}

} // namespace geotraj::client
