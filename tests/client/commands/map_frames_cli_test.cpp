// `geotraj export`, `pose` and `events` in the user's map frame (--crs, --height), run as the
// built executable on a solution stored by the worker's own code path
// (tests/support/processed_mission.hpp), checked against GeographicLib's UTM (an independent
// implementation of the projection) and against the geographic outputs rotated independently.
#include "client/formats/events_csv.hpp"
#include "client/formats/trajectory_csv.hpp"
#include "client/trajectory/map_frame.hpp"
#include "service/nav/time.hpp"
#include "storage/solution_repo.hpp"
#include "tests/support/command_run.hpp"
#include "tests/support/processed_mission.hpp"
#include "tests/support/temp_dir.hpp"

#include <Eigen/Geometry>
#include <GeographicLib/UTMUPS.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace geotraj {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<std::string> split(const std::string &line, char sep = ',') {
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, sep);) {
        v.push_back(cell);
    }
    return v;
}

std::vector<std::vector<std::string>> csv_rows(const std::string &text, std::string &header) {
    std::stringstream ss(text);
    std::getline(ss, header);
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(ss, line);) {
        rows.push_back(split(line));
    }
    return rows;
}

struct Utm {
    double x, y, gamma_deg, k;
};

Utm utm32(double lat_deg, double lon_deg) {
    Utm u{};
    int zone = 0;
    bool north = false;
    GeographicLib::UTMUPS::Forward(lat_deg, lon_deg, zone, north, u.x, u.y, u.gamma_deg, u.k, 32);
    return u;
}

class MapFramesCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        flight_ = new test::Flight(test::short_survey_flight(120.0, 100.0, 2500.0));
        dir_ = new test::TempDir();
        db_path_ = dir_->file("geotraj.sqlite");
        storage::Database db(db_path_);
        test::store_flight(db, "flight-1", "SIM1", *flight_);
        const auto outcomes = test::run_queued_jobs(db);
        ASSERT_EQ(outcomes.size(), 1U);
        ASSERT_TRUE(outcomes[0].ok);
        storage::SolutionRepo repo(db);
        const std::vector<storage::TrajectoryEpochRow> epochs = repo.epochs(outcomes[0].solution_id);
        first_utime_ = epochs.front().utime;
        last_utime_ = epochs.back().utime;
    }
    static void TearDownTestSuite() {
        delete dir_;
        delete flight_;
    }

    test::CommandRun geotraj(const std::string &args) const {
        return test::run_command(tmp_, GEOTRAJ_EXE, args + " --db " + db_path_);
    }
    static double sow(int64_t utime) { return nav::utime_to_s(utime % (nav::kSecondsPerWeek * nav::kMicrosPerSecond)); }

    static test::Flight *flight_;
    static test::TempDir *dir_;
    static std::string db_path_;
    static int64_t first_utime_, last_utime_;
    test::TempDir tmp_;
};
test::Flight *MapFramesCli::flight_ = nullptr;
test::TempDir *MapFramesCli::dir_ = nullptr;
std::string MapFramesCli::db_path_;
int64_t MapFramesCli::first_utime_ = 0, MapFramesCli::last_utime_ = 0;

