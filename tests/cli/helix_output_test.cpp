// A pass in no plane written as arcs: helices (G2/G3 with Z) and lines in
// space, for LinuxCNC and for Grbl, accepted by rs274 and within R of the
// input on LinuxCNC's own geometry both ways, every arc within Grbl's
// radius check, in far fewer lines than the G1 it replaces.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <regex>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "support/preview_geometry.hpp"
#include "support/rs274.hpp"
#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using namespace tpsmooth::test;

namespace {

constexpr double R = 0.05;

// Three turns of a helical ramp of radius 10 falling 1 mm a turn, 1080 G1
// moves with a 0.01 mm ripple, at the machine's feed.
std::string helical_ramp() {
    std::string s = "G21 G90 G17 G94\nG64 P0.01\nG0 X10 Y0 Z1\nG1 Z0 F600\nF24000\n";
    for (int i = 1; i <= 1080; ++i) {
        const double a = 2.0 * std::numbers::pi * 3.0 * i / 1080.0, r = 10.0 + 0.01 * std::sin(37.0 * a);
        s += fmt::format("G1 X{:.4f} Y{:.4f} Z{:.4f}\n", r * std::cos(a), r * std::sin(a), -a / (2.0 * std::numbers::pi));
    }
    return s + "G0 Z5\nM2\n";
}

std::size_t count(const std::string& text, const std::string& pattern) {
    const std::regex re(pattern);
    return static_cast<std::size_t>(std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

}  // namespace

TEST(HelixOutput, HelicalRampIsWrittenAsHelicesWithinTheBand) {
    const fs::path dir = scratch_dir("helix-output");
    const fs::path in = dir / "ramp.ngc";
    { std::ofstream(in) << helical_ramp(); }
    const auto seg_in = feed_segments(preview_dump(in, dir));
    ASSERT_FALSE(seg_in.empty());
    const SegmentGrid grid_in(seg_in, 2 * R);
    for (const std::string controller : {"linuxcnc", "grbl"}) {
        SCOPED_TRACE(controller);
        const fs::path out = dir / ("out-" + controller + ".ngc");
        const auto r = run_cli(fmt::format("smooth '{}' -R {} -o '{}' --json --gcode-style arcs --controller {}",
                                           in.string(), R, out.string(), controller));
        ASSERT_EQ(r.status, 0) << r.err;
        const std::string text = slurp(out);
        const auto j = nlohmann::json::parse(r.out)["program_time"];
        // Helices: arcs that move Z, about 2 a turn, instead of 1080 G1.
        EXPECT_GE(count(text, R"((^|\n)G[23] X\S+ Y\S+ Z\S+ I)"), 6u);
        EXPECT_LE(j["motion_lines_after"].get<int>(), 40);
        EXPECT_EQ(j["motion_lines_before"].get<int>(), 1083);
        const Rs274Result run = run_rs274(text);
        EXPECT_EQ(run.status, 0) << run.err;
        const std::string dump = preview_dump(out, dir);
        const auto seg_out = feed_segments(dump);
        ASSERT_FALSE(seg_out.empty());
        EXPECT_LE(largest_distance(seg_out, grid_in, R / 20), R + 1e-6);
        EXPECT_LE(uncovered_beyond_rounding(seg_in, seg_out, R, R / 20), 1e-6);
        for (const double d : arc_radius_mismatches(dump)) EXPECT_LE(d, 0.005);
    }
}
