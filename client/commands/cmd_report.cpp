// `geotraj report MISSION [--solution ID] --out report.html`: one self-contained HTML file
// with the solution summary and plots of the trajectory, its accuracy, the DGPS residuals
// and the sensor errors (html_report.hpp), viewable without network access.
#include "client/cli/database_access.hpp"
#include "client/commands/command.hpp"
#include "client/report/html_report.hpp"
#include "client/report/report_data.hpp"
#include "storage/mission_repo.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace geotraj::client {

namespace {

struct ReportOptions {
    DatabaseOptions db;
    std::string mission;
    std::optional<int64_t> solution_id;
    std::string out_path;
};

// The output file, opened before the work so that an unwritable path fails at once.
class OutputFile {
public:
    explicit OutputFile(const std::string &path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
        if (f_ == nullptr) {
            throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
        }
    }
    ~OutputFile() {
        if (f_ != nullptr) {
            std::fclose(f_);
        }
    }
    OutputFile(const OutputFile &) = delete;
    OutputFile &operator=(const OutputFile &) = delete;

    void write_and_close(const std::string &text) {
        const bool written = std::fwrite(text.data(), 1, text.size(), f_) == text.size();
        const int error = errno;
        const bool closed = std::fclose(f_) == 0;
        f_ = nullptr;
        if (!written || !closed) {
            throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(written ? errno : error));
        }
    }

private:
    std::string path_;
    std::FILE *f_;
};

int run_report(const ReportOptions &o) {
    const std::unique_ptr<storage::Database> db = open_database(o.db);
    const storage::MissionRow mission = find_mission(*db, o.mission);
    const storage::SolutionRow solution = select_solution(*db, mission, o.solution_id);
    const std::optional<storage::MissionSummary> summary = storage::MissionRepo(*db).summary(mission.id);
    if (!summary) {
        throw std::runtime_error("mission '" + o.mission + "' disappeared from " + db->path());
    }
    OutputFile out(o.out_path);
    const ReportData data = load_report_data(*db, *summary, solution);
    const std::string html = render_html_report(data);
    out.write_and_close(html);
    std::cout << "report of mission " << mission.name << ", solution " << solution.id << ": " << o.out_path << " ("
              << html.size() << " bytes)\n";
    return 0;
}

} // namespace

Command add_report_command(CLI::App &app) {
    auto opts = std::make_shared<ReportOptions>();
    CLI::App *cmd = app.add_subcommand(
        "report", "Write one self-contained HTML file with the solution summary and plots of a mission");
    cmd->add_option("mission", opts->mission, "The mission's name")->required();
    cmd->add_option("--solution", opts->solution_id, "The solution id (default: the newest ok solution)");
    cmd->add_option("--out", opts->out_path, "The HTML file to write")->required();
    add_database_options(*cmd, opts->db);
    return {cmd, [opts] { return run_report(*opts); }};
}

} // namespace geotraj::client
