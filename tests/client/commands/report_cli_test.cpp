// `geotraj report`: a simulated flight with three DGPS outliers is processed by the worker's
// own code path into a real SQLite file, the real executable writes the report, and headless
// Chromium loads it: no console message at all, every plot there, the rejected epochs marked,
// the tables showing the stored solution, the mission name escaped, nothing loaded from the
// network. The console check itself is shown to catch a page with a script error. Error cases
// give one sentence and exit code 1.
#include "service/nav/earth.hpp"
#include "storage/database.hpp"
#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "tests/client/commands/headless_chromium.hpp"
#include "tests/support/command_run.hpp"
#include "tests/support/processed_mission.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;
using geotraj::test::TempDir;

// User input with every character HTML cares about.
const std::string kMission = "S\xc3\xbc"
                             "d <b>7</b> & \"x\" 'y'";
const std::string kPending = "pending";
const std::string kTruth = "truth";
const std::size_t kOutlierIndex[3] = {50, 110, 170};

using CliRun = geotraj::test::CommandRun;

CliRun run_geotraj(const TempDir &dir, const std::string &args) {
    return geotraj::test::run_command(dir, GEOTRAJ_EXE, args);
}

std::string quoted(const std::string &s) { return geotraj::test::shell_quoted(s); }

std::string read_file(const std::string &path) { return geotraj::test::read_text_file(path); }

int count(const std::string &text, const std::string &what) {
    int n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) {
        ++n;
    }
    return n;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// The markup of the element <svg id="ID" ...> ... </svg>.
std::string svg_element(const std::string &dom, const std::string &id) {
    const std::size_t a = dom.find("<svg id=\"" + id + "\"");
    if (a == std::string::npos) {
        return {};
    }
    const std::size_t b = dom.find("</svg>", a);
    return b == std::string::npos ? std::string() : dom.substr(a, b + 6 - a);
}

// The number of x,y pairs in all polylines of some markup.
int polyline_points(const std::string &markup) {
    int n = 0;
    for (std::size_t p = markup.find("<polyline"); p != std::string::npos; p = markup.find("<polyline", p + 1)) {
        const std::size_t a = markup.find("points=\"", p) + 8;
        const std::size_t b = markup.find('"', a);
        n += count(markup.substr(a, b - a), ",");
    }
    return n;
}

class ReportCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new TempDir();
        db_path_ = new std::string(dir_->file("geotraj.sqlite"));
        namespace nav = geotraj::nav;
        namespace sim = geotraj::sim;
        geotraj::test::Flight flight = geotraj::test::simulate_flight(
            geotraj::test::survey_plan(240.0, 2), sim::imu_preset("bias-only"), sim::DgpsSimConfig{});
        // three DGPS fixes 4 m off to the north: the adjustment must reject them
        for (const std::size_t i : kOutlierIndex) {
            nav::Geodetic &p = flight.dgps.fixes.at(i).pos;
            p.lat_rad += 4.0 / (nav::radii(p.lat_rad).M_m + p.h_m);
        }
        geotraj::storage::Database db(*db_path_);
        geotraj::test::store_flight(db, kMission, "P1 <x>", flight);
        const auto outcomes = geotraj::test::run_queued_jobs(db);
        ASSERT_EQ(outcomes.size(), 1u);
        geotraj::test::store_flight(db, kPending, "P2", flight); // closed, its job never run
        // a solution with zero std, no residuals and no sensor errors
        truth_epochs_ = static_cast<int64_t>(flight.imu.samples.size());
        geotraj::test::store_truth_solution(db, geotraj::test::store_flight(db, kTruth, "P3", flight), flight);
    }
    static void TearDownTestSuite() {
        delete db_path_;
        delete dir_;
    }

    static TempDir *dir_;
    static std::string *db_path_;
    static int64_t truth_epochs_;
};

TempDir *ReportCli::dir_ = nullptr;
std::string *ReportCli::db_path_ = nullptr;
int64_t ReportCli::truth_epochs_ = 0;

