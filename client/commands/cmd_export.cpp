// `geotraj export MISSION --format csv|sbet|geojson|kml --out FILE`: a stored solution's
// trajectory as a file for other software.
//   csv      the columns of `geotraj adjust --out` (trajectory_csv.hpp), every epoch exported
//   sbet     SBET (sbet.hpp), and beside it the smrmsg file of its std at FILE with the
//            extension replaced by .smrmsg (or --smrmsg FILE)
//   geojson  the ground track, a LineString Feature (RFC 7946), thinned (--max-points)
//   kml      the same as a KML Placemark, altitudes above mean sea level (EGM96)
// --from / --to (inclusive) limit the time range: GPS seconds of week (in --gps-week, else the
// week the solution starts) or UTC ISO-8601. --rate HZ keeps the stored epochs nearest to
// multiples of 1/HZ (epoch_selection.hpp). The trajectory is streamed from the database
// (SolutionRepo::epochs_cursor) with one epoch of look-ahead; only the map formats keep
// points, at most 2 * --max-points of them.
// --crs / --height (csv only): easting, northing and heights in the user's map frame
// (client/trajectory/map_frame.hpp), the CRS's WKT in a .prj file beside the CSV. SBET,
// GeoJSON and KML are geographic by their definitions and refuse them.
#include "client/cli/database_access.hpp"
#include "client/cli/output_file.hpp"
#include "client/cli/progress.hpp"
#include "client/cli/time_arg.hpp"
#include "client/commands/command.hpp"
#include "client/commands/map_frame_option.hpp"
#include "client/formats/sbet.hpp"
#include "client/formats/track_files.hpp"
#include "client/formats/trajectory_csv.hpp"
#include "client/formats/trajectory_records.hpp"
#include "client/trajectory/epoch_selection.hpp"
#include "client/trajectory/stored_trajectory.hpp"
#include "service/nav/time.hpp"
#include "storage/solution_repo.hpp"