// The acceptance case of the issue: easting/northing of UTM zone 32 to 1 mm against
// GeographicLib, convergence to 1e-6 deg, every other column as in the geographic export.
TEST_F(MapFramesCli, ExportCsvInUtm32MatchesGeographicLib) {
    const std::string geo = tmp_.file("geo.csv"), utm = tmp_.file("utm.csv");
    const test::CommandRun g = geotraj("export flight-1 --format csv --out " + geo);
    ASSERT_EQ(g.exit_code, 0) << g.err;
    const test::CommandRun r = geotraj("export flight-1 --format csv --crs EPSG:32632 --out " + utm + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(summary.at("crs"), "WGS 84 / UTM zone 32N");
    EXPECT_EQ(summary.at("prj"), tmp_.file("utm.prj"));
    EXPECT_NE(test::read_text_file(tmp_.file("utm.prj")).find("PROJCS[\"WGS_1984_UTM_Zone_32N\""), std::string::npos);

    std::string geo_header, utm_header;
    const auto geo_rows = csv_rows(test::read_text_file(geo), geo_header);
    const auto utm_rows = csv_rows(test::read_text_file(utm), utm_header);
    EXPECT_EQ(utm_header, client::kTrajectoryMapCsvHeader);
    ASSERT_EQ(utm_rows.size(), geo_rows.size());
    ASSERT_GT(utm_rows.size(), 10'000U);
    double worst_m = 0.0, worst_gamma = 0.0;
    for (std::size_t i = 0; i < utm_rows.size(); ++i) {
        const auto &u = utm_rows[i];
        const auto &p = geo_rows[i];
        ASSERT_EQ(u.size(), 23U);
        ASSERT_EQ(p.size(), 21U);
        const Utm ref = utm32(std::stod(p[3]), std::stod(p[4]));
        worst_m = std::max({worst_m, std::abs(std::stod(u[3]) - ref.x), std::abs(std::stod(u[4]) - ref.y)});
        worst_gamma = std::max(worst_gamma, std::abs(std::stod(u[21]) - ref.gamma_deg));
        EXPECT_NEAR(std::stod(u[22]), ref.k, 1e-9);
        EXPECT_EQ(u[5], p[5]) << "ellipsoidal height unchanged";
        for (std::size_t c = 0; c < 21; ++c) {
            if (c < 3 || c > 5) {
                ASSERT_EQ(u[c], p[c]) << "column " << c << " of row " << i;
            }
        }
    }
    std::printf("export --crs EPSG:32632 vs GeographicLib over %zu epochs: max |dE|,|dN| %.2e m, max |d gamma| %.2e "
                "deg\n",
                utm_rows.size(), worst_m, worst_gamma);
    EXPECT_LT(worst_m, 1e-3);
    EXPECT_LT(worst_gamma, 1e-6);
}

TEST_F(MapFramesCli, ExportHeightsInEgm96) {
    const std::string geo = tmp_.file("geo.csv"), msl = tmp_.file("msl.csv");
    ASSERT_EQ(geotraj("export flight-1 --format csv --out " + geo).exit_code, 0);
    const test::CommandRun r = geotraj("export flight-1 --format csv --height egm96 --out " + msl);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("in WGS 84 + EGM96 height"), std::string::npos) << r.out;
    std::string h1, h2;
    const auto geo_rows = csv_rows(test::read_text_file(geo), h1);
    const auto msl_rows = csv_rows(test::read_text_file(msl), h2);
    EXPECT_EQ(h2, client::kTrajectoryCsvHeader);
    ASSERT_EQ(msl_rows.size(), geo_rows.size());
    const client::MapFrame egm96(client::MapFrameSpec{"", "egm96"}); // checked against NGA's values
    for (std::size_t i = 0; i < geo_rows.size(); i += 97) {
        const double lat = std::stod(geo_rows[i][3]), lon = std::stod(geo_rows[i][4]), h = std::stod(geo_rows[i][5]);
        const double H = std::stod(msl_rows[i][5]);
        EXPECT_NEAR(H, egm96.to_map(nav::Geodetic{lat * kDeg, lon * kDeg, h}).height_m, 1e-4);
        EXPECT_GT(h - H, 40.0) << "the geoid is about 48 m above the ellipsoid near Stuttgart";
        EXPECT_LT(h - H, 55.0);
        EXPECT_EQ(msl_rows[i][3], geo_rows[i][3]);
    }
}

TEST_F(MapFramesCli, BadMapFramesFailInOneSentenceAndWriteNothing) {
    struct Case {
        std::string args, message;
    };
    const std::string out = tmp_.file("x.csv");
    const std::vector<Case> cases = {
        {"--format sbet --crs EPSG:32632",
         "geotraj export: --crs and --height go with --format csv only: SBET is geographic by definition (latitude, "
         "longitude, ellipsoidal height)\n"},
        {"--format geojson --height egm96",
         "geotraj export: --crs and --height go with --format csv only: GeoJSON is WGS84 longitude, latitude and "
         "ellipsoidal height (RFC 7946)\n"},
        {"--format csv --crs EPSG:999999",
         "geotraj export: --crs 'EPSG:999999' is not a coordinate reference system PROJ knows\n"},
        {"--format csv --crs EPSG:4326",
         "geotraj export: --crs 'EPSG:4326' (WGS 84) is not a projected CRS: give a map projection such as "
         "EPSG:32632 (UTM zone 32N), or leave --crs out for latitude and longitude\n"},
        {"--format csv --crs EPSG:32632 --height EPSG:3855", "needs the grid file"},
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(c.args);
        const test::CommandRun r = geotraj("export flight-1 --out " + out + " " + c.args);
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
        EXPECT_FALSE(std::filesystem::exists(tmp_.file("x.prj")));
    }
    const test::CommandRun r = geotraj("export flight-1 --format csv --crs EPSG:32632 --out " + tmp_.file("x.prj"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("the .prj file of the CRS would overwrite"), std::string::npos) << r.err;
}

TEST_F(MapFramesCli, PoseGivesGridCoordinates) {
    const int64_t mid = (first_utime_ + last_utime_) / 2;
    char at[32];
    std::snprintf(at, sizeof at, "%.3f", sow(mid));
    const test::CommandRun r = geotraj(std::string("pose flight-1 --at ") + at + " --gps-week " +
                                       std::to_string(nav::gps_week_of(mid)) + " --crs EPSG:32632 --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const Utm ref = utm32(j.at("lat_deg").get<double>(), j.at("lon_deg").get<double>());
    EXPECT_EQ(j.at("crs"), "WGS 84 / UTM zone 32N");
    EXPECT_NEAR(j.at("easting_m").get<double>(), ref.x, 1e-3);
    EXPECT_NEAR(j.at("northing_m").get<double>(), ref.y, 1e-3);
    EXPECT_NEAR(j.at("grid_convergence_deg").get<double>(), ref.gamma_deg, 1e-6);
    EXPECT_NEAR(j.at("scale_factor").get<double>(), ref.k, 1e-9);
    EXPECT_DOUBLE_EQ(j.at("height_m").get<double>(), j.at("h_m").get<double>());

    const test::CommandRun text = geotraj(std::string("pose flight-1 --at ") + at + " --gps-week " +
                                          std::to_string(nav::gps_week_of(mid)) + " --crs EPSG:32632+5773");
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("grid:      E "), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("(WGS 84 / UTM zone 32N + EGM96 height)"), std::string::npos) << text.out;
}

// Omega/phi/kappa in the grid frame against the local-ENU ones rotated by GeographicLib's
// convergence and factored independently; positions against GeographicLib; the std
// rotated, not changed in size; labels from the times file in the photogrammetry layout.
TEST_F(MapFramesCli, EventsInTheGridFrame) {
    const std::string times = tmp_.file("times.txt");
    {
        std::ofstream f(times);
        int n = 0;
        for (int64_t t = first_utime_ + 2'000'000; t < last_utime_ - 2'000'000; t += 7'300'000) {
            char line[64];
            std::snprintf(line, sizeof line, "%.3f IMG_%04d.JPG\n", sow(t), ++n);
            f << line;
        }
    }
    const std::string week = std::to_string(nav::gps_week_of(first_utime_));
    const std::string mount = " --lever-arm 0.3,-0.2,0.5 --boresight 1.5,-2,90 --gps-week " + week;
    const test::CommandRun enu = geotraj("events flight-1 --times " + times + mount);
    ASSERT_EQ(enu.exit_code, 0) << enu.err;
    const test::CommandRun grid = geotraj("events flight-1 --times " + times + mount + " --crs EPSG:32632");
    ASSERT_EQ(grid.exit_code, 0) << grid.err;
    const std::string photo_path = tmp_.file("photo.csv");
    const test::CommandRun photo =
        geotraj("events flight-1 --times " + times + mount +
                " --crs EPSG:32632 --height egm96 --layout photogrammetry --out " + photo_path);
    ASSERT_EQ(photo.exit_code, 0) << photo.err;
    EXPECT_NE(photo.out.find("in WGS 84 / UTM zone 32N + EGM96 height, WKT in " + tmp_.file("photo.prj")),
              std::string::npos)
        << photo.out;

    std::string he, hg, hp;
    const auto e_rows = csv_rows(enu.out, he);
    const auto g_rows = csv_rows(grid.out, hg);
    const auto p_rows = csv_rows(test::read_text_file(photo_path), hp);
    EXPECT_EQ(hg, client::kEventsGridCsvHeader);
    EXPECT_EQ(hp, client::kEventsPhotogrammetryCsvHeader);
    ASSERT_GE(e_rows.size(), 10U);
    ASSERT_EQ(g_rows.size(), e_rows.size());
    ASSERT_EQ(p_rows.size(), e_rows.size());
    double worst_kappa = 0.0;
    for (std::size_t i = 0; i < e_rows.size(); ++i) {
        const auto &e = e_rows[i];
        const auto &g = g_rows[i];
        const auto &p = p_rows[i];
        ASSERT_EQ(e.size(), 21U);
        ASSERT_EQ(g.size(), 24U);
        ASSERT_EQ(p.size(), 13U);
        char label[32];
        std::snprintf(label, sizeof label, "IMG_%04zu.JPG", i + 1);
        EXPECT_EQ(g[2], label);
        EXPECT_EQ(p[0], label);
        const Utm ref = utm32(std::stod(e[6]), std::stod(e[7]));
        EXPECT_NEAR(std::stod(g[7]), ref.x, 1e-3);
        EXPECT_NEAR(std::stod(g[8]), ref.y, 1e-3);
        EXPECT_NEAR(std::stod(g[16]), ref.gamma_deg, 1e-6);
        // R_grid = Rz(gamma) R_enu, with R_enu = Rx(omega) Ry(phi) Rz(kappa) from the ENU columns;
        // kappa = atan2(-R12, R11), omega = atan2(-R23, R33), phi = asin(R13).
        const Eigen::Matrix3d R_enu = (Eigen::AngleAxisd(std::stod(e[9]) * kDeg, Eigen::Vector3d::UnitX()) *
                                       Eigen::AngleAxisd(std::stod(e[10]) * kDeg, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(std::stod(e[11]) * kDeg, Eigen::Vector3d::UnitZ()))
                                          .toRotationMatrix();
        const Eigen::Matrix3d R = Eigen::AngleAxisd(ref.gamma_deg * kDeg, Eigen::Vector3d::UnitZ()) * R_enu;
        const double kappa = std::atan2(-R(0, 1), R(0, 0)) / kDeg, omega = std::atan2(-R(1, 2), R(2, 2)) / kDeg;
        const double phi = std::asin(R(0, 2)) / kDeg;
        const double dk = std::remainder(std::stod(g[12]) - kappa, 360.0);
        worst_kappa = std::max(worst_kappa, std::abs(dk));
        EXPECT_NEAR(dk, 0.0, 1e-6);
        EXPECT_NEAR(std::remainder(std::stod(g[10]) - omega, 360.0), 0.0, 1e-6);
        EXPECT_NEAR(std::stod(g[11]), phi, 1e-6);
        // the photogrammetry layout: the same grid orientation, EGM96 heights
        EXPECT_EQ(p[1], g[7]);
        EXPECT_EQ(p[4], g[10]);
        EXPECT_EQ(p[6], g[12]);
        EXPECT_GT(std::stod(g[9]) - std::stod(p[3]), 40.0);
        // std: the horizontal pair turned by gamma (and scaled by k), the height's kept
        const double se = std::stod(e[16]), sn = std::stod(e[15]), k = std::stod(g[17]);
        const double sE = std::stod(g[18]), sN = std::stod(g[19]);
        EXPECT_NEAR(std::hypot(sE, sN), k * std::hypot(se, sn), 2e-4);
        EXPECT_EQ(g[20], e[17]);
        // the angle std (propagated from roll/pitch/yaw: ExteriorOrientation.OpkStdMatchesMonteCarlo)
        for (std::size_t c = 0; c < 3; ++c) {
            EXPECT_EQ(p[10 + c], g[21 + c]);
            EXPECT_GT(std::stod(g[21 + c]), 0.0);
        }
    }
    std::printf("events --crs EPSG:32632: %zu events, max |kappa - independent rotation| %.2e deg\n", e_rows.size(),
                worst_kappa);

    const test::CommandRun no_crs = geotraj("events flight-1 --times " + times + mount + " --layout photogrammetry");
    EXPECT_EQ(no_crs.exit_code, 1);
    EXPECT_EQ(no_crs.err,
              "geotraj events: --layout photogrammetry needs --crs: image orientations go in a projected CRS\n");
}

} // namespace
} // namespace geotraj
