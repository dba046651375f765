#include "client/cli/progress.hpp"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace geotraj::client {

namespace {

constexpr int kBarWidth = 24;

bool is_terminal(std::FILE *out) { return out != nullptr && ::isatty(::fileno(out)) == 1; }

} // namespace

std::string format_count(double n) {
    char buf[32];
    if (n < 100.0) {
        std::snprintf(buf, sizeof buf, "%.1f", n);
    } else if (n < 1e4) {
        std::snprintf(buf, sizeof buf, "%.0f", n);
    } else if (n < 1e6) {
        std::snprintf(buf, sizeof buf, "%.1fk", n / 1e3);
    } else {
        std::snprintf(buf, sizeof buf, "%.2fM", n / 1e6);
    }
    return buf;
}

std::string format_progress(std::string_view label, int64_t done, int64_t total, std::string_view unit,
                            double elapsed_s) {
    std::string line(label);
    char buf[64];
    if (total > 0) {
        const double fraction = std::clamp(static_cast<double>(done) / static_cast<double>(total), 0.0, 1.0);
        const int filled = static_cast<int>(std::floor(fraction * kBarWidth));
        line += " [";
        line.append(static_cast<std::size_t>(filled), '#');
        line.append(static_cast<std::size_t>(kBarWidth - filled), '.');
        std::snprintf(buf, sizeof buf, "] %5.1f%%  ", fraction * 100.0);
        line += buf;
        line += std::to_string(done) + "/" + std::to_string(total);
    } else {
        line += "  " + std::to_string(done);
    }
    if (!unit.empty()) {
        line += " ";
        line += unit;
    }
    if (elapsed_s >= 0.05) {
        line += "  " + format_count(static_cast<double>(done) / elapsed_s);
        if (!unit.empty()) {
            line += " ";
            line += unit;
        }
        line += "/s";
    }
    return line;
}

Progress::Progress(std::string label, int64_t total, std::string unit, std::FILE *out)
    : Progress(std::move(label), total, std::move(unit), out, is_terminal(out)) {}

Progress::Progress(std::string label, int64_t total, std::string unit, std::FILE *out, bool enabled)
    : label_(std::move(label)), total_(total), unit_(std::move(unit)), out_(out), enabled_(enabled),
      start_(Clock::now()), last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(int64_t done) {
    done_ = done;
    if (!enabled_ || finished_) {
        return;
    }
    const Clock::time_point now = Clock::now();
    if (now - last_draw_ >= min_redraw) {
        last_draw_ = now;
        draw();
    }
}

void Progress::finish() {
    if (finished_) {
        return;
    }
    finished_ = true;
    if (enabled_) {
        draw();
        std::fputc('\n', out_);
        std::fflush(out_);
    }
}

void Progress::draw() {
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string line = format_progress(label_, done_, total_, unit_, elapsed_s);
    const std::size_t width = line.size();
    if (width < last_width_) { // blank what a longer previous line left behind
        line.append(last_width_ - width, ' ');
    }
    last_width_ = width;
    std::fprintf(out_, "\r%s", line.c_str());
    std::fflush(out_);
}

} // namespace geotraj::client
