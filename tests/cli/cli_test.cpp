// The command line contract: info, eval, convert, exit statuses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <fmt/core.h>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using tpsmooth::test::run_cli;
using tpsmooth::test::scratch_dir;

namespace {
const std::string data = TPSMOOTH_TEST_DATA;
std::string q(const fs::path& p) { return fmt::format("'{}'", p.string()); }
}  // namespace

TEST(Cli, InfoJsonHasTheIssuesKeysPerPass) {
    const auto r = run_cli("info --json " + q(data + "/good/two-passes.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["passes"].size(), 2u);
    for (const char* key : {"degree", "control_points", "length", "curvature_avg", "curvature_max"})
        EXPECT_TRUE(j["passes"][0].contains(key)) << key;
    // Pass 1 is the segment (0,0)-(3,4): length 5, curvature 0 (hand values).
    EXPECT_NEAR(j["passes"][0]["length"].get<double>(), 5.0, 1e-12);
    EXPECT_EQ(j["passes"][0]["curvature_max"].get<double>(), 0.0);
    EXPECT_EQ(j["passes"][1]["control_points"].get<int>(), 4);
}

TEST(Cli, InfoTextNamesEveryPass) {
    const auto r = run_cli("info " + q(data + "/good/two-passes.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("2 passes"), std::string::npos);
    EXPECT_NE(r.out.find("pass 2: degree 3, 3-D, 4 control points"), std::string::npos) << r.out;
    // One Bezier span is "1 span", not "1 spans".
    const auto one = run_cli("info " + q(data + "/good/quarter.json"));
    EXPECT_NE(one.out.find("3 control points, 1 span, length"), std::string::npos) << one.out;
}

TEST(Cli, EvalSamplesIncludeBothEndsWithTheIssuesHeader) {
    // Quadratic Bezier (10,0),(10,10),(0,10): at t = 0.5 the point is
    // (10/4 + 10/2 + 0, 0 + 10/2 + 10/4) = (7.5, 7.5) (Bernstein weights 1/4, 1/2, 1/4).
    const auto r = run_cli("eval --samples 3 " + q(data + "/good/quarter.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    std::istringstream in(r.out);
    std::string header, l0, l1, l2, extra;
    std::getline(in, header);
    std::getline(in, l0);
    std::getline(in, l1);
    std::getline(in, l2);
    EXPECT_EQ(header, "t,x,y,dx,dy,ddx,ddy,curvature");
    EXPECT_EQ(l0.substr(0, 7), "0,10,0,");
    EXPECT_EQ(l1.substr(0, 12), "0.5,7.5,7.5,");
    EXPECT_EQ(l2.substr(0, 7), "1,0,10,");
    EXPECT_FALSE(std::getline(in, extra));
}

TEST(Cli, EvalAtListAndPassSelection3D) {
    const auto r = run_cli("eval --at 0,0.5 --pass 2 " + q(data + "/good/two-passes.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "t,x,y,z,dx,dy,dz,ddx,ddy,ddz,curvature");
}

TEST(Cli, EvalRejectsABadPassOrParameter) {
    auto r = run_cli("eval --samples 3 --pass 5 " + q(data + "/good/two-passes.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--pass 5, expected a pass from 1 to 2"), std::string::npos) << r.err;
    r = run_cli("eval --at 2 " + q(data + "/good/quarter.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("expected parameters in [0, 1]"), std::string::npos) << r.err;
    r = run_cli("eval " + q(data + "/good/quarter.json"));
    EXPECT_EQ(r.status, 2) << r.err;
}

TEST(Cli, ConvertCsvToJsonAndBackKeepsThePoints) {
    const fs::path dir = scratch_dir("convert");
    ASSERT_EQ(run_cli("convert " + q(data + "/good/points.csv") + " " + q(dir / "a.json")).status, 0);
    ASSERT_EQ(run_cli("convert " + q(dir / "a.json") + " " + q(dir / "b.csv")).status, 0);
    std::ifstream in(dir / "b.csv");
    std::string header, first, second;
    std::getline(in, header);
    std::getline(in, first);
    std::getline(in, second);
    EXPECT_EQ(header, "x,y");
    EXPECT_EQ(first, "0,0");
    EXPECT_EQ(second.substr(0, 3), "10,");
    // No temporary files left next to the outputs.
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 2u);
}

TEST(Cli, ConvertNeverOverwritesItsInputWithoutInPlace) {
    const fs::path dir = scratch_dir("in-place");
    fs::copy_file(data + "/good/quarter.json", dir / "a.json");
    const std::string before = tpsmooth::test::slurp(dir / "a.json");
    const auto r = run_cli("convert " + q(dir / "a.json") + " " + q(dir / "a.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--in-place"), std::string::npos) << r.err;
    EXPECT_EQ(tpsmooth::test::slurp(dir / "a.json"), before);
    EXPECT_EQ(run_cli("convert --in-place " + q(dir / "a.json") + " " + q(dir / "a.json")).status, 0);
}

TEST(Cli, UsageMistakesExitTwoWithOneLineAndAHint) {
    // (No arguments at all is the help: CliUsage.NoArgumentsShowsTheHelpAndTheHelpSpeaksPlainly.)
    for (const std::string args : {"frobnicate", "info", "info --bogus x.json", "info --precision abc x.json",
                                   "convert onlyone.json"}) {
        const auto r = run_cli(args);
        EXPECT_EQ(r.status, 2) << args;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
        EXPECT_NE(r.err.find("--help"), std::string::npos) << args << ": " << r.err;
    }
    EXPECT_EQ(run_cli("--help").status, 0);
    EXPECT_EQ(run_cli("info --help").status, 0);
}

TEST(Cli, UnknownExtensionAndMissingFileAreBadInput) {
    auto r = run_cli("info nothing.xyz");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("cannot tell the format"), std::string::npos) << r.err;
    r = run_cli("info /nonexistent/file.json");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("/nonexistent/file.json: error: cannot open"), std::string::npos) << r.err;
}

TEST(Cli, ProfileOfTooManySamplesIsBadInputWithoutOutput) {
    // --dt 1e-300 passes the option's check (positive, finite) but would
    // give ~1e300 samples: exit 2 naming the period, and no profile file.
    const fs::path dir = scratch_dir("profile_dt");
    const auto r = run_cli("profile " + q(data + "/good/quarter.json") + " -o " + q(dir / "p.csv") + " --dt 1e-300");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("sampling period 1e-300 s"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "p.csv"));
    EXPECT_EQ(run_cli("profile " + q(data + "/good/quarter.json") + " -o " + q(dir / "p.csv") + " --dt 0.001").status, 0);
    EXPECT_TRUE(fs::exists(dir / "p.csv"));
}

TEST(Cli, SmoothCurvatureRoundStepsSelectsInexactRounds) {
    // The noisy line at R = 0.25 with the 40-round curvature stage: centred
    // rounds (the default) take 344 Newton steps, 4 steps per round 184;
    // both are certified within R and save the issue's 99 % of curvature.
    const auto dir = scratch_dir("cli_round_steps");
    const std::string in = q(fs::path(TPSMOOTH_SOURCE_DIR) / "examples/cases/case5-line.json");
    auto smooth = [&](const std::string& extra) {
        const auto r = run_cli("smooth " + in + " -o " + q(dir / "out.json") +
                               " --method optimal -R 0.25 --curvature-rounds 40 --json" + extra);
        EXPECT_EQ(r.status, 0) << r.err;
        return nlohmann::json::parse(r.out);
    };
    const auto centred = smooth("");
    const auto inexact = smooth(" --curvature-round-steps 4");
    EXPECT_LT(3 * inexact["iterations"].get<int>(), 2 * centred["iterations"].get<int>());
    for (const auto& j : {centred, inexact}) {
        EXPECT_LE(j["deviation_certified"].get<double>(), 0.25);
        EXPECT_LT(j["after"]["curvature_avg"].get<double>(), 0.01 * j["before"]["curvature_avg"].get<double>());
    }
    EXPECT_EQ(run_cli("smooth " + in + " -o " + q(dir / "bad.json") + " --method optimal -R 0.25 --curvature-round-steps -1").status, 2);
    EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

TEST(Cli, SmoothOfOnePathRunsTheCurvatureStageAsBenchDoes) {
    // A spline file with --method optimal runs the 40 curvature rounds by
    // default, as the help and bench say (it once ran the energy
    // stage alone: case 4 at R = 0.125 ended 17 % above its input's average
    // curvature, 0.4316 /mm, where its bench row has 0.2785); a G-code
    // program keeps the energy stage alone.
    const auto dir = scratch_dir("cli_default_rounds");
    auto smooth = [&](const fs::path& in, const std::string& out, const std::string& extra) {
        const auto r = run_cli("smooth " + q(in) + " -o " + q(dir / out) + " --method optimal -R 0.125 --json" + extra);
        EXPECT_EQ(r.status, 0) << r.err;
        return nlohmann::json::parse(r.out);
    };
    const fs::path spline = fs::path(TPSMOOTH_SOURCE_DIR) / "examples/cases/case4-snow-tire.json";
    const auto by_default = smooth(spline, "d.json", "");
    const auto forty = smooth(spline, "f.json", " --curvature-rounds 40");
    const auto energy = smooth(spline, "e.json", " --curvature-rounds 0");
    EXPECT_EQ(by_default["iterations"], forty["iterations"]);
    EXPECT_EQ(by_default["after"]["curvature_avg"], forty["after"]["curvature_avg"]);
    EXPECT_GT(by_default["iterations"].get<int>(), energy["iterations"].get<int>());
    EXPECT_LT(by_default["after"]["curvature_avg"].get<double>(), 0.8 * by_default["before"]["curvature_avg"].get<double>());
    EXPECT_GT(energy["after"]["curvature_avg"].get<double>(), energy["before"]["curvature_avg"].get<double>());

    const fs::path program = fs::path(TPSMOOTH_SOURCE_DIR) / "examples/programs/04_noisy_contour_2d.ngc";
    const auto program_default = smooth(program, "d.ngc", "");
    const auto program_energy = smooth(program, "e.ngc", " --curvature-rounds 0");
    EXPECT_EQ(program_default["iterations"], program_energy["iterations"]);
    EXPECT_EQ(program_default["after"]["time"], program_energy["after"]["time"]);
}
