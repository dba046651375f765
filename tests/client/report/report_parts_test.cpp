// The pieces of `geotraj report`: HTML escaping, nice axis ticks, the SVG plot writer and the
// M4 thinning of long series (the thinned curve keeps each group's first, lowest, highest and
// last sample, so its envelope is the envelope of all samples).
#include "client/formats/html_escape.hpp"
#include "client/report/series_thinning.hpp"
#include "client/report/svg_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using geotraj::client::format_tick;
using geotraj::client::html_escape;
using geotraj::client::nice_ticks;
using geotraj::client::PlotPoint;
using geotraj::client::SeriesThinner;
using geotraj::client::SvgPlot;

int count(const std::string &text, const std::string &what) {
    int n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) {
        ++n;
    }
    return n;
}

TEST(HtmlEscape, ReplacesEveryMarkupCharacter) {
    EXPECT_EQ(html_escape("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
    EXPECT_EQ(html_escape("Flug Nr. 7 – Süd"), "Flug Nr. 7 – Süd");
    EXPECT_EQ(html_escape(""), "");
}

TEST(NiceTicks, StepsOfOneTwoOrFive) {
    const auto expect_ticks = [](const std::vector<double> &got, const std::vector<double> &want) {
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_NEAR(got[i], want[i], 1e-12) << i;
        }
    };
    expect_ticks(nice_ticks(0.0, 10.0, 6), {0, 2, 4, 6, 8, 10});
    expect_ticks(nice_ticks(-0.3, 0.72, 5), {-0.2, 0.0, 0.2, 0.4, 0.6});
    EXPECT_FALSE(std::signbit(nice_ticks(-0.3, 0.72, 5)[1])); // 0, not -0
    const std::vector<double> t = nice_ticks(0.0, 3600.0, 8);
    ASSERT_EQ(t.size(), 8u);
    EXPECT_DOUBLE_EQ(t[1], 500.0);
    EXPECT_DOUBLE_EQ(t.back(), 3500.0);
    // ticks stay inside the range
    for (const double v : nice_ticks(-177.3, 181.9, 7)) {
        EXPECT_GE(v, -177.3);
        EXPECT_LE(v, 181.9);
    }
    EXPECT_TRUE(nice_ticks(1.0, 0.0).empty());
    EXPECT_EQ(nice_ticks(2.5, 2.5), (std::vector<double>{2.5}));
}

TEST(NiceTicks, LabelsHaveTheDecimalsOfTheStep) {
    EXPECT_EQ(format_tick(500.0, 500.0), "500");
    EXPECT_EQ(format_tick(0.4, 0.2), "0.4");
    EXPECT_EQ(format_tick(0.015, 0.005), "0.015");
    EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");
    EXPECT_EQ(format_tick(-20.0, 10.0), "-20");
}

TEST(SvgPlot, AxesLabelsLinesAndEscapedTexts) {
    SvgPlot plot("p1", "A <title>", "time (s)", "height & more (m)", 600, 300);
    plot.add_line("h<1>", "#123456", {{0.0, 100.0}, {10.0, 110.0}, {20.0, 105.0}});
    plot.add_markers("bad", "#ff0000", {{5.0, 1000.0}}, "bad");
    plot.add_vertical_marks("event", "#00ff00", {7.0, 8.0}, "ev");
    const std::string svg = plot.render();
    EXPECT_EQ(svg.rfind("<svg id=\"p1\"", 0), 0u);
    EXPECT_EQ(count(svg, "<svg"), 1);
    EXPECT_EQ(count(svg, "</svg>"), 1);
    EXPECT_NE(svg.find("<title>A &lt;title&gt;</title>"), std::string::npos);
    EXPECT_NE(svg.find(">time (s)</text>"), std::string::npos);
    EXPECT_NE(svg.find(">height &amp; more (m)</text>"), std::string::npos);
    EXPECT_NE(svg.find(">h&lt;1&gt;</text>"), std::string::npos);
    EXPECT_EQ(svg.find("<title>A <"), std::string::npos);
    EXPECT_EQ(count(svg, "<polyline"), 1);
    EXPECT_EQ(count(svg, "class=\"bad\""), 1);
    EXPECT_EQ(count(svg, "class=\"ev\""), 2);
    // y ticks of the line's range (100..110 padded), the marker above is clamped, not widening it
    EXPECT_NE(svg.find(">110</text>"), std::string::npos);
    EXPECT_EQ(svg.find(">1000</text>"), std::string::npos);
    EXPECT_EQ(svg.find("http"), std::string::npos);
    EXPECT_EQ(svg.find("<script"), std::string::npos);
}

// Points are mapped to pixels: x 0..20 padded by 4 % onto 84..584 px.
TEST(SvgPlot, LineBreaksAtNaNAndDropsSubPixelSteps) {
    SvgPlot plot("p2", "t", "x", "y", 600, 300);
    std::vector<PlotPoint> pts;
    for (int i = 0; i <= 1000; ++i) {
        pts.push_back({i * 0.01, 1.0}); // 10 points per pixel, flat
    }
    pts.push_back({10.0, std::nan("")});
    pts.push_back({11.0, 2.0});
    pts.push_back({20.0, 3.0});
    plot.add_line("", "#000000", pts);
    const std::string svg = plot.render();
    ASSERT_EQ(count(svg, "<polyline"), 2);
    const std::size_t a = svg.find("points=\"");
    const std::size_t b = svg.find('"', a + 8);
    const std::string first = svg.substr(a + 8, b - a - 8);
    const int points = count(first, ",");
    EXPECT_GE(points, 2);
    EXPECT_LE(points, 2 * 240); // at most two per pixel over ~240 pixels, not 1001
}

TEST(SvgPlot, EqualAxesGiveTheSameMetresPerPixel) {
    SvgPlot plot("map", "t", "east (m)", "north (m)", 700, 500);
    plot.set_equal_axes(true);
    plot.add_line("", "#000000", {{0.0, 0.0}, {10000.0, 0.0}, {10000.0, 1000.0}, {0.0, 1000.0}});
    const std::string svg = plot.render();
    const std::size_t a = svg.find("points=\"") + 8;
    double x[4], y[4];
    ASSERT_EQ(std::sscanf(svg.c_str() + a, "%lf,%lf %lf,%lf %lf,%lf %lf,%lf", &x[0], &y[0], &x[1], &y[1], &x[2], &y[2],
                          &x[3], &y[3]),
              8);
    const double px_per_m_x = (x[1] - x[0]) / 10000.0;
    const double px_per_m_y = (y[1] - y[2]) / 1000.0;
    EXPECT_NEAR(px_per_m_x, px_per_m_y, 0.002);
}

TEST(SvgPlot, ErrorBarsOverCategories) {
    SvgPlot plot("bars", "t", "parameter", "mGal", 500, 280);
    plot.set_x_categories({"accel_bias_x", "accel_bias_y"});
    plot.add_error_bars("estimate", "#000000", {12.0, -3.0}, {1.0, 0.5});
    const std::string svg = plot.render();
    EXPECT_EQ(count(svg, "class=\"error-bar\""), 2);
    EXPECT_NE(svg.find(">accel_bias_x</text>"), std::string::npos);
    EXPECT_NE(svg.find(">accel_bias_y</text>"), std::string::npos);
}

// An hour at 200 Hz with a spike and a dip: 900 groups keep at most 3600 points, among them
// the global extremes, in time order.
TEST(SeriesThinner, KeepsEnvelopeOfEveryGroup) {
    const int64_t n = 720'000;
    SeriesThinner thin(n, 900);
    std::vector<double> y(n);
    for (int64_t i = 0; i < n; ++i) {
        y[i] = std::sin(static_cast<double>(i) * 1e-4) + (i == 123'457 ? 5.0 : 0.0) + (i == 600'001 ? -7.0 : 0.0);
        thin.add(static_cast<double>(i) / 200.0, y[i]);
    }
    const std::vector<PlotPoint> pts = thin.points();
    EXPECT_LE(pts.size(), 3600u);
    EXPECT_GE(pts.size(), 1800u);
    EXPECT_TRUE(std::is_sorted(pts.begin(), pts.end(), [](auto &a, auto &b) { return a.x < b.x; }));
    const auto [lo, hi] = std::minmax_element(pts.begin(), pts.end(), [](auto &a, auto &b) { return a.y < b.y; });
    EXPECT_DOUBLE_EQ(hi->y, y[123'457]);
    EXPECT_DOUBLE_EQ(hi->x, 123'457 / 200.0);
    EXPECT_DOUBLE_EQ(lo->y, y[600'001]);
    EXPECT_DOUBLE_EQ(pts.front().x, 0.0);
    EXPECT_DOUBLE_EQ(pts.back().x, (n - 1) / 200.0);
    // every group's max is kept: the thinned curve's max over each 800-sample group equals the data's
    for (int g = 0; g < 900; g += 97) {
        const int64_t i0 = g * n / 900, i1 = (g + 1) * n / 900;
        const double data_max = *std::max_element(y.begin() + i0, y.begin() + i1);
        double kept_max = -1e300;
        for (const PlotPoint &p : pts) {
            if (p.x >= i0 / 200.0 && p.x < i1 / 200.0) {
                kept_max = std::max(kept_max, p.y);
            }
        }
        EXPECT_DOUBLE_EQ(kept_max, data_max) << "group " << g;
    }
}

TEST(SeriesThinner, ShortSeriesPassUnchangedAndNaNsAreSkipped) {
    SeriesThinner thin(5, 900);
    const double ys[5] = {1.0, std::nan(""), 3.0, 2.0, 5.0};
    for (int i = 0; i < 5; ++i) {
        thin.add(i, ys[i]);
    }
    const std::vector<PlotPoint> pts = thin.points();
    ASSERT_EQ(pts.size(), 4u);
    EXPECT_EQ(pts[0].x, 0.0);
    EXPECT_EQ(pts[1].x, 2.0);
    EXPECT_EQ(pts[3].y, 5.0);
}

} // namespace
