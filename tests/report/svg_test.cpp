// SVG plot writer: ticks, the data-to-pixel map, decimation, and that the
// output is well-formed XML with its labels.
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "report/xml_check.hpp"
#include "tpsmooth/report/svg.hpp"

namespace tpsmooth::report {
namespace {

TEST(ReportSvg, NiceTicksAreOneTwoFiveSteps) {
    // Given [0, 10] and about 5 ticks, when ticked, then the step is 2
    // (10/5 = 2 is a nice number): 0, 2, ..., 10.
    EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
    // [0.013, 0.048], 4 ticks: raw step 0.00875 -> 0.01; multiples of 0.01 inside.
    const auto t = nice_ticks(0.013, 0.048, 4);
    ASSERT_EQ(t.size(), 3u);
    EXPECT_NEAR(t[0], 0.02, 1e-15);
    EXPECT_NEAR(t[2], 0.04, 1e-15);
    // An empty range has no ticks.
    EXPECT_TRUE(nice_ticks(1, 1).empty());
}

TEST(ReportSvg, LogTicksArePowersOfTen) {
    // Given [0.003, 20], then the decades inside: 0.01, 0.1, 1, 10.
    const auto t = log_ticks(0.003, 20);
    ASSERT_EQ(t.size(), 4u);
    EXPECT_DOUBLE_EQ(t[0], 0.01);
    EXPECT_DOUBLE_EQ(t[3], 10.0);
}

TEST(ReportSvg, FrameMapsDataToPixels) {
    // Given x in [0, 10] on 500 px from left = 60, y in [0, 4] on 200 px from top = 40:
    Frame f;
    f.x0 = 0, f.x1 = 10, f.y0 = 0, f.y1 = 4;
    f.left = 60, f.top = 40, f.width = 500, f.height = 200;
    // x = 5 is half way: 60 + 250; y = 1 is a quarter up: 40 + 200 * 3/4.
    EXPECT_DOUBLE_EQ(f.px(5), 310.0);
    EXPECT_DOUBLE_EQ(f.py(1), 190.0);
    EXPECT_DOUBLE_EQ(f.py(4), 40.0);  // max at the top
    // Log y on [1, 100]: 10 is half way (log10 = 1 of 2).
    f.ylog = true;
    f.y0 = 1, f.y1 = 100;
    EXPECT_DOUBLE_EQ(f.py(10), 140.0);
    // Non-positive values sit at the lower limit.
    EXPECT_DOUBLE_EQ(f.py(0), 240.0);
}

TEST(ReportSvg, DecimationKeepsEndsAndPeaks) {
    // Given 10001 samples of a flat line with one spike at index 5003,
    std::vector<double> x, y;
    for (int i = 0; i <= 10000; ++i) {
        x.push_back(i * 0.1);
        y.push_back(i == 5003 ? 7.0 : 0.0);
    }
    // when decimated to 200 points,
    const auto idx = decimate(x, y, 200);
    // then at most 200 are left, the first and last among them, in order, and the spike kept.
    EXPECT_LE(idx.size(), 200u);
    EXPECT_EQ(idx.front(), 0u);
    EXPECT_EQ(idx.back(), 10000u);
    for (std::size_t i = 1; i < idx.size(); ++i) EXPECT_LT(idx[i - 1], idx[i]);
    EXPECT_NE(std::find(idx.begin(), idx.end(), 5003u), idx.end());
    // A short line is kept whole.
    EXPECT_EQ(decimate({0, 1, 2}, {0, 1, 0}, 200).size(), 3u);
}

TEST(ReportSvg, LinePlotIsWellFormedWithLabelsAndMappedPoints) {
    // Given one series (0,0), (10,4) on fixed axes [0,10] x [0,4],
    LinePlot p;
    p.id = "test-plot";
    p.title = "Curvature <κ> & more";
    p.x.label = "arc length s (mm)";
    p.y.label = "curvature κ (1/mm)";
    p.x.min = 0, p.x.max = 10, p.y.min = 0, p.y.max = 4;
    p.width = 600, p.height = 300;
    Series s;
    s.name = "before";
    s.x = {0, 10};
    s.y = {0, 4};
    p.series.push_back(s);
    const std::string svg = line_plot_svg(p);
    // then it is well-formed, escaped, labelled,
    EXPECT_EQ(test::xml_problem(svg), "");
    EXPECT_NE(svg.find("id=\"test-plot\""), std::string::npos);
    EXPECT_NE(svg.find("Curvature &lt;κ&gt; &amp; more"), std::string::npos);
    EXPECT_NE(svg.find(">arc length s (mm)</text>"), std::string::npos);
    EXPECT_NE(svg.find(">curvature κ (1/mm)</text>"), std::string::npos);
    EXPECT_NE(svg.find(">before</text>"), std::string::npos);
    // and the points are mapped by hand: plot area left 78, top 48, width
    // 600-78-18 = 504, height 300-48-48 = 204; (0,0) -> (78, 252), (10,4) -> (582, 48).
    EXPECT_NE(svg.find("points=\"78.0,252.0 582.0,48.0 \""), std::string::npos) << svg;
    // Ticks 0, 2, ..., 10 on x (8 wanted: step 2 is the nice step >= 10/8).
    EXPECT_NE(svg.find(">10</text>"), std::string::npos);
}

TEST(ReportSvg, LogPlotSkipsNothingAndStaysWellFormed) {
    LinePlot p;
    p.id = "log";
    p.y.log = true;
    Series s;
    s.x = {0, 1, 2};
    s.y = {0.0, 1e-3, 0.5};  // a zero: drawn at the lower limit
    p.series.push_back(s);
    const std::string svg = line_plot_svg(p);
    EXPECT_EQ(test::xml_problem(svg), "");
    // Limits from the data, widened to decades: 1e-3 .. 1, so ticks 0.001 .. 1.
    EXPECT_NE(svg.find(">0.001</text>"), std::string::npos);
    EXPECT_NE(svg.find(">1</text>"), std::string::npos);
    // All three points drawn.
    const std::regex pts("points=\"([^\"]*)\"");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(svg, m, pts));
    const std::string list = m[1];
    EXPECT_EQ(std::count(list.begin(), list.end(), ','), 3);
}

TEST(ReportSvg, BarChartBarsHaveHandComputedHeights) {
    // Given two groups with values 10 and -5 (one series), y limits are
    // [-5 - 0.75, 10 + 0.75] (5 % margin of the range 15).
    BarChart c;
    c.id = "bars";
    c.y_label = "improvement (%)";
    c.series = {"ours"};
    c.colors = {"#123456"};
    c.groups = {{"Case 1, R = 0.025", {10.0}}, {"Case 2, R = 0.025", {-5.0}}};
    c.width = 600, c.height = 400;
    const std::string svg = bar_chart_svg(c);
    EXPECT_EQ(test::xml_problem(svg), "");
    EXPECT_NE(svg.find(">Case 2, R = 0.025</text>"), std::string::npos);
    // Plot height 400 - 48 - 100 = 252 px over 16.5 %: the bar of 10 is 10/16.5*252 = 152.7 px.
    EXPECT_NE(svg.find("height=\"152.7\" fill=\"#123456\""), std::string::npos) << svg;
}

TEST(ReportSvg, PlanViewHasMillimetreViewBoxAndFlippedY) {
    // Given a line from (0,0) to (100,50): the bounding box 100 x 50, margin
    // 4 % of 100 = 4, so the viewBox is (-4, -54, 108, 58) with y flipped.
    PlanView v;
    v.id = "plan";
    v.title = "Plan";
    v.lines.push_back({"original", {0, 100}, {0, 50}, "#000", false, 1.5});
    const std::string svg = plan_view_svg(v);
    EXPECT_EQ(test::xml_problem(svg), "");
    EXPECT_NE(svg.find("viewBox=\"-4 -54 108 58\""), std::string::npos) << svg;
    EXPECT_NE(svg.find("points=\"0.0000,0.0000 100.0000,-50.0000 \""), std::string::npos);
    EXPECT_NE(svg.find("vector-effect=\"non-scaling-stroke\""), std::string::npos);
    EXPECT_NE(svg.find("class=\"scale-bar\""), std::string::npos);
}

}  // namespace
}  // namespace tpsmooth::report