#include <nlohmann/json.hpp>

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace geotraj::client {

namespace {

enum class Format { Csv, Sbet, Geojson, Kml };

struct ExportOptions {
    DatabaseOptions db;
    std::string mission;
    std::string format;
    std::string from;
    std::string to;
    std::optional<int> gps_week;
    std::optional<double> rate_hz;
    std::optional<int64_t> solution_id;
    std::string out_path;
    std::string smrmsg_path;
    std::size_t max_points = 2000;
    bool json = false;
    MapFrameSpec map;
};

Format parse_format(const std::string &name) {
    if (name == "csv") {
        return Format::Csv;
    }
    if (name == "sbet") {
        return Format::Sbet;
    }
    if (name == "geojson") {
        return Format::Geojson;
    }
    if (name == "kml") {
        return Format::Kml;
    }
    throw std::runtime_error("unknown format '" + name + "': use csv, sbet, geojson or kml");
}

// "300010.000 s of GPS week 2400 (2026-01-05T12:00:00.000Z)"
std::string describe_time(int64_t utime) {
    const int64_t week = nav::gps_week_of(utime);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f s of GPS week %" PRId64, gps_seconds_of_week(utime, week), week);
    return std::string(buf) + " (" + format_utc_iso(utime) + ")";
}

int64_t saturating_add(int64_t a, int64_t b) {
    if (b > 0 && a > std::numeric_limits<int64_t>::max() - b) {
        return std::numeric_limits<int64_t>::max();
    }
    if (b < 0 && a < std::numeric_limits<int64_t>::min() - b) {
        return std::numeric_limits<int64_t>::min();
    }
    return a + b;
}

// The writer of one format; epochs arrive in time order with their stored neighbours.
class EpochSink {
public:
    virtual ~EpochSink() = default;
    virtual void write(const storage::TrajectoryEpochRow *prev, const storage::TrajectoryEpochRow &cur,
                       const storage::TrajectoryEpochRow *next) = 0;
    virtual void commit(const TrackInfo &info) = 0;
};

class CsvSink : public EpochSink {
public:
    // `frame`: the map frame of the positions, or null for WGS84 latitude, longitude, height.
    CsvSink(const std::string &path, const MapFrame *frame) : out_(path), frame_(frame) {
        const std::string_view header =
            frame != nullptr && frame->projected() ? kTrajectoryMapCsvHeader : kTrajectoryCsvHeader;
        std::fprintf(out_.get(), "%.*s\n", static_cast<int>(header.size()), header.data());
    }
    void write(const storage::TrajectoryEpochRow *, const storage::TrajectoryEpochRow &cur,
               const storage::TrajectoryEpochRow *) override {
        const adjust::TrajectoryEpoch epoch = to_trajectory_epoch(cur);
        const std::string row =
            frame_ == nullptr ? trajectory_csv_row(epoch)
                              : trajectory_map_csv_row(epoch, frame_->to_map(epoch.state.pos), frame_->projected());
        std::fprintf(out_.get(), "%s\n", row.c_str());
    }
    void commit(const TrackInfo &) override { out_.commit(); }

private:
    OutputFile out_;
    const MapFrame *frame_;
};

class SbetSink : public EpochSink {
public:
    SbetSink(const std::string &sbet_path, const std::string &smrmsg_path, int64_t gps_week)
        : sbet_(sbet_path), smrmsg_(smrmsg_path), gps_week_(gps_week) {}
    void write(const storage::TrajectoryEpochRow *prev, const storage::TrajectoryEpochRow &cur,
               const storage::TrajectoryEpochRow *next) override {
        sbet_.write(sbet_record(cur, body_motion(prev, cur, next), gps_week_));
        smrmsg_.write(smrmsg_record(cur, gps_week_));
    }
    void commit(const TrackInfo &) override {
        sbet_.commit();
        smrmsg_.commit();
    }

private:
    SbetWriter sbet_;
    SmrmsgWriter smrmsg_;
    int64_t gps_week_;
};

class TrackSink : public EpochSink {
public:
    TrackSink(std::string path, Format format, std::size_t max_points)
        : path_(std::move(path)), format_(format), thinner_(max_points) {
        OutputFile probe(path_); // an unwritable output fails before the trajectory is read
        if (format_ == Format::Kml) {
            egm96_.emplace(MapFrameSpec{"", "egm96"}); // KML altitudes are above mean sea level
        }
    }
    void write(const storage::TrajectoryEpochRow *, const storage::TrajectoryEpochRow &cur,
               const storage::TrajectoryEpochRow *) override {
        const double h_m = egm96_ ? egm96_->to_map(nav::Geodetic{cur.lat_rad, cur.lon_rad, cur.h_m}).height_m : cur.h_m;
        thinner_.add({cur.utime, cur.lat_rad, cur.lon_rad, h_m});
    }
    void commit(const TrackInfo &info) override {
        if (format_ == Format::Geojson) {
            write_geojson_track(path_, info, thinner_.points());
        } else {
            write_kml_track(path_, info, thinner_.points());
        }
    }
    std::size_t points() const { return thinner_.points().size(); }

private:
    std::string path_;
    Format format_;
    TrackThinner<TrackPoint> thinner_;
    std::optional<MapFrame> egm96_;
};

int run_export(const ExportOptions &o) {
    const Format format = parse_format(o.format);
    if (!o.smrmsg_path.empty() && format != Format::Sbet) {
        throw std::runtime_error("--smrmsg goes with --format sbet only");
    }
    const std::optional<MapFrame> frame = map_frame_of(o.map);
    if (frame && format != Format::Csv) {
        throw std::runtime_error(
            std::string("--crs and --height go with --format csv only: ") +
            (format == Format::Sbet      ? "SBET is geographic by definition (latitude, longitude, ellipsoidal height)"
             : format == Format::Geojson ? "GeoJSON is WGS84 longitude, latitude and ellipsoidal height (RFC 7946)"
                                         : "KML is WGS84 longitude, latitude and EGM96 height (OGC KML 2.2)"));
    }
    if (frame) {
        check_prj_path(o.out_path);
    }
    const std::unique_ptr<storage::Database> db = open_database(o.db);
    const storage::MissionRow mission = find_mission(*db, o.mission);
    const storage::SolutionRow solution = select_solution(*db, mission, o.solution_id);
    storage::SolutionRepo repo(*db);
    const std::string which = "solution " + std::to_string(solution.id) + " of mission '" + mission.name + "'";
    const std::optional<storage::EpochSpan> all = repo.epoch_span(solution.id);
    if (!all) {
        throw std::runtime_error(which + " has no trajectory epochs");
    }

    // the time range; seconds of week are taken in the week the solution starts unless --gps-week
    const int week = o.gps_week ? *o.gps_week : static_cast<int>(nav::gps_week_of(all->first_utime));
    const int64_t from = o.from.empty() ? all->first_utime : parse_time_arg(o.from, week);
    const int64_t to = o.to.empty() ? all->last_utime : parse_time_arg(o.to, week);
    if (from > to) {
        throw std::runtime_error("--from " + o.from + " (" + describe_time(from) + ") is after --to " + o.to + " (" +
                                 describe_time(to) + ")");
    }
    const storage::TimeRange range = storage::TimeRange::between(from, saturating_add(to, 1)); // --to inclusive
    const std::optional<storage::EpochSpan> span = repo.epoch_span(solution.id, range);
    if (!span) {
        throw std::runtime_error("no trajectory epochs from " + describe_time(from) + " to " + describe_time(to) +
                                 ": " + which + " covers " + describe_time(all->first_utime) + " to " +
                                 describe_time(all->last_utime));
    }
    std::optional<RateSelector> rate;
    if (o.rate_hz) {
        rate.emplace(*o.rate_hz);
    }

    // the output files (created now: an unwritable one fails before any reading)
    std::string smrmsg_path;
    std::unique_ptr<EpochSink> sink;
    switch (format) {
    case Format::Csv:
        sink = std::make_unique<CsvSink>(o.out_path, frame ? &*frame : nullptr);
        break;
    case Format::Sbet:
        smrmsg_path = o.smrmsg_path.empty() ? std::filesystem::path(o.out_path).replace_extension(".smrmsg").string()
                                            : o.smrmsg_path;
        if (std::filesystem::weakly_canonical(smrmsg_path) == std::filesystem::weakly_canonical(o.out_path)) {
            throw std::runtime_error("the smrmsg file would overwrite the SBET " + o.out_path +
                                     ": give it another name with --smrmsg FILE");
        }
        sink = std::make_unique<SbetSink>(o.out_path, smrmsg_path, nav::gps_week_of(span->first_utime));
        break;
    case Format::Geojson:
    case Format::Kml:
        sink = std::make_unique<TrackSink>(o.out_path, format,
                                           o.rate_hz ? std::numeric_limits<std::size_t>::max() : o.max_points);
        break;
    }

    // stream the range with a second on either side, so the epochs at its ends have their
    // neighbours (body rates, rate selection)
    const int64_t margin_us = nav::kMicrosPerSecond;
    storage::EpochCursor cursor =
        repo.epochs_cursor(solution.id, storage::TimeRange::between(saturating_add(from, -margin_us),
                                                                    saturating_add(range.to_utime, margin_us)));
    Progress progress("export", span->count, "epochs");
    int64_t seen = 0;
    int64_t written = 0;
    int64_t first_written = 0;
    int64_t last_written = 0;
    auto offer = [&](const storage::TrajectoryEpochRow *prev, const storage::TrajectoryEpochRow &cur,
                     const storage::TrajectoryEpochRow *next) {
        if (!range.contains(cur.utime)) {
            return;
        }
        progress.update(++seen);
        if (rate && !rate->selects(cur.utime, prev ? std::optional(prev->utime) : std::nullopt,
                                   next ? std::optional(next->utime) : std::nullopt)) {
            return;
        }
        sink->write(prev, cur, next);
        if (written++ == 0) {
            first_written = cur.utime;
        }
        last_written = cur.utime;
    };
    storage::TrajectoryEpochRow window[3];
    int have = 0; // epochs in the window: [0] before [1] before [2]
    for (storage::TrajectoryEpochRow row; cursor.next(row);) {
        if (have < 3) {
            window[have++] = row;
        } else {
            window[0] = window[1];
            window[1] = window[2];
            window[2] = row;
        }
        if (have == 2) {
            offer(nullptr, window[0], &window[1]);
        } else if (have == 3) {
            offer(&window[0], window[1], &window[2]);
        }
    }
    if (have == 1) {
        offer(nullptr, window[0], nullptr);
    } else if (have >= 2) {
        offer(&window[have - 2], window[have - 1], nullptr);
    }
    progress.finish();
    if (written == 0) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g Hz", *o.rate_hz);
        throw std::runtime_error("none of the " + std::to_string(span->count) + " epochs from " +
                                 describe_time(span->first_utime) + " to " + describe_time(span->last_utime) +
                                 " is near a multiple of 1/" + buf);
    }
    const TrackInfo info{mission.name, solution.id, first_written, last_written, span->count};
    sink->commit(info);
    const std::string prj_path = frame ? write_prj(*frame, o.out_path) : "";

    if (o.json) {
        nlohmann::json j = {{"mission", mission.name},
                            {"solution_id", solution.id},
                            {"format", o.format},
                            {"out", o.out_path},
                            {"epochs", written},
                            {"epochs_in_range", span->count},
                            {"start_utime", first_written},
                            {"end_utime", last_written}};
        if (format == Format::Sbet) {
            j["smrmsg"] = smrmsg_path;
        }
        if (frame) {
            j["crs"] = frame->name();
            j["prj"] = prj_path;
        }
        if (const auto *track = dynamic_cast<const TrackSink *>(sink.get())) {
            j["points"] = track->points();
        }
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf("%s: %" PRId64 " of %" PRId64 " epochs from %s to %s -> %s%s%s\n", which.c_str(), written,
                    span->count, describe_time(first_written).c_str(), describe_time(last_written).c_str(),
                    o.out_path.c_str(), smrmsg_path.empty() ? "" : (" and " + smrmsg_path).c_str(),
                    frame ? (" in " + frame->name() + ", WKT in " + prj_path).c_str() : "");
    }
    return 0;
}

} // namespace