TEST_F(ReportCli, RendersInChromiumWithEveryPlotAndNoConsoleMessage) {
    geotraj::storage::Database db(*db_path_, geotraj::storage::OpenMode::ReadOnly);
    const auto mission = geotraj::storage::MissionRepo(db).find_by_name(kMission);
    ASSERT_TRUE(mission);
    geotraj::storage::SolutionRepo solutions(db);
    const std::vector<geotraj::storage::SolutionRow> list = solutions.list(mission->id);
    ASSERT_EQ(list.size(), 1u);
    const geotraj::storage::SolutionRow &s = list[0];
    ASSERT_EQ(s.status, geotraj::storage::SolutionStatus::Ok) << s.message;
    EXPECT_GE(s.dgps_rejected, 3); // the injected outliers
    const std::vector<geotraj::storage::SensorErrorRow> errors = solutions.sensor_errors(s.id);
    ASSERT_FALSE(errors.empty());

    const TempDir out_dir;
    const std::string html_path = out_dir.file("report.html");
    const CliRun r = run_geotraj(out_dir, "report " + quoted(kMission) + " --db " + *db_path_ + " --out " + html_path);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::string html = read_file(html_path);
    EXPECT_EQ(r.out, "report of mission " + kMission + ", solution " + std::to_string(s.id) + ": " + html_path + " (" +
                         std::to_string(html.size()) + " bytes)\n");
    std::printf("report of a %lld-epoch solution: %zu bytes\n", static_cast<long long>(s.trajectory_epochs),
                html.size());

    // self-contained: nothing to fetch, nothing to run
    const std::string html_lower = lower(html);
    EXPECT_EQ(html_lower.find("http:"), std::string::npos);
    EXPECT_EQ(html_lower.find("https:"), std::string::npos);
    EXPECT_EQ(html_lower.find("<script"), std::string::npos);
    EXPECT_EQ(html_lower.find("src="), std::string::npos);
    EXPECT_EQ(html_lower.find("href="), std::string::npos);
    EXPECT_EQ(html_lower.find("@import"), std::string::npos);
    EXPECT_EQ(count(html_lower, "url("), count(html_lower, "url(#")); // only references inside the page

    const TempDir work;
    const geotraj::test::ChromiumLoad page = geotraj::test::load_in_chromium(GEOTRAJ_CHROMIUM, html_path, work.path());
    ASSERT_EQ(page.exit_code, 0) << page.command;
    EXPECT_TRUE(page.console.empty()) << page.console.size() << " console messages, the first: " << page.console[0];
    ASSERT_NE(page.dom.find("</html>"), std::string::npos) << "no DOM from " << page.command;
    const std::string dom_lower = lower(page.dom);
    EXPECT_EQ(dom_lower.find("http:"), std::string::npos);
    EXPECT_EQ(dom_lower.find("https:"), std::string::npos);

    // the mission name is text, not markup
    EXPECT_NE(page.dom.find("<title>geotraj report: S\xc3\xbc"
                            "d &lt;b&gt;7&lt;/b&gt; &amp; \"x\" 'y'</title>"),
              std::string::npos);
    EXPECT_EQ(page.dom.find("<b>"), std::string::npos);
    EXPECT_NE(page.dom.find("<td>P1 &lt;x&gt;</td>"), std::string::npos);

    // every plot, with its curves
    std::set<std::string> units;
    bool noise_model = false;
    for (const auto &e : errors) {
        if (e.name.rfind(geotraj::storage::kNoiseModelPrefix, 0) == 0) {
            noise_model = true; // the smoother's noise model: its own table, no plot
            continue;
        }
        units.insert(e.unit);
    }
    EXPECT_TRUE(noise_model);
    EXPECT_NE(page.dom.find("id=\"noise-model-table\""), std::string::npos);
    std::vector<std::string> ids = {"plot-ground-track", "plot-height",       "plot-roll-pitch", "plot-yaw",
                                    "plot-std-position", "plot-std-attitude", "plot-residuals"};
    for (std::size_t u = 1; u <= units.size(); ++u) {
        ids.push_back("plot-sensor-errors-" + std::to_string(u));
    }
    EXPECT_EQ(count(page.dom, "<svg"), static_cast<int>(ids.size()));
    for (const std::string &id : ids) {
        const std::string svg = svg_element(page.dom, id);
        ASSERT_FALSE(svg.empty()) << id;
        EXPECT_NE(svg.find("<title>"), std::string::npos) << id;
        EXPECT_GE(count(svg, "class=\"tick\""), 6) << id;
        EXPECT_GE(count(svg, "class=\"axis-label\""), 2) << id;
        if (id.rfind("plot-sensor-errors-", 0) != 0) {
            EXPECT_GE(polyline_points(svg), 50) << id;
        }
    }
    EXPECT_NE(svg_element(page.dom, "plot-ground-track").find(">east of the first epoch (m)</text>"),
              std::string::npos);
    EXPECT_NE(svg_element(page.dom, "plot-roll-pitch").find(">angle (deg)</text>"), std::string::npos);
    // one dashed line per rejected epoch, one table row each
    const std::string residuals = svg_element(page.dom, "plot-residuals");
    EXPECT_EQ(count(residuals, "class=\"rejected\""), s.dgps_rejected);
    EXPECT_EQ(count(residuals, "<polyline"), 3);
    const std::size_t table = page.dom.find("<table id=\"rejected-table\">");
    ASSERT_NE(table, std::string::npos);
    const std::string rejected_table = page.dom.substr(table, page.dom.find("</table>", table) - table);
    EXPECT_EQ(count(rejected_table, "<tr>"), 1 + s.dgps_rejected);
    // one error bar per estimated sensor error, one table row each
    int bars = 0;
    for (std::size_t u = 1; u <= units.size(); ++u) {
        bars += count(svg_element(page.dom, "plot-sensor-errors-" + std::to_string(u)), "class=\"error-bar\"");
    }
    const auto &prefix = geotraj::storage::kNoiseModelPrefix;
    const auto noise_rows =
        std::count_if(errors.begin(), errors.end(), [&](const auto &e) { return e.name.rfind(prefix, 0) == 0; });
    EXPECT_EQ(bars, static_cast<int>(errors.size() - static_cast<std::size_t>(noise_rows)));
    for (const auto &e : errors) {
        const std::string shown = e.name.rfind(prefix, 0) == 0 ? e.name.substr(prefix.size()) : e.name;
        EXPECT_NE(page.dom.find("<td>" + shown + "</td>"), std::string::npos) << e.name;
    }

    // the summary shows the stored solution
    char sigma0[32];
    std::snprintf(sigma0, sizeof sigma0, "%.4f", s.sigma0);
    EXPECT_NE(page.dom.find("<th>sigma0</th><td>" + std::string(sigma0) + "</td>"), std::string::npos);
    EXPECT_NE(page.dom.find("<th>iterations</th><td>" + std::to_string(s.iterations) +
                            (s.converged ? ", converged" : ", NOT converged") + "</td>"),
              std::string::npos);
    EXPECT_NE(page.dom.find("<th>DGPS epochs rejected</th><td>" + std::to_string(s.dgps_rejected) + "</td>"),
              std::string::npos);
    EXPECT_NE(page.dom.find("<th>trajectory epochs</th><td>" + std::to_string(s.trajectory_epochs) + "</td>"),
              std::string::npos);
    EXPECT_NE(page.dom.find("<th>global test</th><td>"), std::string::npos);
    EXPECT_NE(page.dom.find("<th>lever arm x / y / z (m, body FRD)</th>"), std::string::npos);
    EXPECT_NE(page.dom.find("<th>processing time (s)</th>"), std::string::npos);
    ASSERT_TRUE(s.input);
    EXPECT_NE(page.dom.find("<th>DGPS fixes used</th><td>" + std::to_string(s.input->dgps_fixed) + " fixed, "),
              std::string::npos);
    EXPECT_NE(page.dom.find("<th>IMU gaps</th><td>"), std::string::npos);

    // a picture to look at when GEOTRAJ_REPORT_SCREENSHOT names a PNG file
    if (const char *png = std::getenv("GEOTRAJ_REPORT_SCREENSHOT")) {
        EXPECT_EQ(geotraj::test::screenshot_in_chromium(GEOTRAJ_CHROMIUM, html_path, png, work.path(), 1000, 7000), 0);
        fs::copy_file(html_path, std::string(png) + ".html", fs::copy_options::overwrite_existing);
    }
}

