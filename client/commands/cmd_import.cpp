// `geotraj import kfgins`: a flight in the KF-GINS text formats (IMU increments and GNSS
// positions) as an LCM log file that lcm-logplayer replays into geotrajd: mission OPEN, IMU
// and DGPS messages in time order, CLOSE; the same messages `geotraj simulate` writes. The IMU
// file may be rates or a logger's CSV (--imu-format, ...); the samples stay in the sensor's
// axes, and --set puts engine settings (imu_axes, lever_arm_m, ...) into the mission's OPEN.
#include "client/cli/adjust_config_file.hpp"
#include "client/commands/command.hpp"
#include "client/commands/imu_format_option.hpp"
#include "client/formats/flight_log.hpp"
#include "client/formats/gnss_file.hpp"
#include "client/formats/imu_text.hpp"
#include "service/nav/time.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace geotraj::client {

namespace {

struct ImportKfginsOptions {
    std::string imu_path;
    std::string gnss_path;
    int gps_week = 0;
    std::string mission;
    std::string source = "KFGINS";
    std::string out_path;
    std::string gnss_heights = "header";
    ImuFormatOptions imu_format;
    std::vector<std::string> settings; // key=value, sent with OPEN
};

using nav::gps_sow_of;

int run_import_kfgins(const ImportKfginsOptions &o) {
    // The settings, then both files are read (and every line checked) before the log is created.
    FlightLogHeader header{o.mission, o.source, {}};
    adjust::AdjustConfig config;
    for (const std::string &kv : o.settings) {
        apply_key_value(config, kv);
        const std::size_t eq = kv.find('=');
        header.settings.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    adjust::validate(config);
    TextSeriesReport imu_report;
    const std::vector<nav::ImuSample> imu = read_imu_text(o.imu_path, o.gps_week, o.imu_format.format, &imu_report);
    const GnssFile gnss = read_gnss_file(o.gnss_path, o.gps_week, parse_gnss_heights(o.gnss_heights));
    const std::vector<nav::DgpsFix> &fixes = gnss.fixes;
    if (series_notable(imu_report)) {
        std::printf("%s\n", describe_series(o.imu_path, imu_report).c_str());
    }
    if (!gnss.description.empty()) {
        std::printf("%s\n", gnss.description.c_str());
    }
    const FlightLogCounts log = write_flight_log(o.out_path, header, imu, fixes, "import");
    std::printf("mission %s (source %s): %zu IMU samples, %zu DGPS fixes, %lld log events; GPS week %d, %.3f to "
                "%.3f s -> %s\n",
                o.mission.c_str(), o.source.c_str(), imu.size(), fixes.size(), static_cast<long long>(log.events),
                o.gps_week, gps_sow_of(log.open_utime), gps_sow_of(log.close_utime), o.out_path.c_str());
    return 0;
}

} // namespace

Command add_import_command(CLI::App &app) {
    CLI::App *sub = app.add_subcommand("import", "Turn a flight recorded in other formats into an LCM log file");
    sub->require_subcommand(1);
    auto o = std::make_shared<ImportKfginsOptions>();
    CLI::App *kf = sub->add_subcommand("kfgins", "KF-GINS IMU and GNSS text files -> LCM log (OPEN, IMU, DGPS, CLOSE)");
    kf->add_option("--imu", o->imu_path,
                   "IMU file: sow dtheta_xyz (rad) dvel_xyz (m/s) in the sensor's axes (KF-GINS); other layouts with "
                   "--imu-format, --imu-columns")
        ->required();
    add_imu_format_options(*kf, o->imu_format, o->imu_path);
    kf->add_option("--gnss", o->gnss_path,
                   "GNSS file: RTKLIB .pos (told by its header), or KF-GINS text: sow lat lon (deg) h (m) std_ned (m) "
                   "[vel, std]")
        ->required();
    kf->add_option("--gnss-heights", o->gnss_heights,
                   "RTKLIB .pos heights: header (as its header says; ellipsoidal when it does not), ellipsoidal, or "
                   "egm96 (above the EGM96 geoid, made ellipsoidal)");
    kf->add_option("--gps-week", o->gps_week, "GPS week of the files' seconds of week")
        ->required()
        ->check(CLI::Range(0, 9999));
    kf->add_option("--mission", o->mission, "Mission name (unique in the database)")->required();
    kf->add_option("--source", o->source, "Platform name (default KFGINS)");
    kf->add_option("--out", o->out_path, "The LCM log file to write")->required();
    kf->add_option("--set", o->settings,
                   "An engine setting for the mission, key=value (repeatable; the keys of geotraj adjust --set, e.g. "
                   "imu_axes=-y,-x,-z), sent with OPEN");
    return {sub, [o] { return run_import_kfgins(*o); }};
}

} // namespace geotraj::client
