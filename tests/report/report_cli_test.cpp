// --report and --svg on the command line: analyze a two-pass file (one 3-D
// pass: plan view as the x-y projection) and bench's charts as SVG files.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/core.h>
#include <gtest/gtest.h>

#include "report/xml_check.hpp"

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

TEST(ReportCli, AnalyzeWritesReportAndSvgFiles) {
    const fs::path dir = fs::temp_directory_path() / fmt::format("tpsmooth_report_cli_{}", ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Given tests/data/good/two-passes.json (a 2-D line and a 3-D cubic),
    const std::string cmd = fmt::format("'{}' analyze '{}/good/two-passes.json' --report '{}' --svg '{}' > '{}' 2>&1",
                                        TPSMOOTH_CLI, TPSMOOTH_TEST_DATA, (dir / "a.html").string(),
                                        (dir / "svg").string(), (dir / "out.txt").string());
    // when analyzed with --report and --svg,
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir / "out.txt");
    // then the page lists both passes and has the plots of each, no deviation plot,
    const std::string page = read(dir / "a.html");
    EXPECT_EQ(tpsmooth::report::test::xml_problem(page, true), "");
    EXPECT_NE(page.find("id=\"pass-list\""), std::string::npos);
    for (const char* id : {"plan-1", "plan-2", "kappa-2", "feed-2", "scurve-1"})
        EXPECT_NE(page.find(fmt::format("id=\"{}\"", id)), std::string::npos) << id;
    EXPECT_EQ(page.find("id=\"deviation-1\""), std::string::npos);
    // and the folder holds 5 plots a pass (plan, kappa, kappa-log, feed, scurve).
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "svg"), fs::directory_iterator()), 10);
    EXPECT_EQ(tpsmooth::report::test::xml_problem(read(dir / "svg" / "plan-2.svg")), "");
    fs::remove_all(dir);
}

// A program of more passes than a report plots: every pass is listed, the
// default 50 with the most time saved are plotted (the memory and the page
// stay the size of 50 passes however long the program).
TEST(ReportCli, SmoothOfAProgramWithManyPassesPlotsFiftyAndListsAll) {
    const fs::path dir = fs::temp_directory_path() / fmt::format("tpsmooth_report_many_{}", ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Given 60 zig-zag passes of 8 G1 moves, pass k with amplitude k/1000 mm
    // (the larger the zig-zag, the more time smoothing saves),
    std::ofstream prog(dir / "many.ngc");
    prog << "G21 G90 G17\nF600\n";
    for (int k = 1; k <= 60; ++k) {
        prog << fmt::format("G0 X0 Y{}\nG1 X0 Y{}\n", 3 * k, 3 * k);
        for (int i = 1; i <= 8; ++i) prog << fmt::format("X{} Y{:.3f}\n", i, 3 * k + (i % 2 ? 0.001 * k : 0.0));
    }
    prog << "M2\n";
    prog.close();
    // (timed by the paper's planner: at F600 LinuxCNC's would see no saving at all)
    const std::string cmd = fmt::format("'{}' smooth '{}' -o '{}' -R 0.05 --planner scurve --report '{}' > '{}' 2>&1",
                                        TPSMOOTH_CLI,
                                        (dir / "many.ngc").string(), (dir / "out.ngc").string(),
                                        (dir / "r.html").string(), (dir / "out.txt").string());
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir / "out.txt");
    // then the page lists 60 passes, 50 of them with plots;
    const std::string page = read(dir / "r.html");
    EXPECT_EQ(tpsmooth::report::test::xml_problem(page, true), "");
    std::size_t rows = 0, clickable = 0, sections = 0;
    for (std::size_t at = 0; (at = page.find("<tr><td>pass ", at)) != std::string::npos; ++at) ++rows;
    for (std::size_t at = 0; (at = page.find("<tr data-pass=", at)) != std::string::npos; ++at) ++clickable;
    for (std::size_t at = 0; (at = page.find("<section class=\"pass\"", at)) != std::string::npos; ++at) ++sections;
    EXPECT_EQ(rows, 10u);
    EXPECT_EQ(clickable, 50u);
    EXPECT_EQ(sections, 50u);
    EXPECT_NE(page.find("Passes (60)"), std::string::npos);
    EXPECT_NE(page.find("the other 10 are listed only"), std::string::npos);
    // the largest zig-zags are plotted, the smallest only listed.
    EXPECT_NE(page.find("id=\"pass-60\""), std::string::npos);
    EXPECT_EQ(page.find("id=\"pass-1\""), std::string::npos);
    fs::remove_all(dir);
}

}  // namespace
