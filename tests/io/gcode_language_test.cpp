// The RS274NGC language the reader follows, against values computed by hand
// (LinuxCNC's own reading of the same programs is in
// rs274_differential_test.cpp): expression precedence and functions,
// settings at the end of their line, subroutine scopes, loops and their
// bounds, arcs in G18 / G19, coordinate offsets, and how control flow is
// written out.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/error_text.hpp"
#include "support/rs274.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/gcode.hpp"

namespace fs = std::filesystem;
using namespace tpsmooth;

namespace {

// The end points of the program's moves (mm), in order.
std::vector<Vec3> ends(const std::string& text, const io::ReadOptions& base = {}) {
    std::vector<Vec3> out;
    io::ReadOptions o = base;
    o.on_move = [&](const feed::Move& m) {
        if (m.kind != feed::MoveKind::dwell && m.kind != feed::MoveKind::stop) out.push_back(m.end);
    };
    (void)io::read_gcode(text, "t.ngc", o);
    return out;
}

double x_of(const std::string& value_expression) {
    const auto e = ends("G21 G90\nG0 X" + value_expression + "\nM2\n");
    return e.at(0).x();
}

std::string error_of(const std::string& text, const io::ReadOptions& o = {}) {
    try {
        (void)io::read_gcode(text, "t.ngc", o);
    } catch (const ParseError& e) {
        return tpsmooth::test::located(e);
    }
    return "no error";
}

}  // namespace

TEST(GcodeLanguage, ExpressionsFollowLinuxcncPrecedenceAndFunctions) {
    EXPECT_DOUBLE_EQ(x_of("[1 + 2 * 3]"), 7.0);
    EXPECT_DOUBLE_EQ(x_of("[2 ** 3 ** 2]"), 64.0);  // equal precedence associates left
    EXPECT_DOUBLE_EQ(x_of("[10 - 4 - 3]"), 3.0);
    EXPECT_DOUBLE_EQ(x_of("[-7 MOD 3]"), 2.0);      // LinuxCNC: the result takes the divisor's sign range
    EXPECT_DOUBLE_EQ(x_of("[1 + 2 GT 2]"), 1.0);    // comparisons below + -
    EXPECT_DOUBLE_EQ(x_of("[1 EQ 1.00005]"), 1.0);  // EQ within 0.0001
    EXPECT_DOUBLE_EQ(x_of("[1 AND 0 OR 1]"), 1.0);
    EXPECT_DOUBLE_EQ(x_of("[1 XOR 1]"), 0.0);
    EXPECT_NEAR(x_of("SIN[30]"), 0.5, 1e-15);
    EXPECT_NEAR(x_of("[ACOS[0.5]]"), 60.0, 1e-12);
    EXPECT_NEAR(x_of("ATAN[1]/[-1]"), 135.0, 1e-12);
    EXPECT_DOUBLE_EQ(x_of("[FIX[-1.5] + FUP[1.2]]"), 0.0);
    EXPECT_DOUBLE_EQ(x_of("[ROUND[2.5] + ROUND[-2.5]]"), 0.0);  // half away from zero
    EXPECT_NEAR(x_of("[SQRT[2] ** 2]"), 2.0, 1e-15);
    EXPECT_NEAR(x_of("[EXP[LN[3]]]"), 3.0, 1e-15);
    EXPECT_DOUBLE_EQ(x_of("-[2]"), -2.0);
    EXPECT_EQ(error_of("G0 X[1/0]\n"), "t.ngc:1:7: error: division by zero in an expression, expected a divisor other than 0");
    EXPECT_EQ(error_of("G0 X[SQRT[-1]]\n"), "t.ngc:1:6: error: SQRT[-1] is undefined, expected an argument >= 0");
}

TEST(GcodeLanguage, SettingsTakeEffectAtTheEndOfTheirLine) {
    // LinuxCNC: `#1=2 X#1` reads the old #1 (rs274 moves to X0).
    const auto e = ends("G21 G90\n#1 = 5\n#1 = 2 G0 X#1\nG0 Y#1\n##1 = 7\nG0 Z#2\nM2\n");
    ASSERT_EQ(e.size(), 3u);
    EXPECT_DOUBLE_EQ(e[0].x(), 5.0);
    EXPECT_DOUBLE_EQ(e[1].y(), 2.0);
    EXPECT_DOUBLE_EQ(e[2].z(), 7.0);  // ##1 is #2
    EXPECT_EQ(error_of("G0 X#<nowhere>\n"),
              "t.ngc:1:5: error: named parameter #<nowhere> is not defined, expected it set before it is read");
    // rs274's read-only parameters: #5400-#5413 (the tool) and #5420-#5428 (the position).
    EXPECT_EQ(error_of("#5420 = 1\n"),
              "t.ngc:1:1: error: parameter #5420 is read-only (the machine sets it), expected another parameter");
    EXPECT_NE(error_of("#5401 = 1\n"), "no error");
    EXPECT_EQ(error_of("#5414 = 1\n#5429 = 1\n#5601 = 1\n"), "no error");
    EXPECT_EQ(error_of("#0 = 1\n"), "t.ngc:1:1: error: parameter number 0 out of range, expected #1 to #5601");
}

