// LinuxCNC 2.9's own planner as the judge (the headless simulator of
// shared/tools/linuxcnc, 400 mm/s and 4000 mm/s^2 on every axis): a noisy
// contour programmed at the machine's feed, smoothed at R = 0.05 mm, must run
// faster on LinuxCNC than the original, within R of the programmed path as
// run, and both times within 5 % of what tpsmooth predicts; a feed-bound
// program held as programmed in one G64 P Q likewise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using tpsmooth::test::run_cli;
using tpsmooth::test::scratch_dir;
using tpsmooth::test::slurp;

namespace {

const fs::path tools = fs::path(TPSMOOTH_SOURCE_DIR) / ".." / "shared" / "tools" / "linuxcnc";

// Runs one of the simulator's scripts with Debian's python3 (LinuxCNC's
// modules live there) and returns its JSON.
nlohmann::json run_tool(const std::string& args, const fs::path& dir) {
    const fs::path out = dir / "tool.json";
    const std::string cmd = "cd '" + tools.string() + "' && timeout 300 /usr/bin/python3 " + args + " >'" +
                            out.string() + "' 2>'" + (dir / "tool.err").string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(status, 0) << cmd << "\n" << slurp(dir / "tool.err");
    return nlohmann::json::parse(slurp(out));
}

struct AsRun {
    double time;       // s, LinuxCNC's motion time
    double deviation;  // mm, largest servo-cycle distance from the original's path
};

AsRun simulate(const fs::path& program, const fs::path& original, const fs::path& dir) {
    const fs::path trace = dir / (program.stem().string() + ".tsv");
    const auto sim = run_tool("lcnc_sim_time.py '" + program.string() + "' --vel 400 --acc 4000 --trace '" +
                                  trace.string() + "'",
                              dir);
    EXPECT_TRUE(sim.value("finished", false)) << sim.dump();
    const auto dev = run_tool("lcnc_trace_deviation.py '" + original.string() + "' '" + trace.string() + "'", dir);
    return {sim.at("motion_time_s").get<double>(), dev.at("max").get<double>()};
}

double predicted(const fs::path& program) {
    const auto r = run_cli("analyze '" + program.string() + "' --json");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out).at("program").at("time").get<double>();
}

}  // namespace

TEST(LinuxcncSimulator, SmoothedContourRunsFasterWithinTheBandAndAsPredicted) {
    ASSERT_TRUE(fs::exists(tools / "lcnc_sim_time.py")) << tools;
    const fs::path dir = scratch_dir("linuxcnc-sim");
    const fs::path in = dir / "contour.ngc", out = dir / "smoothed.ngc";
    {
        // At F24000 the path, not the feed, sets the time.
        std::string text = slurp(fs::path(TPSMOOTH_SOURCE_DIR) / "examples/programs/04_noisy_contour_2d.ngc");
        const auto f = text.find("F1800");
        ASSERT_NE(f, std::string::npos);
        text.replace(f, 5, "F24000");
        ASSERT_EQ(text.find("F1800"), std::string::npos);
        std::ofstream(in) << text;
    }
    constexpr double R = 0.05;
    const auto r = run_cli("smooth '" + in.string() + "' -o '" + out.string() + "' -R 0.05 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto program_time = nlohmann::json::parse(r.out).at("program_time");

    const AsRun before = simulate(in, in, dir);
    const AsRun after = simulate(out, in, dir);
    EXPECT_LT(after.time, before.time);
    EXPECT_LE(after.deviation, R);
    // The same prediction from smooth's summary and from analyze of each file.
    EXPECT_NEAR(program_time.at("before").get<double>(), predicted(in), 1e-9);
    EXPECT_NEAR(program_time.at("after").get<double>(), predicted(out), 1e-9);
    EXPECT_NEAR(predicted(in), before.time, 0.05 * before.time);
    EXPECT_NEAR(predicted(out), after.time, 0.05 * after.time);
}

TEST(LinuxcncSimulator, ProgramHeldInOneBlendRunsFasterWithinTheBandAndAsPredicted) {
    // 03_raster_3d at F1500 is feed-bound: smoothing its passes does not make
    // it faster, its moves run as programmed in one G64 P Q within R do.
    ASSERT_TRUE(fs::exists(tools / "lcnc_sim_time.py")) << tools;
    const fs::path dir = scratch_dir("linuxcnc-sim-held");
    const fs::path in = fs::path(TPSMOOTH_SOURCE_DIR) / "examples/programs/03_raster_3d.ngc";
    const fs::path out = dir / "held.ngc";
    constexpr double R = 0.05;
    const auto r = run_cli("smooth '" + in.string() + "' -o '" + out.string() + "' -R 0.05 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto program_time = nlohmann::json::parse(r.out).at("program_time");
    EXPECT_TRUE(program_time.at("kept_whole").get<bool>());

    const AsRun before = simulate(in, in, dir);
    const AsRun after = simulate(out, in, dir);
    EXPECT_LT(after.time, before.time);
    EXPECT_LE(after.deviation, R);
    EXPECT_NEAR(predicted(in), before.time, 0.05 * before.time);
    EXPECT_NEAR(predicted(out), after.time, 0.05 * after.time);
}
