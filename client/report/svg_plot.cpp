#include "client/report/svg_plot.hpp"

#include "client/formats/html_escape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace geotraj::client {

namespace {

constexpr int kMarginLeft = 84; // room for tick labels of 8 characters and the rotated axis label
constexpr int kMarginRight = 16;
constexpr int kMarginTop = 46;
constexpr int kMarginBottom = 46;

// The nice number (1, 2, 5 or 10 times a power of ten) near x: rounded, or the next one up
// (Heckbert 1990).
double nice_number(double x, bool round) {
    const double exponent = std::floor(std::log10(x));
    const double fraction = x / std::pow(10.0, exponent);
    double nice = 10.0;
    if (round) {
        nice = fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0;
    } else {
        nice = fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0;
    }
    return nice * std::pow(10.0, exponent);
}

// The nice step nearest to an even division of the range into `target` parts.
double tick_step(double lo, double hi, int target) { return nice_number((hi - lo) / std::max(1, target), true); }

std::string fmt(const char *format, double a) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, a);
    return buf;
}

std::string num(double v) { return fmt("%.1f", v); }

struct Range {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    void add(double v) {
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    }
    bool empty() const { return !(lo <= hi); }
    // A little room around the data; a single value gets a range around it.
    void pad() {
        if (empty()) {
            lo = 0.0;
            hi = 1.0;
            return;
        }
        const double span = hi - lo;
        if (!(span > 1e-12 * std::max(1.0, std::abs(lo)))) {
            const double d = lo != 0.0 ? 0.1 * std::abs(lo) : 1.0;
            lo -= d;
            hi += d;
        } else {
            lo -= 0.04 * span;
            hi += 0.04 * span;
        }
    }
    void widen_to(double span) {
        const double mid = 0.5 * (lo + hi);
        lo = mid - 0.5 * span;
        hi = mid + 0.5 * span;
    }
};

// Appends one <polyline> per unbroken piece of the points, dropping points within half a
// pixel of the last one drawn (the last point of a piece is always drawn).
template <typename Map>
void append_polylines(std::string &out, const std::vector<PlotPoint> &points, const std::string &color, Map map) {
    std::vector<PlotPoint> piece;
    auto flush = [&] {
        if (piece.size() >= 2) {
            out += "<polyline fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.2\" points=\"";
            for (std::size_t i = 0; i < piece.size(); ++i) {
                if (i > 0) {
                    out += ' ';
                }
                out += num(piece[i].x);
                out += ',';
                out += num(piece[i].y);
            }
            out += "\"/>\n";
        } else if (piece.size() == 1) {
            out += "<circle cx=\"" + num(piece[0].x) + "\" cy=\"" + num(piece[0].y) + "\" r=\"1.2\" fill=\"" + color +
                   "\"/>\n";
        }
        piece.clear();
    };
    PlotPoint pending{};
    bool have_pending = false; // a point skipped as too close, drawn if it ends the piece
    for (const PlotPoint &p : points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
            if (have_pending) {
                piece.push_back(pending);
                have_pending = false;
            }
            flush();
            continue;
        }
        const PlotPoint q = map(p);
        if (!piece.empty() && std::abs(q.x - piece.back().x) < 0.5 && std::abs(q.y - piece.back().y) < 0.5) {
            pending = q;
            have_pending = true;
            continue;
        }
        piece.push_back(q);
        have_pending = false;
    }
    if (have_pending) {
        piece.push_back(pending);
    }
    flush();
}

} // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
    std::vector<double> ticks;
    if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
        return ticks;
    }
    if (hi == lo) {
        ticks.push_back(lo);
        return ticks;
    }
    const double step = tick_step(lo, hi, target);
    const double first = std::ceil(lo / step - 1e-9);
    const double last = std::floor(hi / step + 1e-9);
    for (double k = first; k <= last; k += 1.0) {
        ticks.push_back(k == 0.0 ? 0.0 : k * step);
    }
    return ticks;
}

