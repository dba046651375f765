// Loading an HTML file in headless Chromium (Debian `chromium`) for the report tests: the DOM
// after load (--dump-dom) and every console message Chromium logged (script errors, failed
// loads). Each load gets a fresh, empty profile directory; the background-networking flags
// keep Chromium from reaching out on a closed network.
#pragma once

#include <string>
#include <vector>

namespace geotraj::test {

struct ChromiumLoad {
    int exit_code = -1;
    std::string dom;                  // the serialized DOM after load
    std::vector<std::string> console; // stderr lines of console messages ("...:CONSOLE...")
    std::string command;              // what was run, for failure messages
};

// Throws std::runtime_error with a clear sentence when `chromium` is not an executable file.
// `work_dir` must exist; the profile and the output files are made inside it.
ChromiumLoad load_in_chromium(const std::string &chromium, const std::string &html_path, const std::string &work_dir);

// Writes a PNG of the page (window width x height px); returns Chromium's exit code.
int screenshot_in_chromium(const std::string &chromium, const std::string &html_path, const std::string &png_path,
                           const std::string &work_dir, int width_px = 1200, int height_px = 3000);

} // namespace geotraj::test
