// A small writer of 2-D plots as inline SVG: axes with nice ticks and labels, polylines,
// point markers, vertical marks, error bars over named categories, a legend. No scripts, no
// external references: the result is plain markup for an HTML page (the HTML parser puts an
// <svg> element into the SVG namespace without an xmlns attribute).
#pragma once

#include <string>
#include <vector>

namespace geotraj::client {

struct PlotPoint {
    double x = 0.0;
    double y = 0.0; // NaN: a break in a line (nothing is drawn to or from it)
};

// Tick positions in [lo, hi]: multiples of 1, 2 or 5 x 10^k, about `target` of them
// (Heckbert, "Nice numbers for graph labels", Graphics Gems, 1990). Empty when lo > hi.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// A tick label with as many decimals as the tick step needs ("-0" printed as "0").
std::string format_tick(double value, double step);

// Where to put a line's points on the page: a polyline's points closer than half a pixel to
// the previously drawn one are dropped, so dense data cost no more than the pixels they cover.
class SvgPlot {
public:
    // `id` becomes the id attribute of the <svg>; all texts are escaped here.
    SvgPlot(std::string id, std::string title, std::string x_label, std::string y_label, int width_px = 900,
            int height_px = 300);

    // The same metres per pixel on both axes (a map); the ranges are widened to fit.
    void set_equal_axes(bool equal) { equal_axes_ = equal; }
    // A fixed y range instead of the data's.
    void set_y_range(double lo, double hi);
    // y ticks at the multiples of `step` instead of nice_ticks.
    void set_y_tick_step(double step) { y_tick_step_ = step; }
    // Category names at x = 0, 1, 2, ...: the x axis is labelled with them instead of numbers.
    void set_x_categories(std::vector<std::string> names) { categories_ = std::move(names); }

    void add_line(std::string label, std::string color, std::vector<PlotPoint> points);
    // Small crosses; points outside the y range are drawn on its edge.
    void add_markers(std::string label, std::string color, std::vector<PlotPoint> points,
                     std::string css_class = "marker");
    // A vertical line across the plot area at each x (events such as rejected epochs); does
    // not widen the y range.
    void add_vertical_marks(std::string label, std::string color, std::vector<double> xs,
                            std::string css_class = "mark");
    // A dot with an error bar value +- std at each category index.
    void add_error_bars(std::string label, std::string color, std::vector<double> values, std::vector<double> stds);

    // The <svg> element.
    std::string render() const;

private:
    enum class Kind { Line, Markers, VerticalMarks, ErrorBars };
    struct Series {
        Kind kind = Kind::Line;
        std::string label;
        std::string color;
        std::string css_class;
        std::vector<PlotPoint> points; // ErrorBars: x = category index, y = value
        std::vector<double> extents;   // ErrorBars: std; VerticalMarks: the x positions
    };

    std::string id_, title_, x_label_, y_label_;
    int width_px_, height_px_;
    bool equal_axes_ = false;
    bool fixed_y_ = false;
    double y_lo_ = 0.0, y_hi_ = 0.0;
    double y_tick_step_ = 0.0;
    std::vector<std::string> categories_;
    std::vector<Series> series_;
};

} // namespace geotraj::client