std::string format_tick(double value, double step) {
    const int decimals = step > 0.0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 3;
    if (std::abs(value) < 0.5 * step) {
        value = 0.0; // no "-0" and no "1e-17"
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    return buf;
}

SvgPlot::SvgPlot(std::string id, std::string title, std::string x_label, std::string y_label, int width_px,
                 int height_px)
    : id_(std::move(id)), title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)),
      width_px_(width_px), height_px_(height_px) {}

void SvgPlot::set_y_range(double lo, double hi) {
    fixed_y_ = true;
    y_lo_ = lo;
    y_hi_ = hi;
}

void SvgPlot::add_line(std::string label, std::string color, std::vector<PlotPoint> points) {
    series_.push_back({Kind::Line, std::move(label), std::move(color), "", std::move(points), {}});
}

void SvgPlot::add_markers(std::string label, std::string color, std::vector<PlotPoint> points, std::string css_class) {
    series_.push_back({Kind::Markers, std::move(label), std::move(color), std::move(css_class), std::move(points), {}});
}

void SvgPlot::add_vertical_marks(std::string label, std::string color, std::vector<double> xs, std::string css_class) {
    series_.push_back(
        {Kind::VerticalMarks, std::move(label), std::move(color), std::move(css_class), {}, std::move(xs)});
}

void SvgPlot::add_error_bars(std::string label, std::string color, std::vector<double> values,
                             std::vector<double> stds) {
    Series s{Kind::ErrorBars, std::move(label), std::move(color), "error-bar", {}, std::move(stds)};
    for (std::size_t i = 0; i < values.size(); ++i) {
        s.points.push_back({static_cast<double>(i), values[i]});
    }
    s.extents.resize(values.size(), 0.0);
    series_.push_back(std::move(s));
}