TEST(GcodeLanguage, SubroutinesHaveTheirOwnLocalsAndArguments) {
    const std::string program =
        "G21 G90\n#<v> = 1\n#1 = 100\n"
        "o10 sub\n  #<v> = [#1 + #2]\n  G0 X#<v>\no10 endsub\n"
        "o10 call [3] [4]\n"
        "G0 Y#<v> Z#1\n"  // the caller's #<v> and #1 are untouched
        "M2\n";
    const auto e = ends(program);
    ASSERT_EQ(e.size(), 2u);
    EXPECT_DOUBLE_EQ(e[0].x(), 7.0);
    EXPECT_DOUBLE_EQ(e[1].y(), 1.0);
    EXPECT_DOUBLE_EQ(e[1].z(), 100.0);
    // A value returned: #<_value>.
    const auto r = ends("G21\no11 sub\n  o11 return [#1 * 2]\no11 endsub\no11 call [21]\nG0 X#<_value>\nM2\n");
    ASSERT_EQ(r.size(), 1u);
    EXPECT_DOUBLE_EQ(r[0].x(), 42.0);
}

TEST(GcodeLanguage, LoopsAndBranches) {
    const std::string program =
        "G21 G90\n#1 = 0\n"
        "o1 while [#1 LT 3]\n  G0 X#1\n  #1 = [#1 + 1]\no1 endwhile\n"
        "o2 repeat [2]\n  G91 G0 Y1\n  G90\no2 endrepeat\n"
        "o3 do\n  #1 = [#1 - 1]\n  o5 if [#1 EQ 1]\n    o3 continue\n  o5 endif\n  G0 Z#1\no3 while [#1 GT 0]\n"
        "o4 if [#1 GT 5]\n  G0 X100\no4 elseif [#1 EQ 0]\n  G0 X50\no4 else\n  G0 X75\no4 endif\n"
        "M2\n";
    const auto e = ends(program);
    std::vector<double> xs, ys, zs;
    ASSERT_EQ(e.size(), 3u + 2u + 2u + 1u);
    EXPECT_DOUBLE_EQ(e[0].x(), 0.0);
    EXPECT_DOUBLE_EQ(e[2].x(), 2.0);
    EXPECT_DOUBLE_EQ(e[4].y(), 2.0);
    EXPECT_DOUBLE_EQ(e[5].z(), 2.0);  // #1 = 2; 1 skipped by continue
    EXPECT_DOUBLE_EQ(e[6].z(), 0.0);
    EXPECT_DOUBLE_EQ(e[7].x(), 50.0);
}

TEST(GcodeLanguage, UntrustedControlFlowIsBoundedAtItsLine) {
    io::ReadOptions o;
    o.max_expanded_lines = 10000;
    EXPECT_EQ(error_of("G21\n#1 = 0\no7 while [1]\n  #1 = [#1 + 1]\no7 endwhile\nM2\n", o),
              "t.ngc:3:1: error: control flow ran more than 10000 lines (a loop that does not end?), expected a "
              "program that finishes within the reader's bound (--max-memory)");
    EXPECT_EQ(error_of("G21\no8 sub\n  o8 call\no8 endsub\no8 call\nM2\n", o),
              "t.ngc:3:3: error: o8 call nested deeper than 10 calls (recursion that does not end?), expected at "
              "most 10");
    EXPECT_EQ(error_of("G21\no9 call\nM2\n"),
              "t.ngc:2:1: error: o9 call of a subroutine not defined before it, expected o9 sub ... o9 endsub earlier "
              "in the file (subroutine files are not read)");
    EXPECT_EQ(error_of("G21\no1 while [1]\nM2\n"), "t.ngc:2:1: error: o1 while not closed, expected o1 endwhile after it");
    EXPECT_EQ(error_of("G21\no1 endwhile\n"),
              "t.ngc:2:1: error: o1 endwhile without its opening block, expected the block's own O-word first");
}

