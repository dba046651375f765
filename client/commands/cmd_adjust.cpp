// `geotraj adjust`: the least-squares GPS/INS integration of KF-GINS text files (or an IMU's
// rates, an RTKLIB .pos), with an optional CSV of the trajectory and a comparison against a
// truth trajectory.
#include "client/cli/adjust_config_file.hpp"
#include "client/commands/command.hpp"
#include "client/commands/imu_format_option.hpp"
#include "client/formats/gnss_file.hpp"
#include "client/formats/imu_text.hpp"
#include "client/formats/trajectory_csv.hpp"
#include "client/formats/truth_nav.hpp"
#include "client/report/adjust_report.hpp"
#include "client/trajectory/truth_comparison.hpp"
#include "service/adjust/adjustment.hpp"

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace geotraj::client {

namespace {

struct AdjustOptions {
    std::string imu_path;
    std::string gnss_path;
    std::optional<int> gps_week;
    std::string config_path;
    std::vector<std::string> settings; // key=value
    std::string out_path;
    std::string truth_path;
    bool json = false;
    bool verbose = false;
    std::string gnss_heights = "header";
    ImuFormatOptions imu_format;
};

// What the text readers found: rows, duplicates dropped, gaps, overlapping samples, rollovers.
nlohmann::ordered_json series_json(const TextSeriesReport &r) {
    return {{"rows", r.rows},
            {"duplicates_dropped", r.duplicates_dropped},
            {"nominal_interval_s", r.nominal_interval_s},
            {"gaps", r.gaps},
            {"longest_gap_s", r.longest_gap_s},
            {"total_gap_s", r.total_gap_s},
            {"short_intervals", r.short_intervals},
            {"week_rollovers", r.week_rollovers},
            {"partial_lines", r.partial_lines},
            {"stale_reads", r.stale_reads},
            {"sensor_period_s", r.sensor_period_s},
            {"times_fitted", r.times_fitted},
            {"time_fit_lines", r.time_fit_lines},
            {"times_kept_as_read", r.times_kept_as_read},
            {"time_fit_period_s", r.time_fit_period_s},
            {"time_fit_rms_s", r.time_fit_rms_s},
            {"time_fit_max_s", r.time_fit_max_s},
            {"tick_clock_ppm", r.tick_clock_ppm},
            {"rates_units",
             r.rates_units.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.rates_units)},
            {"samples", r.samples}};
}

adjust::AdjustConfig make_config(const AdjustOptions &o) {
    adjust::AdjustConfig config = o.config_path.empty() ? adjust::AdjustConfig{} : load_adjust_config(o.config_path);
    for (const std::string &kv : o.settings) {
        apply_key_value(config, kv);
    }
    adjust::validate(config);
    return config;
}

int run_adjust(const AdjustOptions &o) {
    const adjust::AdjustConfig config = make_config(o);
    adjust::AdjustInput input;
    TextSeriesReport imu_report;
    input.imu = read_imu_text(o.imu_path, o.gps_week, o.imu_format.format, &imu_report);
    GnssFile gnss = read_gnss_file(o.gnss_path, o.gps_week, parse_gnss_heights(o.gnss_heights));
    input.dgps = std::move(gnss.fixes);
    std::vector<nav::NavState> truth;
    if (!o.truth_path.empty()) {
        truth = read_truth_nav(o.truth_path, o.gps_week);
    }

    adjust::ProgressLog log;
    if (o.verbose) {
        log = [](const std::string &line) { std::cerr << line << "\n"; };
    }
    // the trajectory streams from the output pass into the CSV and the truth comparison; it
    // is never held whole
    std::optional<TrajectoryCsvWriter> csv;
    if (!o.out_path.empty()) {
        csv.emplace(o.out_path); // before the adjustment: an unwritable path fails at once
    }
    std::optional<TruthComparer> comparer;
    if (!o.truth_path.empty()) {
        comparer.emplace(truth);
    }
    const adjust::AdjustResult result =
        adjust::run_adjustment(std::move(input), config, log, {}, [&](const adjust::TrajectoryEpoch &e) {
            if (csv) {
                csv->write(e);
            }
            if (comparer) {
                comparer->add(e);
            }
        });
    if (csv) {
        csv->close();
    }
    std::optional<TruthComparison> accuracy;
    if (comparer) {
        accuracy = comparer->result();
    }

    if (o.json) {
        nlohmann::ordered_json j = adjust_summary_json(result, config);
        j["trajectory_csv"] = o.out_path.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.out_path);
        j["input"] = {{"imu", series_json(imu_report)}, {"gnss", series_json(gnss.series)}};
        j["input"]["gnss"]["format"] = gnss.format;
        if (accuracy) {
            j["truth"] = truth_comparison_json(*accuracy);
        }
        std::cout << j.dump(2) << "\n";
    } else {
        if (series_notable(imu_report)) {
            std::cout << describe_series(o.imu_path, imu_report) << "\n";
        }
        if (!gnss.description.empty()) {
            std::cout << gnss.description << "\n";
        }
        std::cout << format_adjust_summary(result, config);
        if (!o.out_path.empty()) {
            std::cout << "trajectory: " << result.summary.trajectory_epochs << " epochs written to " << o.out_path
                      << "\n";
        }
        if (accuracy) {
            std::cout << format_truth_table(*accuracy);
        }
    }
    return 0;
}

} // namespace

Command add_adjust_command(CLI::App &app) {
    auto o = std::make_shared<AdjustOptions>();
    CLI::App *sub =
        app.add_subcommand("adjust", "Least-squares GPS/INS integration of KF-GINS IMU and GNSS text files");
    sub->add_option("--imu", o->imu_path,
                    "IMU file: sow, dtheta x y z (rad), dvel x y z (m/s) in the sensor's axes (body FRD unless the "
                    "settings imu_axes / imu_mounting_deg say otherwise); other layouts with --imu-format, "
                    "--imu-columns")
        ->required();
    add_imu_format_options(*sub, o->imu_format, o->imu_path);
    sub->add_option("--gnss", o->gnss_path,
                    "GNSS fixes: RTKLIB .pos (told by its header), or KF-GINS text: sow, lat lon (deg), h (m), std N E "
                    "D (m) [, vel, vel std]")
        ->required();
    sub->add_option("--gnss-heights", o->gnss_heights,
                    "RTKLIB .pos heights: header (as its header says; ellipsoidal when it does not), ellipsoidal, or "
                    "egm96 (above the EGM96 geoid, made ellipsoidal)");
    sub->add_option("--gps-week", o->gps_week, "GPS week of the files' seconds of week (default: week 0)")
        ->check(CLI::Range(0, 100000));
    sub->add_option("--config", o->config_path, "YAML settings (a map, or an engine: section)");
    sub->add_option("--set", o->settings, "Override one setting, key=value (repeatable)");
    sub->add_option("--out", o->out_path, "Write the trajectory as CSV");
    sub->add_option("--truth", o->truth_path, "Compare with a truth .nav file (11 columns, or 10 without the week)");
    sub->add_flag("--json", o->json, "Print the summary as one JSON object");
    sub->add_flag("-v,--verbose", o->verbose, "Progress of the iterations on stderr");
    return {sub, [o] { return run_adjust(*o); }};
}

} // namespace geotraj::client