// The console check catches a broken page, and is quiet on a good one.
TEST(ChromiumConsole, ReportsAScriptErrorAndNothingOnACleanPage) {
    const TempDir dir;
    const std::string bad = dir.write("bad.html", "<!DOCTYPE html><html><head><title>bad</title></head><body><p>x</p>"
                                                  "<script>undefined_fn()</script></body></html>\n");
    const geotraj::test::ChromiumLoad b = geotraj::test::load_in_chromium(GEOTRAJ_CHROMIUM, bad, dir.path());
    ASSERT_EQ(b.exit_code, 0) << b.command;
    ASSERT_EQ(b.console.size(), 1u);
    EXPECT_NE(b.console[0].find("undefined_fn is not defined"), std::string::npos) << b.console[0];

    const std::string good = dir.write("good.html", "<!DOCTYPE html><html><head><title>good</title></head><body>"
                                                    "<svg id=\"s\" width=\"10\" height=\"10\"></svg></body></html>\n");
    const geotraj::test::ChromiumLoad g = geotraj::test::load_in_chromium(GEOTRAJ_CHROMIUM, good, dir.path());
    ASSERT_EQ(g.exit_code, 0) << g.command;
    EXPECT_TRUE(g.console.empty()) << g.console[0];
    EXPECT_NE(g.dom.find("<svg id=\"s\""), std::string::npos);
}

