// A progress bar on stderr for long work (import, simulate, export, process --wait): one
// line redrawn in place with '\r', at most every `min_redraw` (10 per second), drawn only
// when its stream is a terminal (isatty) so that logs and pipes stay clean.
//
//     Progress bar("export", total_epochs, "epochs");
//     for (...) { ...; bar.update(done); }
//     bar.finish();
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace geotraj::client {

// One line of a bar, without '\r' or newline, e.g.
//   "export [#########...........]  45.2%  12345/27315 epochs  3.21k epochs/s"
// total <= 0 means unknown: no bar and no percentage. The rate is done / elapsed_s (not shown
// before 0.05 s have passed), formatted by format_count.
std::string format_progress(std::string_view label, int64_t done, int64_t total, std::string_view unit,
                            double elapsed_s);

// A rate: "2.5" below 100, "9999" below 10,000, then "12.3k", "4.56M".
std::string format_count(double n);

class Progress {
public:
    using Clock = std::chrono::steady_clock;

    // Draws on `out` only when it is a terminal.
    Progress(std::string label, int64_t total, std::string unit, std::FILE *out = stderr);
    // Draws on `out` when `enabled` (for tests of the drawing itself).
    Progress(std::string label, int64_t total, std::string unit, std::FILE *out, bool enabled);
    ~Progress(); // finish() if not done yet
    Progress(const Progress &) = delete;
    Progress &operator=(const Progress &) = delete;

    bool enabled() const { return enabled_; }
    void set_total(int64_t total) { total_ = total; }
    // Records progress; redraws when min_redraw has passed since the last drawing.
    void update(int64_t done);
    // Draws the final state and ends the line (nothing when disabled).
    void finish();

    static constexpr std::chrono::milliseconds min_redraw{100};

private:
    void draw();

    std::string label_;
    int64_t total_ = 0;
    std::string unit_;
    std::FILE *out_ = nullptr;
    bool enabled_ = false;
    bool finished_ = false;
    int64_t done_ = 0;
    Clock::time_point start_;
    Clock::time_point last_draw_;
    std::size_t last_width_ = 0;
};

} // namespace geotraj::client
