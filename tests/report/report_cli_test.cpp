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

}  // namespace