TEST(ChromiumConsole, AMissingChromiumIsAnErrorNotASkip) {
    const TempDir dir;
    const std::string page = dir.write("p.html", "<!DOCTYPE html><title>p</title>\n");
    try {
        geotraj::test::load_in_chromium(dir.file("no-such-chromium"), page, dir.path());
        FAIL() << "no exception";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()), "headless Chromium not found at '" + dir.file("no-such-chromium") +
                                             "': install the Debian package chromium (deploy/install-deps.sh)");
    }
}

// Flat curves (zero std), no residuals and no sensor errors still give every plot with
// labelled axes, and say so.
TEST_F(ReportCli, SolutionWithoutResidualsOrSensorErrors) {
    const TempDir out;
    const std::string html_path = out.file("truth.html");
    const CliRun r = run_geotraj(out, "report " + kTruth + " --db " + *db_path_ + " --out " + html_path);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string html = read_file(html_path);
    EXPECT_EQ(count(html, "<svg"), 7);
    EXPECT_NE(html.find("<th>trajectory epochs</th><td>" + std::to_string(truth_epochs_) + "</td>"), std::string::npos);
    EXPECT_NE(html.find("<p>No DGPS epoch was rejected.</p>"), std::string::npos);
    EXPECT_NE(html.find("<p>The solution estimated no sensor errors.</p>"), std::string::npos);
    EXPECT_EQ(html.find("nan"), std::string::npos);
    EXPECT_EQ(html.find("inf"), std::string::npos);
    const std::string std_plot = svg_element(html, "plot-std-position");
    EXPECT_GE(count(std_plot, "class=\"tick\""), 6);
    EXPECT_EQ(count(std_plot, "<polyline"), 3);
    EXPECT_EQ(count(svg_element(html, "plot-residuals"), "<polyline"), 0);
}

// One sentence on stderr and exit code 1 for each failure, 2 for a usage error (one test:
// the processed database is made once per test process).
TEST_F(ReportCli, ErrorsAreOneSentenceAndExitCode1) {
    const TempDir out;
    {
        SCOPED_TRACE("unknown mission");
        const CliRun r = run_geotraj(out, "report nope --db " + *db_path_ + " --out " + out.file("r.html"));
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_EQ(r.err, "geotraj report: no mission named 'nope' in " + *db_path_ + "\n");
        EXPECT_FALSE(fs::exists(out.file("r.html")));
    }
    {
        SCOPED_TRACE("no solution yet");
        const CliRun r = run_geotraj(out, "report " + kPending + " --db " + *db_path_ + " --out " + out.file("r.html"));
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_EQ(r.err, "geotraj report: mission '" + kPending + "' has no solution yet (state: closed)\n");
        EXPECT_FALSE(fs::exists(out.file("r.html")));
    }
    {
        SCOPED_TRACE("unknown solution id");
        const CliRun r = run_geotraj(out, "report " + quoted(kMission) + " --solution 999 --db " + *db_path_ +
                                              " --out " + out.file("r.html"));
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_EQ(r.err, "geotraj report: mission '" + kMission + "' has no solution 999\n");
        EXPECT_FALSE(fs::exists(out.file("r.html")));
    }
    {
        SCOPED_TRACE("unwritable output");
        const std::string path = out.file("no-such-dir") + "/r.html";
        const CliRun r = run_geotraj(out, "report " + quoted(kMission) + " --db " + *db_path_ + " --out " + path);
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_EQ(r.err, "geotraj report: cannot write " + path + ": No such file or directory\n");
        EXPECT_EQ(r.out, "");
    }
    {
        SCOPED_TRACE("missing database");
        const CliRun r = run_geotraj(out, "report " + quoted(kMission) + " --db " + out.file("none.sqlite") +
                                              " --out " + out.file("r.html"));
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_EQ(r.err, "geotraj report: cannot open database " + out.file("none.sqlite") + ": no such file\n");
    }
    {
        SCOPED_TRACE("usage");
        const CliRun help = run_geotraj(out, "report --help");
        EXPECT_EQ(help.exit_code, 0);
        EXPECT_NE(help.out.find("--out"), std::string::npos);
        EXPECT_NE(help.out.find("--solution"), std::string::npos);
        const CliRun no_out = run_geotraj(out, "report " + quoted(kMission) + " --db " + *db_path_);
        EXPECT_EQ(no_out.exit_code, 2);
        EXPECT_NE(no_out.err.find("--out is required"), std::string::npos) << no_out.err;
    }
}

} // namespace
