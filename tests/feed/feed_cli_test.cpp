// analyze and profile through the real binary.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_cli.hpp"
#include "tpsmooth/bspline/interpolate.hpp"

namespace fs = std::filesystem;
using tpsmooth::test::run_cli;
using tpsmooth::test::scratch_dir;
using tpsmooth::test::slurp;

namespace {
const std::string data = TPSMOOTH_TEST_DATA;
std::string q(const fs::path& p) { return fmt::format("'{}'", p.string()); }

// A single straight pass of length L along x, as JSON.
fs::path line_file(const fs::path& dir, double L) {
    const fs::path p = dir / "line.json";
    std::ofstream(p) << "{\"format\":\"tpsmooth-spline\",\"version\":1,\"units\":\"mm\",\"paths\":[{\"degree\":1,"
                        "\"knots\":[0,0,1,1],\"control_points\":[[0,0],["
                     << L << ",0]]}]}";
    return p;
}
}  // namespace

TEST(FeedCli, AnalyzeJsonOnePassHasTheIssuesKeys) {
    // A 100 mm line: time 0.542883523318981 s (the closed form, line_test.cpp), feedrate avg = 100 / that.
    const fs::path dir = scratch_dir("analyze-one");
    const auto r = run_cli("analyze --json " + q(line_file(dir, 100.0)));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key : {"length", "curvature_avg", "curvature_max", "time", "feedrate_avg", "vlim_min", "vlim_min_s"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_NEAR(j["length"].get<double>(), 100.0, 1e-9);
    EXPECT_NEAR(j["time"].get<double>(), 0.542883523318981, 1e-9 * 0.543);
    EXPECT_NEAR(j["feedrate_avg"].get<double>(), 100.0 / 0.542883523318981, 1e-6);
    EXPECT_EQ(j["vlim_min"].get<double>(), 400.0);
}

TEST(FeedCli, AnalyzeJsonSeveralPassesHasPassesAndTotal) {
    const auto r = run_cli("analyze --json " + q(data + "/good/two-passes.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["passes"].size(), 2u);
    const auto& t = j["total"];
    // Totals: sums of length and time, feedrate = length / time (definitions).
    const double len = j["passes"][0]["length"].get<double>() + j["passes"][1]["length"].get<double>();
    const double time = j["passes"][0]["time"].get<double>() + j["passes"][1]["time"].get<double>();
    EXPECT_NEAR(t["length"].get<double>(), len, 1e-12);
    EXPECT_NEAR(t["time"].get<double>(), time, 1e-12);
    EXPECT_NEAR(t["feedrate_avg"].get<double>(), len / time, 1e-9);
    // Pass 1 is the segment (0,0)-(3,4): length 5 rest to rest, reaching neither A nor F:
    // vp = (L^2 J / 4)^(1/3), time 4 sqrt(vp/J) (closed form, as in line_test.cpp).
    const double vp = std::cbrt(25.0 * 20000.0 / 4.0);
    EXPECT_NEAR(j["passes"][0]["time"].get<double>(), 4.0 * std::sqrt(vp / 20000.0), 1e-9);
}

TEST(FeedCli, AnalyzeLimitsFlagsChangeTheTime) {
    // J = 1e6, L = 100 mm -> 0.354 s (A and F reached: two ramps of F/A + A/J, then cruise).
    const fs::path dir = scratch_dir("analyze-limits");
    const auto r = run_cli("analyze --json --jerk 1e6 " + q(line_file(dir, 100.0)));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NEAR(nlohmann::json::parse(r.out)["time"].get<double>(), 0.354, 1e-9);
}

// A G1 run is analysed as the cubic through its points; analyze says how far
// that is from the polyline the controller is given. Second method: the
// largest |cubic(t) - polyline(t)| over 20 001 parameters, a lower bound of
// the certified value, which a convex-hull bound exceeds by little here.
TEST(FeedCli, AnalyzeNamesHowFarTheG1CubicIsFromItsPoints) {
    const fs::path dir = scratch_dir("analyze-g1");
    const fs::path file = dir / "corner.ngc";
    std::ofstream(file) << "G21 G90 F6000\nG0 X0 Y0\nG1 X50 Y0\nG1 X100 Y15\nM2\n";
    const auto r = run_cli("analyze --json " + q(file));
    ASSERT_EQ(r.status, 0) << r.err;
    const double certified = nlohmann::json::parse(r.out)["interpolation_deviation"].get<double>();
    const std::vector<tpsmooth::Vec3> points = {{0, 0, 0}, {50, 0, 0}, {100, 15, 0}};
    const tpsmooth::BSpline cubic = tpsmooth::interpolate_cubic(points, 3), line = tpsmooth::polyline(points, 3);
    const double t0 = cubic.knots().front(), t1 = cubic.knots().back();
    double sampled = 0.0;
    for (int i = 0; i <= 20000; ++i) {
        const double t = t0 + (t1 - t0) * i / 20000.0;
        sampled = std::max(sampled, (cubic.eval(t) - line.eval(t)).norm());
    }
    EXPECT_GT(sampled, 1.0);  // the cubic bulges well away from the corner's legs
    EXPECT_GE(certified, sampled);
    EXPECT_LE(certified, 1.01 * sampled);
    const auto text = run_cli("analyze " + q(file));
    EXPECT_NE(text.out.find("G1 points analysed as the cubic through them"), std::string::npos) << text.out;
    // A spline file is analysed as it is.
    const auto spline = run_cli("analyze --json " + q(data + "/good/quarter.json"));
    EXPECT_EQ(nlohmann::json::parse(spline.out)["interpolation_deviation"].get<double>(), 0.0);
}

TEST(FeedCli, AnalyzeTextNamesTimeAndFeedrate) {
    const auto r = run_cli("analyze " + q(data + "/good/two-passes.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("pass 1: length 5.000000 mm"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("feedrate avg"), std::string::npos);
    EXPECT_NE(r.out.find("total: length"), std::string::npos);
}

TEST(FeedCli, BadLimitsExitTwoWithAMessage) {
    for (const char* flag : {"--feed 0", "--accel -4", "--jerk inf"}) {
        const auto r = run_cli(std::string("analyze ") + flag + " " + q(data + "/good/quarter.json"));
        EXPECT_EQ(r.status, 2) << flag;
        EXPECT_NE(r.err.find("positive finite number"), std::string::npos) << flag << ": " << r.err;
    }
    const auto r = run_cli("profile --dt 0 " + q(data + "/good/quarter.json"));
    EXPECT_EQ(r.status, 2);
    const auto nan = run_cli("analyze --feed abc " + q(data + "/good/quarter.json"));
    EXPECT_EQ(nan.status, 2);
    EXPECT_NE(nan.err.find("'abc' is not a number"), std::string::npos) << nan.err;
}

TEST(FeedCli, ProfileWritesTheIssuesHeaderAndEndsAtRestAtTheEnd) {
    // quarter.json: the quadratic Bezier (10,0),(10,10),(0,10); it ends at (0,10).
    const fs::path dir = scratch_dir("profile");
    const fs::path out = dir / "profile.csv";
    const auto r = run_cli("profile --dt 0.002 -o " + q(out) + " " + q(data + "/good/quarter.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    std::istringstream in(slurp(out));
    std::string line, last;
    std::getline(in, line);
    EXPECT_EQ(line, "t,s,v,a,j,x,y");
    std::getline(in, line);
    EXPECT_EQ(line.substr(0, 10), "0,0,0,0,20");  // t = s = v = a = 0, jerk +J, ...
    double prev_t = -1, prev_s = -1;
    int rows = 0;
    while (std::getline(in, line)) {
        last = line;
        double t, s;
        char c;
        std::istringstream row(line);
        row >> t >> c >> s;
        EXPECT_GT(t, prev_t);
        EXPECT_GE(s, prev_s);
        prev_t = t;
        prev_s = s;
        ++rows;
    }
    EXPECT_GT(rows, 10);
    // Last row: at rest (v, a, j = 0) at the end point (0, 10).
    EXPECT_NE(last.find(",0,0,0,0,10"), std::string::npos) << last;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);  // no temp file left
}

TEST(FeedCli, Profile3DHasZ) {
    const fs::path dir = scratch_dir("profile3d");
    const auto r = run_cli("profile --pass 2 --dt 0.01 -o " + q(dir / "p.csv") + " " + q(data + "/good/two-passes.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(slurp(dir / "p.csv").substr(0, 16), "t,s,v,a,j,x,y,z\n");
}