std::string SvgPlot::render() const {
    const double x0 = kMarginLeft;
    const double x1 = width_px_ - kMarginRight;
    const double y0 = kMarginTop;
    const double y1 = height_px_ - kMarginBottom;
    const double pw = x1 - x0;
    const double ph = y1 - y0;

    // ---- ranges
    Range xr, yr, marker_yr;
    for (const Series &s : series_) {
        switch (s.kind) {
        case Kind::Line:
            for (const PlotPoint &p : s.points) {
                if (std::isfinite(p.y)) {
                    xr.add(p.x);
                    yr.add(p.y);
                }
            }
            break;
        case Kind::Markers:
            for (const PlotPoint &p : s.points) {
                xr.add(p.x);
                marker_yr.add(p.y);
            }
            break;
        case Kind::VerticalMarks:
            for (const double x : s.extents) {
                xr.add(x);
            }
            break;
        case Kind::ErrorBars:
            for (std::size_t i = 0; i < s.points.size(); ++i) {
                yr.add(s.points[i].y - s.extents[i]);
                yr.add(s.points[i].y + s.extents[i]);
            }
            break;
        }
    }
    if (yr.empty()) {
        yr = marker_yr; // markers alone set the range; with lines they are clamped to it
    }
    if (!categories_.empty()) {
        xr.lo = -0.5;
        xr.hi = static_cast<double>(categories_.size()) - 0.5;
        yr.add(0.0);
        yr.pad();
    } else {
        xr.pad();
        yr.pad();
    }
    if (fixed_y_) {
        yr.lo = y_lo_;
        yr.hi = y_hi_;
    }
    if (equal_axes_) {
        const double m_per_px = std::max((xr.hi - xr.lo) / pw, (yr.hi - yr.lo) / ph);
        xr.widen_to(m_per_px * pw);
        yr.widen_to(m_per_px * ph);
    }
    const auto map = [&](const PlotPoint &p) {
        return PlotPoint{x0 + (p.x - xr.lo) / (xr.hi - xr.lo) * pw, y1 - (p.y - yr.lo) / (yr.hi - yr.lo) * ph};
    };
    const auto clamp_y = [&](double y) { return std::clamp(y, yr.lo, yr.hi); };

    // ---- frame, grid, ticks, labels
    std::string out;
    out.reserve(4096);
    out += "<svg id=\"" + html_escape(id_) + "\" class=\"plot\" width=\"" + std::to_string(width_px_) + "\" height=\"" +
           std::to_string(height_px_) + "\" viewBox=\"0 0 " + std::to_string(width_px_) + " " +
           std::to_string(height_px_) + "\" role=\"img\" font-family=\"sans-serif\" font-size=\"12\">\n";
    out += "<title>" + html_escape(title_) + "</title>\n";
    out += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(width_px_) + "\" height=\"" + std::to_string(height_px_) +
           "\" fill=\"white\"/>\n";
    out += "<text x=\"" + num(x0) + "\" y=\"18\" font-size=\"14\" font-weight=\"bold\">" + html_escape(title_) +
           "</text>\n";

    out += "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
    std::string labels;
    if (categories_.empty()) {
        const std::vector<double> xt = nice_ticks(xr.lo, xr.hi, std::max(3, static_cast<int>(pw / 90.0)));
        const double xstep = xt.size() >= 2 ? xt[1] - xt[0] : 1.0;
        for (const double t : xt) {
            const double px = map({t, 0.0}).x;
            out +=
                "<line x1=\"" + num(px) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(px) + "\" y2=\"" + num(y1) + "\"/>\n";
            labels += "<text class=\"tick\" x=\"" + num(px) + "\" y=\"" + num(y1 + 16) + "\" text-anchor=\"middle\">" +
                      format_tick(t, xstep) + "</text>\n";
        }
    } else {
        for (std::size_t i = 0; i < categories_.size(); ++i) {
            const double px = map({static_cast<double>(i), 0.0}).x;
            labels += "<text class=\"tick\" x=\"" + num(px) + "\" y=\"" + num(y1 + 16) + "\" text-anchor=\"middle\">" +
                      html_escape(categories_[i]) + "</text>\n";
        }
    }
    std::vector<double> yt;
    if (y_tick_step_ > 0.0) {
        for (double k = std::ceil(yr.lo / y_tick_step_ - 1e-9); k * y_tick_step_ <= yr.hi + 1e-9 * y_tick_step_;
             k += 1.0) {
            yt.push_back(k == 0.0 ? 0.0 : k * y_tick_step_);
        }
    } else {
        yt = nice_ticks(yr.lo, yr.hi, std::max(3, static_cast<int>(ph / 45.0)));
    }
    const double ystep = yt.size() >= 2 ? yt[1] - yt[0] : 1.0;
    for (const double t : yt) {
        const double py = map({0.0, t}).y;
        out += "<line x1=\"" + num(x0) + "\" y1=\"" + num(py) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(py) + "\"/>\n";
        labels += "<text class=\"tick\" x=\"" + num(x0 - 6) + "\" y=\"" + num(py + 4) + "\" text-anchor=\"end\">" +
                  format_tick(t, ystep) + "</text>\n";
    }
    out += "</g>\n";
    if (!categories_.empty() && yr.lo < 0.0 && yr.hi > 0.0) {
        const double py = map({0.0, 0.0}).y;
        out += "<line x1=\"" + num(x0) + "\" y1=\"" + num(py) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(py) +
               "\" stroke=\"#888888\"/>\n";
    }
    out += labels;
    out += "<text class=\"axis-label\" x=\"" + num(x0 + 0.5 * pw) + "\" y=\"" + num(height_px_ - 8.0) +
           "\" text-anchor=\"middle\">" + html_escape(x_label_) + "</text>\n";
    out += "<text class=\"axis-label\" transform=\"translate(16 " + num(y0 + 0.5 * ph) +
           ") rotate(-90)\" text-anchor=\"middle\">" + html_escape(y_label_) + "</text>\n";

    // ---- data, clipped to the plot area
    const std::string clip_id = html_escape(id_) + "-area";
    out += "<clipPath id=\"" + clip_id + "\"><rect x=\"" + num(x0) + "\" y=\"" + num(y0) + "\" width=\"" + num(pw) +
           "\" height=\"" + num(ph) + "\"/></clipPath>\n";
    out += "<g clip-path=\"url(#" + clip_id + ")\">\n";
    for (const Series &s : series_) {
        const std::string color = html_escape(s.color);
        switch (s.kind) {
        case Kind::Line:
            append_polylines(out, s.points, color, map);
            break;
        case Kind::Markers:
            for (const PlotPoint &p : s.points) {
                if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
                    continue;
                }
                const PlotPoint q = map({p.x, clamp_y(p.y)});
                out += "<path class=\"" + html_escape(s.css_class) + "\" stroke=\"" + color +
                       "\" stroke-width=\"1.5\" d=\"M" + num(q.x - 3) + " " + num(q.y - 3) + "L" + num(q.x + 3) + " " +
                       num(q.y + 3) + "M" + num(q.x - 3) + " " + num(q.y + 3) + "L" + num(q.x + 3) + " " +
                       num(q.y - 3) + "\"/>\n";
            }
            break;
        case Kind::VerticalMarks:
            for (const double x : s.extents) {
                if (!std::isfinite(x)) {
                    continue;
                }
                const double px = map({x, 0.0}).x;
                out += "<line class=\"" + html_escape(s.css_class) + "\" x1=\"" + num(px) + "\" y1=\"" + num(y0) +
                       "\" x2=\"" + num(px) + "\" y2=\"" + num(y1) + "\" stroke=\"" + color +
                       "\" stroke-width=\"1\" stroke-opacity=\"0.6\" stroke-dasharray=\"4 3\"/>\n";
            }
            break;
        case Kind::ErrorBars:
            for (std::size_t i = 0; i < s.points.size(); ++i) {
                if (!std::isfinite(s.points[i].y)) {
                    continue;
                }
                const double sd = std::isfinite(s.extents[i]) ? s.extents[i] : 0.0;
                const PlotPoint c = map(s.points[i]);
                const double top = map({0.0, s.points[i].y + sd}).y;
                const double bottom = map({0.0, s.points[i].y - sd}).y;
                out += "<g class=\"" + html_escape(s.css_class) + "\" stroke=\"" + color + "\" stroke-width=\"1.5\">";
                out += "<line x1=\"" + num(c.x) + "\" y1=\"" + num(top) + "\" x2=\"" + num(c.x) + "\" y2=\"" +
                       num(bottom) + "\"/>";
                out += "<line x1=\"" + num(c.x - 6) + "\" y1=\"" + num(top) + "\" x2=\"" + num(c.x + 6) + "\" y2=\"" +
                       num(top) + "\"/>";
                out += "<line x1=\"" + num(c.x - 6) + "\" y1=\"" + num(bottom) + "\" x2=\"" + num(c.x + 6) +
                       "\" y2=\"" + num(bottom) + "\"/>";
                out +=
                    "<circle cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"3.5\" fill=\"" + color + "\"/></g>\n";
            }
            break;
        }
    }
    out += "</g>\n";
    out += "<rect x=\"" + num(x0) + "\" y=\"" + num(y0) + "\" width=\"" + num(pw) + "\" height=\"" + num(ph) +
           "\" fill=\"none\" stroke=\"#444444\"/>\n";

    // ---- legend, one row above the plot area
    double lx = x0;
    const double ly = 34.0;
    out += "<g class=\"legend\">\n";
    for (const Series &s : series_) {
        if (s.label.empty()) {
            continue;
        }
        const std::string color = html_escape(s.color);
        if (s.kind == Kind::Markers) {
            out += "<path stroke=\"" + color + "\" stroke-width=\"1.5\" d=\"M" + num(lx + 6) + " " + num(ly - 7) + "L" +
                   num(lx + 12) + " " + num(ly - 1) + "M" + num(lx + 6) + " " + num(ly - 1) + "L" + num(lx + 12) + " " +
                   num(ly - 7) + "\"/>";
        } else {
            out += "<line x1=\"" + num(lx) + "\" y1=\"" + num(ly - 4) + "\" x2=\"" + num(lx + 18) + "\" y2=\"" +
                   num(ly - 4) + "\" stroke=\"" + color + "\" stroke-width=\"2\"" +
                   (s.kind == Kind::VerticalMarks ? " stroke-dasharray=\"4 3\"" : "") + "/>";
        }
        out += "<text x=\"" + num(lx + 22) + "\" y=\"" + num(ly) + "\">" + html_escape(s.label) + "</text>\n";
        lx += 34.0 + 6.8 * static_cast<double>(s.label.size());
    }
    out += "</g>\n</svg>\n";
    return out;
}

} // namespace geotraj::client
