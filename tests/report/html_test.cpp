// The HTML report and the standalone SVG files: well-formed, self-contained,
// the expected plots, hand-checked figures, the pass list order, atomic writes.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <unistd.h>

#include <fmt/core.h>
#include <gtest/gtest.h>

#include "report/xml_check.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/report/html.hpp"

namespace tpsmooth::report {
namespace {

namespace fs = std::filesystem;

// A wave y = 5 sin(x / 10) over x in [0, 100], through 41 points.
BSpline wave() {
    std::vector<Vec3> p;
    for (int i = 0; i <= 40; ++i) p.emplace_back(2.5 * i, 5.0 * std::sin(0.25 * i), 0.0);
    return interpolate_cubic(p);
}

// The same spline with every control point but the ends moved up by d: away
// from the end spans the basis sums to 1, so |Q - P| = d exactly there.
BSpline lifted(const BSpline& s, double d) {
    auto q = s.control_points();
    for (std::size_t i = 1; i + 1 < q.size(); ++i) q[i].y() += d;
    return s.with_control_points(q);
}

PassData smoothed_pass(std::string name, const BSpline& p, const BSpline& q) {
    return PassData{.name = std::move(name),
                    .original = p,
                    .smoothed = q,
                    .tolerance = 0.01,
                    .deviation_certified = 0.005,
                    .deviation_sampled = 0.005,
                    .cpu_seconds = 0.25,
                    .iterations = 3,
                    .note = ""};
}

std::string without_svg_namespace(std::string s) {
    const std::string ns = "http://www.w3.org/2000/svg";
    for (std::size_t p; (p = s.find(ns)) != std::string::npos;) s.erase(p, ns.size());
    return s;
}

std::string read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

TEST(ReportHtml, SmoothReportHasEveryPlotAndIsSelfContained) {
    // Given one pass lifted by 0.005 mm inside R = 0.01 mm,
    ReportData data;
    data.command = "smooth";
    data.title = "wave.json";
    data.method = "paper";
    const BSpline p = wave();
    data.passes.push_back(smoothed_pass("pass 1", p, lifted(p, 0.005)));
    // when the page is made,
    const std::string page = html(data);
    // then it is well-formed and has the plan view, curvature (linear and
    // log), feedrate, S-curve and deviation plots of pass 1,
    EXPECT_EQ(test::xml_problem(page, true), "");
    for (const char* id : {"plan-1", "kappa-1", "kappa-1-log", "feed-1", "scurve-1", "deviation-1"})
        EXPECT_NE(page.find(fmt::format("id=\"{}\"", id)), std::string::npos) << id;
    // with the band (both offset curves) and the legend entries,
    EXPECT_NE(page.find(">band ±R = 0.01 mm</text>"), std::string::npos);
    EXPECT_NE(page.find(">tolerance R = 0.01 mm</text>"), std::string::npos);
    EXPECT_NE(page.find(">certified bound 0.005 mm</text>"), std::string::npos);
    // and the report's own largest deviation is the lift (see lifted()).
    EXPECT_NE(page.find("(report samples 0.005)"), std::string::npos);
    // Nothing is fetched: no URL but the SVG namespace, no src or href.
    const std::string rest = without_svg_namespace(page);
    EXPECT_EQ(rest.find("http"), std::string::npos);
    EXPECT_EQ(rest.find(" src="), std::string::npos);
    EXPECT_EQ(rest.find(" href="), std::string::npos);
    // One pass: no pass list.
    EXPECT_EQ(page.find("id=\"pass-list\""), std::string::npos);
}

TEST(ReportHtml, PassListIsWorstFirstByTimeSaved) {
    // Given pass 1 unchanged (no time saved) and pass 2 whose wave became a
    // straight line (time saved: the wave's curvature slows the feed),
    ReportData data;
    data.command = "smooth";
    const BSpline p = wave();
    data.passes.push_back(smoothed_pass("first", p, p));
    data.passes.push_back(smoothed_pass("second", p, BSpline::line(p.front(), p.back())));
    const std::string page = html(data);
    EXPECT_EQ(test::xml_problem(page, true), "");
    // then the list shows pass 2 first, and both passes have sections.
    const auto first_row = page.find("<tr data-pass=");
    ASSERT_NE(first_row, std::string::npos);
    const std::string expected = "<tr data-pass=\"2\">";
    EXPECT_EQ(page.compare(first_row, expected.size(), expected), 0) << page.substr(first_row, 40);
    EXPECT_NE(page.find("id=\"pass-1\""), std::string::npos);
    EXPECT_NE(page.find("id=\"pass-2\""), std::string::npos);
}

TEST(ReportHtml, AnalyzeReportHasNoDeviationPlot) {
    ReportData data;
    data.command = "analyze";
    data.passes.push_back(PassData{.name = "pass 1",
                                   .original = wave(),
                                   .smoothed = std::nullopt,
                                   .tolerance = 0,
                                   .deviation_certified = 0,
                                   .deviation_sampled = 0,
                                   .cpu_seconds = 0,
                                   .iterations = 0,
                                   .note = ""});
    const std::string page = html(data);
    EXPECT_EQ(test::xml_problem(page, true), "");
    EXPECT_NE(page.find("id=\"plan-1\""), std::string::npos);
    EXPECT_NE(page.find("id=\"feed-1\""), std::string::npos);
    EXPECT_EQ(page.find("id=\"deviation-1\""), std::string::npos);
}

TEST(ReportHtml, BenchReportHasTablesAndBarCharts) {
    // Given two cases at one tolerance, each with an Original row and two methods,
    ReportData data;
    data.command = "bench";
    for (const char* c : {"Test Case 1: Simple", "Test Case 2: Medium"}) {
        BenchRow o{c, "paper", 0.0, 0.03, 0, 150, 0, 1.8, 0, 0, 0, 0.03, std::nullopt, 150, std::nullopt};
        data.bench.push_back(o);
        BenchRow a{c, "paper", 0.025, 0.029, 3.3, 152, 1.3, 1.77, 1.6, 0.025, 0.01, 0.0295, 1.7, 151, 0.7};
        data.bench.push_back(a);
        BenchRow b = a;
        b.method = "optimal";
        b.curvature_pct = 12.5;
        data.bench.push_back(b);
    }
    const std::string page = html(data);
    EXPECT_EQ(test::xml_problem(page, true), "");
    for (const char* id : {"table-1", "table-2", "bench-curvature", "bench-feedrate"})
        EXPECT_NE(page.find(fmt::format("id=\"{}\"", id)), std::string::npos) << id;
    // Two groups x (published, paper, optimal) = 6 bars a chart, 12 in all.
    std::size_t bars = 0;
    for (std::size_t p = 0; (p = page.find("class=\"bar\"", p)) != std::string::npos; ++p) ++bars;
    EXPECT_EQ(bars, 12u);
    EXPECT_NE(page.find(">Case 2, R = 0.025</text>"), std::string::npos);
    EXPECT_NE(page.find("<title>optimal method, tpsmooth: 12.50</title>"), std::string::npos);
}

TEST(ReportHtml, WritesAtomicallyAndSvgFiles) {
    const fs::path dir = fs::temp_directory_path() / fmt::format("tpsmooth_report_test_{}", ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    ReportData data;
    data.command = "smooth";
    const BSpline p = wave();
    data.passes.push_back(smoothed_pass("pass 1", p, lifted(p, 0.005)));
    // Given an existing file, when the report is written over it, then it
    // holds exactly the page and no temporary file is left.
    const std::string path = (dir / "r.html").string();
    std::ofstream(path) << "old";
    write_html(path, data);
    EXPECT_EQ(read(path), html(data));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    // A folder that does not exist is an IoError and leaves nothing.
    EXPECT_THROW(write_html((dir / "no" / "r.html").string(), data), IoError);
    // SVG files: one per plot, each a well-formed XML document.
    const auto files = write_svgs((dir / "svg").string(), data);
    EXPECT_EQ(files.size(), 6u);
    for (const std::string& f : files) {
        const std::string svg = read(f);
        EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << f;
        EXPECT_EQ(test::xml_problem(svg), "") << f;
    }
    EXPECT_TRUE(fs::exists(dir / "svg" / "deviation-1.svg"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace tpsmooth::report

namespace tpsmooth::report {
namespace {

// A pass whose row says it saves `saved` seconds (hand-set figures: the
// collector ranks by what the caller measured, not by its own plans).
void add_ranked(PassCollector& c, std::size_t number, double saved) {
    const BSpline p = BSpline::line(Vec3(0, 0, 0), Vec3(10, 0, 0));
    c.add(smoothed_pass(fmt::format("pass {}", number), p, p),
          PassRow{number, fmt::format("pass {}", number), 10.0, 1.0 + saved, 1.0, 0.1, 0.05});
}

TEST(ReportHtml, CollectorPlotsTheMostTimeSavedAndListsEveryPass) {
    // Given 12 passes saving 0.0, 0.1, ..., 1.1 s in a scrambled order and
    // room for 4 plots,
    ReportData data;
    data.command = "smooth";
    PassCollector c(data, 4);
    const std::size_t order[] = {3, 11, 0, 7, 9, 1, 10, 5, 2, 8, 4, 6};  // saving of pass k+1 is order[k] / 10
    for (std::size_t k = 0; k < 12; ++k) add_ranked(c, k + 1, 0.1 * static_cast<double>(order[k]));
    // then the plotted passes are those saving 1.1, 1.0, 0.9 and 0.8 s
    // (passes 2, 7, 5 and 10), in program order, and the other 8 are rows;
    ASSERT_EQ(data.passes.size(), 4u);
    std::vector<std::size_t> plotted;
    for (const PassData& p : data.passes) plotted.push_back(p.number);
    EXPECT_EQ(plotted, (std::vector<std::size_t>{2, 5, 7, 10}));
    EXPECT_EQ(data.unplotted.size(), 8u);
    // the page lists all 12 (4 clickable: those with plots) and has 4
    // sections; a listed-only row shows the caller's figures (pass 1: 1.3 s
    // before, 1.0 s after, 0.3 s saved, curvature 0.1 -> 0.05 /mm).
    const std::string page = html(data);
    EXPECT_EQ(test::xml_problem(page, true), "");
    std::size_t rows = 0, clickable = 0, sections = 0;
    for (std::size_t at = 0; (at = page.find("<tr><td>pass ", at)) != std::string::npos; ++at) ++rows;
    for (std::size_t at = 0; (at = page.find("<tr data-pass=", at)) != std::string::npos; ++at) ++clickable;
    for (std::size_t at = 0; (at = page.find("<section class=\"pass\"", at)) != std::string::npos; ++at) ++sections;
    EXPECT_EQ(rows + clickable, 12u);
    EXPECT_EQ(clickable, 4u);
    EXPECT_EQ(sections, 4u);
    EXPECT_NE(page.find("id=\"pass-7\""), std::string::npos);
    EXPECT_EQ(page.find("id=\"pass-1\""), std::string::npos);
    EXPECT_NE(page.find("<tr><td>pass 1</td><td>10.000</td><td>1.3000</td><td>1.0000</td><td>0.3000</td><td>-50.00 %</td>"),
              std::string::npos)
        << page;
    EXPECT_NE(page.find("Plotted: the 4 passes with the most time saved; the other 8 are listed only."),
              std::string::npos);
}

// Given a pass with the figures its command measured (its planner's time),
// then the summary table shows those, not the report's own S-curve plan.
TEST(ReportHtml, SummaryShowsTheMeasuredFigures) {
    ReportData data;
    data.command = "smooth";
    PassData pass = smoothed_pass("pass 1", wave(), lifted(wave(), 0.004));
    pass.before = tpsmooth::analysis::PathMetrics{.length = 10.0, .curvature_avg = 0.25, .time = 12.3456, .feedrate_avg = 0.81};
    pass.after = tpsmooth::analysis::PathMetrics{.length = 10.0, .curvature_avg = 0.125, .time = 7.8912, .feedrate_avg = 1.27};
    data.passes.push_back(pass);
    const std::string page = html(data);
    EXPECT_NE(page.find("<td>12.3456</td>"), std::string::npos);
    EXPECT_NE(page.find("<td>7.8912</td>"), std::string::npos);
    EXPECT_NE(page.find("<td>-36.08 %</td>"), std::string::npos) << "the change of the measured times";
}

}  // namespace
}  // namespace tpsmooth::report
