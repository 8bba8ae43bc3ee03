// LinuxCNC's interpreter as the judge of smoothed programs: rs274 (Debian
// linuxcnc-uspace) must accept tpsmooth's *smoothed* output of every bundled
// program, run exactly the moves tpsmooth wrote, in order, and every printed
// end point must lie within R of the original program's path.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include "support/programs.hpp"
#include "support/rs274.hpp"
#include "support/run_cli.hpp"
#include "io/gcode/lexer.hpp"
#include "tpsmooth/io/gcode.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;
namespace fs = std::filesystem;

namespace {

using tpsmooth::test::intended_moves;
using tpsmooth::test::Move;
using tpsmooth::test::rs274;
using Rs274Run = tpsmooth::test::Rs274Result;

Rs274Run run_rs274(const fs::path& program) { return tpsmooth::test::run_rs274(tpsmooth::test::slurp(program)); }

// The original program's path as segments: every pass as programmed (G1
// vertices exactly, arcs and G5 at 64 points per span) and every move
// rs274 printed for the original (rapids, plunges), joined in order.
std::vector<std::vector<Vec3>> original_path(const tpsmooth::io::Program& p, const Rs274Run& r) {
    std::vector<std::vector<Vec3>> out;
    for (const auto& pass : p.passes) {
        out.push_back(tpsmooth::test::programmed_points(pass));
    }
    std::vector<Vec3> moves;
    for (const Move& m : r.moves) {
        if (m.kind != "NURBS_FEED") moves.push_back(m.end);
    }
    out.push_back(std::move(moves));
    return out;
}

double distance_to(const std::vector<std::vector<Vec3>>& path, const Vec3& q) {
    double best = 1e300;
    for (const auto& poly : path) {
        if (poly.size() == 1) best = std::min(best, (poly[0] - q).norm());
        for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
            const Vec3 d = poly[i + 1] - poly[i];
            const double l2 = d.squaredNorm();
            const double t = l2 > 0 ? std::clamp((q - poly[i]).dot(d) / l2, 0.0, 1.0) : 0.0;
            best = std::min(best, (poly[i] + t * d - q).norm());
        }
    }
    return best;
}

using tpsmooth::test::bundled_programs;

}  // namespace

// Given every bundled program smoothed at R = 0.05 mm (G5 for XY passes, G1
// for 3-D ones), with --gcode-style g1 and with --gcode-style g5.2 (NURBS
// blocks), then rs274 exits 0 without
// errors, runs the moves tpsmooth wrote in their order, and every printed
// end point (4 decimals: at most 0.87e-4 mm of rounding) is within R of the
// original path.
TEST(Rs274Smooth, SmoothedBundledProgramsAreAcceptedAndStayInTheBand) {
    ASSERT_TRUE(fs::exists(rs274)) << rs274 << " is missing: install Debian's linuxcnc-uspace "
                                   << "(apt-get install --no-install-recommends linuxcnc-uspace)";
    constexpr double R = 0.05;
    constexpr double printed_rounding = 0.87e-4;  // sqrt(3) * 0.5e-4
    const fs::path dir = tpsmooth::test::scratch_dir("rs274-smooth");
    const auto files = bundled_programs();
    ASSERT_GE(files.size(), 6u);
    for (const std::string& file : files) {
        const Rs274Run original = run_rs274(file);
        ASSERT_EQ(original.status, 0) << file << ": " << original.err;
        const auto program = tpsmooth::io::read_gcode(tpsmooth::test::slurp(file), file);
        const auto path = original_path(program, original);
        for (const std::string style : {"auto", "g1", "g5.2"}) {
            SCOPED_TRACE(file + " style " + style);
            const fs::path out = dir / (fs::path(file).stem().string() + "-" + style + ".ngc");
            const std::string extra = style == "g1"     ? " --gcode-style g1 --chord 0.002"
                                      : style == "g5.2" ? " --gcode-style g5.2"
                                                        : "";
            const auto cli = tpsmooth::test::run_cli("smooth '" + file + "' -o '" + out.string() + "' -R 0.05 --jobs 2" +
                                                     extra);
            ASSERT_EQ(cli.status, 0) << cli.err;
            const Rs274Run r = run_rs274(out);
            EXPECT_EQ(r.status, 0) << r.err;
            EXPECT_EQ(r.err, "");
            const std::string text = tpsmooth::test::slurp(out);
            EXPECT_EQ(r.moves, intended_moves(text));
            double worst = 0;
            for (const Move& m : r.moves) {
                if (m.kind != "NURBS_FEED") worst = std::max(worst, distance_to(path, m.end));
            }
            EXPECT_LE(worst, R + printed_rounding);
        }
    }
}