// G18 arcs are in the (Z, X) frame, G19 in (Y, Z) (RS274NGC: the first axis
// first), G2 clockwise and G3 counter-clockwise in it: the midpoints of these
// half circles are known (and rs274's ARC_FEED agrees,
// rs274_differential_test.cpp).
TEST(GcodeLanguage, ArcsInTheXzAndYzPlanes) {
    io::ReadOptions options;
    const io::Program p = io::read_gcode(
        "G21 G90 F100\nG0 X0 Y0 Z0\nG18 G2 X10 Z0 I5 K0\nG0 X0 Y0 Z5\nG19 G3 Y10 Z5 J5 K0\nM2\n", "t.ngc", options);
    ASSERT_EQ(p.passes.size(), 2u);
    const BSpline& xz = p.passes[0].path;
    const Vec3 mid = xz.eval(0.5 * (xz.t_min() + xz.t_max()));
    // G2 from X0 to X10 about X5: clockwise in (Z, X) from (0, 0) passes (Z, X) = (-5, 5).
    EXPECT_NEAR(mid.x(), 5.0, 1e-3);
    EXPECT_NEAR(mid.z(), -5.0, 1e-3);
    EXPECT_NEAR(mid.y(), 0.0, 1e-12);
    const BSpline& yz = p.passes[1].path;
    const Vec3 m2 = yz.eval(0.5 * (yz.t_min() + yz.t_max()));
    // G3 from Y0 to Y10 about (Y, Z) = (5, 5): counter-clockwise in (Y, Z) passes Z = 0.
    EXPECT_NEAR(m2.y(), 5.0, 1e-3);
    EXPECT_NEAR(m2.z(), 0.0, 1e-3);
    for (double u = 0; u <= 1.0; u += 0.125) {
        const Vec3 q = xz.eval(xz.t_min() + u * (xz.t_max() - xz.t_min()));
        EXPECT_NEAR(std::hypot(q.x() - 5.0, q.z()), 5.0, 1e-4);
    }
}

TEST(GcodeLanguage, OffsetsMoveThePositionOrMakeItUnknown) {
    // G92 X0 here: the next G1 starts from X0 of the new system.
    const auto e = ends("G21 G90 F100\nG0 X10 Y0 Z0\nG92 X0\nG1 X5 Y1\nG55\nG1 X1\nG0 X0 Y0 Z0\nG1 X2\nM2\n");
    ASSERT_GE(e.size(), 3u);
    EXPECT_DOUBLE_EQ(e[1].x(), 5.0);
    // After G55 the position is known again only once programmed: neither the
    // G1 X1 nor the G0 from there (its start unknown) is told.
    EXPECT_DOUBLE_EQ(e.back().x(), 2.0);
    EXPECT_EQ(e.size(), 3u);
}

// A loop whose moves are rewritten is written as it runs (values computed,
// O-words as comments, its lasting settings after it) and LinuxCNC runs it
// to the same place; a loop whose passes are all kept is copied as written.
TEST(GcodeLanguage, ControlFlowIsExpandedWhereRewrittenAndCopiedOtherwise) {
    namespace t = tpsmooth::test;
    const fs::path dir = t::scratch_dir("control-flow");
    // A noisy line at a high feed: smoothing saves time.
    const std::string noisy =
        "G21 G90 G64 P0.001\nG0 X0 Y0 Z0\nF24000\n#1 = 0\n"
        "o100 while [#1 LT 200]\n  G1 X[#1 * 0.3] Y[0.02 * [[#1 MOD 2] * 2 - 1]]\n  #1 = [#1 + 1]\no100 endwhile\n"
        "G0 X#1 Z5\nM2\n";
    { std::ofstream(dir / "noisy.ngc") << noisy; }
    const auto r = t::run_cli("smooth noisy.ngc -o out.ngc -R 0.05", dir.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string out = t::slurp(dir / "out.ngc");
    EXPECT_NE(out.find("O-word control flow expanded"), std::string::npos) << out.substr(0, 800);
    EXPECT_NE(out.find("; o100 while [#1 LT 200]"), std::string::npos);
    EXPECT_NE(out.find("#1=200"), std::string::npos) << "the loop's lasting setting";
    EXPECT_NE(out.find("G0 X#1 Z5"), std::string::npos) << "lines after it as they were";
    const t::Rs274Result run = t::run_rs274(out);
    ASSERT_EQ(run.status, 0) << run.err;
    ASSERT_FALSE(run.moves.empty());
    EXPECT_NEAR(run.moves.back().end.x(), 200.0, 1e-4);  // G0 X#1 reads the loop's last #1

    // Strokes back and forth drawn by a loop at the machine's speed: each
    // reversal stops and braking sets the time, nothing to gain (G64 would
    // only halve the last braking); copied byte for byte.
    const std::string square =
        "G21 G90 G61\nG0 X0 Y0 Z0\nF24000\n#1 = 0\n"
        "o200 repeat [4]\n  G1 X[10 * [[#1 MOD 2] EQ 0]] Y0\n  #1 = [#1 + 1]\no200 endrepeat\nM2\n";
    { std::ofstream(dir / "square.ngc") << square; }
    ASSERT_EQ(t::run_cli("smooth square.ngc -o square-out.ngc -R 0.05", dir.string()).status, 0);
    EXPECT_EQ(t::slurp(dir / "square-out.ngc"), square);
}
