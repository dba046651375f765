#include "tests/client/commands/headless_chromium.hpp"

#include "tests/support/command_run.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <stdlib.h> // mkdtemp
#include <sys/wait.h>

namespace geotraj::test {

namespace {

std::string quoted(const std::string &s) { return shell_quoted(s); }

std::string read_all(const std::string &path) { return read_text_file(path); }

void require_executable(const std::string &chromium) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (chromium.empty() || !fs::is_regular_file(chromium, ec) ||
        (fs::status(chromium, ec).permissions() & fs::perms::owner_exec) == fs::perms::none) {
        throw std::runtime_error("headless Chromium not found at '" + chromium +
                                 "': install the Debian package chromium (deploy/install-deps.sh)");
    }
}

// A new empty profile directory, so no state of an earlier run is reused.
std::string new_profile(const std::string &work_dir) {
    std::string templ = (std::filesystem::path(work_dir) / "chromium-profile-XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr) {
        throw std::runtime_error("cannot create a Chromium profile directory in " + work_dir);
    }
    return templ;
}

std::string base_command(const std::string &chromium, const std::string &work_dir) {
    return "timeout 120 " + quoted(chromium) +
           " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
           " --disable-component-update --disable-sync --user-data-dir=" +
           quoted(new_profile(work_dir));
}

std::string file_url(const std::string &path) { return "file://" + std::filesystem::absolute(path).string(); }

int run(const std::string &cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

ChromiumLoad load_in_chromium(const std::string &chromium, const std::string &html_path, const std::string &work_dir) {
    require_executable(chromium);
    const std::string dom_path = (std::filesystem::path(work_dir) / "chromium-dom.html").string();
    const std::string log_path = (std::filesystem::path(work_dir) / "chromium-stderr.txt").string();
    ChromiumLoad r;
    r.command = base_command(chromium, work_dir) + " --enable-logging=stderr --v=0 --dump-dom " +
                quoted(file_url(html_path)) + " > " + quoted(dom_path) + " 2> " + quoted(log_path);
    r.exit_code = run(r.command);
    r.dom = read_all(dom_path);
    std::ifstream log(log_path);
    for (std::string line; std::getline(log, line);) {
        if (line.find(":CONSOLE") != std::string::npos) {
            r.console.push_back(line);
        }
    }
    return r;
}

int screenshot_in_chromium(const std::string &chromium, const std::string &html_path, const std::string &png_path,
                           const std::string &work_dir, int width_px, int height_px) {
    require_executable(chromium);
    const std::string log_path = (std::filesystem::path(work_dir) / "chromium-screenshot-stderr.txt").string();
    return run(base_command(chromium, work_dir) + " --hide-scrollbars --window-size=" + std::to_string(width_px) + "," +
               std::to_string(height_px) + " --screenshot=" + quoted(png_path) + " " + quoted(file_url(html_path)) +
               " > " + quoted(log_path) + " 2>&1");
}

} // namespace geotraj::test
