// `geotraj import kfgins`: a flight in the KF-GINS text formats (IMU increments and GNSS
// positions) as an LCM log file that lcm-logplayer replays into geotrajd: mission OPEN, IMU
// and DGPS messages in time order, CLOSE; the same messages `geotraj simulate` writes.
#include "client/commands/command.hpp"
#include "client/formats/flight_log.hpp"
#include "client/formats/gnss_file.hpp"
#include "client/formats/imu_text.hpp"
#include "service/nav/time.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <utility>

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
};

using nav::gps_sow_of;

int run_import_kfgins(const ImportKfginsOptions &o) {
    // Both files are read (and every line checked) before the log is created.
    TextSeriesReport imu_report;
    const std::vector<nav::ImuSample> imu = read_imu_text(o.imu_path, o.gps_week, &imu_report);
    const GnssFile gnss = read_gnss_file(o.gnss_path, o.gps_week, parse_gnss_heights(o.gnss_heights));
    const std::vector<nav::DgpsFix> &fixes = gnss.fixes;
    if (series_notable(imu_report)) {
        std::printf("%s\n", describe_series(o.imu_path, imu_report).c_str());
    }
    if (!gnss.description.empty()) {
        std::printf("%s\n", gnss.description.c_str());
    }
    const FlightLogHeader header{o.mission, o.source, {}};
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
    kf->add_option("--imu", o->imu_path, "KF-GINS IMU file: sow dtheta_xyz (rad) dvel_xyz (m/s), body FRD")->required();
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
    return {sub, [o] { return run_import_kfgins(*o); }};
}

} // namespace geotraj::client