Command add_export_command(CLI::App &app) {
    auto o = std::make_shared<ExportOptions>();
    CLI::App *sub =
        app.add_subcommand("export", "Export a solution's trajectory as CSV, SBET (+smrmsg), GeoJSON or KML");
    add_database_options(*sub, o->db);
    sub->add_option("mission", o->mission, "Mission name")->required();
    sub->add_option("--format", o->format, "csv, sbet, geojson or kml")->required();
    sub->add_option("--out", o->out_path, "The file to write")->required();
    sub->add_option("--from", o->from, "First time: GPS seconds of week or UTC ISO-8601 (default: the start)");
    sub->add_option("--to", o->to, "Last time, inclusive (default: the end)");
    sub->add_option("--gps-week", o->gps_week, "GPS week of --from/--to in seconds of week (default: the solution's)")
        ->check(CLI::Range(0, 100000));
    sub->add_option("--rate", o->rate_hz, "Keep the epochs nearest to multiples of 1/HZ (no interpolation)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--solution", o->solution_id, "Solution id (default: the newest good one)");
    sub->add_option("--smrmsg", o->smrmsg_path, "sbet: the smrmsg file (default: --out with extension .smrmsg)");
    sub->add_option("--max-points", o->max_points, "geojson/kml without --rate: at most this many points (+ the last)")
        ->check(CLI::Range(2, 10'000'000));
    sub->add_flag("--json", o->json, "Print the summary as JSON");
    add_map_frame_options(*sub, o->map);
    sub->footer(
        "csv: the columns of `geotraj adjust --out`. With --crs: easting_m, northing_m, height_m in place of "
        "lat_deg, lon_deg, height_m, and grid_convergence_deg (bearing of grid north clockwise from true north), "
        "scale_factor at the end; velocities, attitude and std stay NED and true north. With --height: height_m "
        "in that height system. The CRS's WKT goes to a .prj file beside the CSV.\n"
        "sbet: geographic by definition (no --crs, --height); 17 little-endian float64 per epoch: GPS seconds of week "
        "(of the first epoch's week), lat, lon (rad), "
        "ellipsoidal height (m), velocity North, East, Down (m/s; the wander-angle frame's x, y, z with wander 0), "
        "roll, pitch, heading (rad), wander angle 0, body x/y/z acceleration (m/s^2, C_n^b dv^n/dt) and angular "
        "rate w_nb^b (rad/s), both from central differences of the stored epochs. Beside it the smrmsg file: time, "
        "N/E/D position std (m), N/E/D velocity std (m/s), roll/pitch/heading std in arc-minutes.\n"
        "geojson, kml: the ground track, heights ellipsoidal in GeoJSON (RFC 7946) and EGM96 in KML (its "
        "altitudeMode absolute is above mean sea level); without --rate every 2^k-th epoch (the smallest k giving at "
        "most "
        "--max-points) plus the last.\n"
        "--rate HZ: the stored epoch nearest to each multiple of 1/HZ s of GPS time (within half a period).");
    return {sub, [o] { return run_export(*o); }};
}

} // namespace geotraj::client
