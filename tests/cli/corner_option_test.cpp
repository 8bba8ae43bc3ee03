// Corners between G1 passes, end to end: rounded by an arc where the
// controller model runs that faster, the output accepted by rs274 and
// within R of the input on LinuxCNC's own geometry; kept with
// --keep-corners. The summary counts the corners and the motion lines.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <regex>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "support/corpus.hpp"
#include "support/preview_geometry.hpp"
#include "support/rs274.hpp"
#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using namespace tpsmooth::test;

namespace {

constexpr double R = 0.05;

// A zigzag at the machine's feed: legs of 30 mm turning by 135 degrees, left
// and right in turn, one G1 each (so each leg is a pass of its own).
std::string zigzag() {
    std::string s = "G21 G90 G17\nG64 P0.01\nG0 X0 Y0 Z1\nG1 Z0 F300\nG1 X0 Y0 F24000\n";
    double x = 0, y = 0;
    for (int k = 0; k < 8; ++k) {
        const double angle = (k % 2 == 0) ? 0.0 : 135.0;
        x += 30 * std::cos(angle * std::numbers::pi / 180), y += 30 * std::sin(angle * std::numbers::pi / 180);
        s += fmt::format("X{:.4f} Y{:.4f}\n", x, y);
    }
    return s + "G0 Z5\nM2\n";
}

std::size_t count_arcs(const std::string& text) {
    const std::regex arc(R"((^|\n)G[23] X)");
    return static_cast<std::size_t>(std::distance(std::sregex_iterator(text.begin(), text.end(), arc), std::sregex_iterator()));
}

}  // namespace

TEST(CornerOption, CornersOfARealProgramAreRoundedWithinTheBand) {
    // An engraving of G1 strokes from LinuxCNC's examples, its corners left
    // to G64 P beyond R: rounded by arcs where the model runs them faster
    // than its blend within R (measured on LinuxCNC's simulator: 30.691 s
    // with its corners kept, 30.287 s rounded).
    const fs::path dir = scratch_dir("corner-option");
    const fs::path in = corpus_dir / "lcnc-systems-g5.1-engrave.ngc", out = dir / "out.ngc", kept = dir / "kept.ngc";
    const auto r = run_cli(fmt::format("smooth '{}' -R {} -o '{}' --json", in.string(), R, out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out)["program_time"];
    const auto k = run_cli(fmt::format("smooth '{}' -R {} -o '{}' --json --keep-corners", in.string(), R, kept.string()));
    ASSERT_EQ(k.status, 0) << k.err;
    const auto jk = nlohmann::json::parse(k.out)["program_time"];
    EXPECT_GE(j["corners_rounded"].get<int>(), 10);
    EXPECT_EQ(jk["corners_rounded"], 0);
    EXPECT_LT(j["after"].get<double>(), jk["after"].get<double>());
    EXPECT_EQ(count_arcs(slurp(out)), j["corners_rounded"].get<std::size_t>() + count_arcs(slurp(kept)));
    // An arc and a bare G1 at each corner.
    EXPECT_EQ(j["motion_lines_after"].get<int>(), jk["motion_lines_after"].get<int>() + 2 * j["corners_rounded"].get<int>());
    // rs274 runs it, and LinuxCNC's own geometry of it lies within R of the
    // input's, and the input's within R of it but at the corners' tips.
    const Rs274Result run = run_rs274(slurp(out));
    EXPECT_EQ(run.status, 0) << run.err;
    const auto seg_in = feed_segments(preview_dump(in, dir));
    const auto seg_out = feed_segments(preview_dump(out, dir));
    ASSERT_FALSE(seg_in.empty());
    ASSERT_FALSE(seg_out.empty());
    const SegmentGrid grid_in(seg_in, 2 * R);
    EXPECT_LE(largest_distance(seg_out, grid_in, R / 20), R + 1e-6);
    EXPECT_LE(uncovered_beyond_rounding(seg_in, seg_out, R, R / 20), 1e-6);
}

TEST(CornerOption, CornersTheControllerBlendsAsFastStay) {
    // A zigzag of 30 mm legs turning 135 degrees at 400 mm/s, and the
    // pocket's square corners at 100 mm/s: LinuxCNC's widest blend within R
    // runs as fast as the arc (the zigzag on its simulator: 1.583 s blended
    // in G64 P0.13, 1.634 s rounded within 0.045 mm): nothing is rounded.
    const fs::path dir = scratch_dir("corner-option-stay");
    const fs::path zz = dir / "zigzag.ngc";
    std::ofstream(zz) << zigzag();
    for (const std::string& file : {zz.string(), std::string(TPSMOOTH_SOURCE_DIR "/examples/programs/07_pocket_corners_2d.ngc")}) {
        SCOPED_TRACE(file);
        const auto r = run_cli(fmt::format("smooth '{}' -R {} -o '{}' --json", file, R, (dir / "out.ngc").string()));
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(nlohmann::json::parse(r.out)["program_time"]["corners_rounded"], 0);
        EXPECT_EQ(count_arcs(slurp(dir / "out.ngc")), 0u);
    }
}
