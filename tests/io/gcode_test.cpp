// G-code reader and writer (LinuxCNC dialect): passes, verbatim lines,
// geometry, round trips and every bad-input message.

#include <gtest/gtest.h>

#include "support/error_text.hpp"
#include "support/distance.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include <fmt/core.h>

#include "support/run_cli.hpp"
#include "tpsmooth/error.hpp"
#include "io/gcode/lexer.hpp"
#include "io/g1_drawing.hpp"
#include "tpsmooth/io/gcode.hpp"

using tpsmooth::BSpline;
using tpsmooth::ParseError;
using tpsmooth::Vec3;
using namespace tpsmooth::io;

namespace {

Program read(const std::string& text, const ReadOptions& options = {}) { return read_gcode(text, "t.ngc", options); }

// The writer's G5 form by default: these tests are about it (the default
// style, G1, has tests of its own).
std::string write(const Program& p, const WriteOptions& options = {.gcode_style = GcodeStyle::g5}) {
    std::ostringstream out;
    write_gcode(out, p, options);
    return out.str();
}

std::vector<std::string> verbatim_lines(const Program& p) {
    std::vector<std::string> out;
    for (const auto& item : p.items) {
        if (const auto* v = std::get_if<VerbatimLine>(&item)) {
            out.push_back(v->text);
        } else {
            // A pass's lead-in (its first line's other words) goes out before it.
            const std::size_t index = std::get<PassRef>(item).index;
            const auto& lead_in = p.passes[index].lead_in;
            if (lead_in && !lead_in->empty()) out.push_back(*lead_in);
            out.push_back("<pass " + std::to_string(index) + ">");
        }
    }
    return out;
}

using tpsmooth::test::distance_to;

// The points of a written program's `G1 X Y Z` lines, after `start`.
// (Z only where it changes: an axis not written keeps its value.)
std::vector<Vec3> g1_points(const std::string& out, const Vec3& start) {
    std::vector<Vec3> pts{start};
    std::istringstream lines(out);
    std::string line;
    while (std::getline(lines, line)) {
        if (line.rfind("G1 X", 0) != 0) continue;
        Vec3 q = pts.back();
        for (const auto& w : tpsmooth::io::detail::lex_line(line, "", 0).words) {
            if (w.letter >= 'X' && w.letter <= 'Z') q[w.letter - 'X'] = w.value;
        }
        pts.push_back(q);
    }
    return pts;
}

// Given a program text, when it is read, then it throws ParseError with this message.
void expect_error(const std::string& text, const std::string& what) {
    try {
        read(text);
        ADD_FAILURE() << "no error for:\n" << text;
    } catch (const ParseError& e) {
        EXPECT_EQ(tpsmooth::test::located(e), what);
    }
}

double max_control_point_difference(const BSpline& a, const BSpline& b) {
    const auto pa = a.to_bezier();
    const auto pb = b.to_bezier();
    if (pa.size() != pb.size()) return 1e300;
    double d = 0;
    for (std::size_t k = 0; k < pa.size(); ++k) {
        if (pa[k].points.size() != pb[k].points.size()) return 1e300;
        for (std::size_t i = 0; i < pa[k].points.size(); ++i) d = std::max(d, (pa[k].points[i] - pb[k].points[i]).norm());
    }
    return d;
}

}  // namespace

TEST(Gcode, G1RunBecomesCubicThroughItsPoints) {
    // Given a run of G1 moves with gentle turns (< 30 degrees).
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nF600\nG1 X10 Y0\nX20 Y2\nX30 Y5\nX40 Y10\nG0 Z5\nM2\n");
    // Then it is one cubic pass through every programmed point (chord-length
    // parameters: the knot values are the cumulative chord lengths).
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    EXPECT_EQ(s.degree(), 3);
    EXPECT_EQ(s.dimension(), 3);
    EXPECT_TRUE(s.is_planar());
    const std::vector<Vec3> pts = {{0, 0, 0}, {10, 0, 0}, {20, 2, 0}, {30, 5, 0}, {40, 10, 0}};
    for (const Vec3& q : pts) EXPECT_LT(distance_to(s, q), 1e-9);
    EXPECT_LT((s.front() - pts.front()).norm(), 1e-12);
    EXPECT_LT((s.back() - pts.back()).norm(), 1e-12);
    EXPECT_EQ(p.passes[0].source_line, 4u);
    EXPECT_EQ(p.passes[0].source_line_end, 7u);
    EXPECT_EQ(verbatim_lines(p), (std::vector<std::string>{"G21 G90", "G0 X0 Y0 Z0", "F600", "<pass 0>", "G0 Z5", "M2"}));
}

// RS274NGC ignores white space everywhere outside comments, inside numbers
// too: LinuxCNC's rs274 runs this line as G01 X10.5 Y-2 F300
// (STRAIGHT_FEED(10.5000, -2.0000, ...), SET_FEED_RATE(300), checked by hand
// and in Rs274.SpacesInsideNumbersAreReadAsRs274ReadsThem).
TEST(Gcode, SpacesInsideNumbersAreIgnoredAsInRs274ngc) {
    const Program p = read("G21 G90 F600\nG0 X0 Y0\nG 0 1 X1 0 . 5 Y - 2 F3 00 M 8\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    EXPECT_EQ(p.passes[0].path.front(), Vec3(0, 0, 0));
    EXPECT_EQ(p.passes[0].path.back(), Vec3(10.5, -2, 0));
    EXPECT_EQ(p.passes[0].gcode.feed, 300.0);
    // The other words keep their text, on a line of their own before the pass.
    EXPECT_EQ(verbatim_lines(p), (std::vector<std::string>{"G21 G90 F600", "G0 X0 Y0", "M 8", "<pass 0>", "M2"}));
    // A space run followed by a letter ends the number: X1 then Y0.
    EXPECT_EQ(read("G21 G90 F600\nG0 X0 Y0\nG1 X1 Y0\nM2\n").passes[0].path.back(), Vec3(1, 0, 0));
    // "1 ." and ". 5" continue it; "1 . " alone is 1.
    EXPECT_EQ(read("G21 G90 F600\nG0 X0 Y0\nG1 X1 . Y0\nM2\n").passes[0].path.back(), Vec3(1, 0, 0));
}

TEST(Gcode, SharpCornersSplitPassesAndShareTheCorner) {
    // Given a square: four 90-degree corners.
    const std::string square = "G21 G90\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\nX10 Y10\nX0 Y10\nX0 Y0\nM2\n";
    const Program p = read(square);
    // Then four straight passes, each starting where the previous one ends.
    ASSERT_EQ(p.passes.size(), 4u);
    for (std::size_t k = 1; k < 4; ++k) EXPECT_EQ(p.passes[k].path.front(), p.passes[k - 1].path.back());
    EXPECT_EQ(p.passes[1].path.front(), Vec3(10, 0, 0));
    EXPECT_TRUE(p.passes[0].gcode.feed_word_in_pass);
    EXPECT_FALSE(p.passes[1].gcode.feed_word_in_pass);
    // When the break angle exceeds 90 degrees, then the square is one pass.
    EXPECT_EQ(read(square, ReadOptions{.break_angle_deg = 91.0}).passes.size(), 1u);
}

TEST(Gcode, RapidsPlungesAndStateLinesAreVerbatimAndSplitPasses) {
    const Program p = read(
        "G21 G90 G17\nG0 X0 Y0 Z5\nG1 Z-1 F200\nG1 X5 Y0 F800\nX10 Y1\nG1 Z2\nG1 Z-1\nX15 Y1\nM7\nX20 Y1\nS9000\nX25 "
        "Y2\nF500\nX30 Y2\nG0 Z5\nM2\n");
    EXPECT_EQ(verbatim_lines(p),
              (std::vector<std::string>{"G21 G90 G17", "G0 X0 Y0 Z5", "G1 Z-1 F200", "<pass 0>", "G1 Z2", "G1 Z-1",
                                        "<pass 1>", "M7", "<pass 2>", "S9000", "<pass 3>", "F500", "<pass 4>",
                                        "G0 Z5", "M2"}));
    EXPECT_EQ(p.passes[4].gcode.feed, 500.0);
    EXPECT_EQ(p.passes[0].gcode.feed, 800.0);
    EXPECT_EQ(p.passes[0].gcode.motion_after, 10);
}

TEST(Gcode, MixedLineKeepsItsOtherWordsBeforeThePass) {
    // Given a move carrying a line number, coolant and a new feed.
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nN120 G1 X1 Y2 F900 M8\nN130 X2 Y4\nG0 Z5\nM2\n");
    // Then "N120 M8" (RS274NGC runs M8 before the motion) precedes the pass,
    // which carries the feed; the N130 of a pure pass line is dropped.
    EXPECT_EQ(verbatim_lines(p), (std::vector<std::string>{"G21 G90", "G0 X0 Y0 Z0", "N120 M8", "<pass 0>", "G0 Z5", "M2"}));
    EXPECT_TRUE(p.passes[0].gcode.feed_word_in_pass);
    EXPECT_EQ(p.passes[0].gcode.feed, 900.0);
}

TEST(Gcode, CommentsInsideAPassAreAbsorbedAfterItStayVerbatim) {
    const Program p = read("G21\nG0 X0 Y0 Z0\nG1 X1 Y0 F100\n(inside)\n; also inside\n\nX2 Y0\n(after)\nG0 Z1\n(MSG, hi)\nM2\n");
    EXPECT_EQ(verbatim_lines(p), (std::vector<std::string>{"G21", "G0 X0 Y0 Z0", "<pass 0>", "(after)", "G0 Z1", "(MSG, hi)", "M2"}));
}

TEST(Gcode, AnActiveCommentOnAMoveLineOpensItsPassAheadOfIt) {
    // Given (MSG, ...) on a move inside a run: LinuxCNC shows it before that
    // move, and on a line of its own it would end the pass (it runs something).
    const Program p = read("G21\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\nG1 X20 Y1 (MSG, half way)\nG1 X30 Y0\nM2\n");
    ASSERT_EQ(p.passes.size(), 2u);
    EXPECT_EQ(p.passes[1].lead_in, "(MSG, half way)");
    EXPECT_TRUE(p.passes[1].inner_lines.empty());
    // Then its rewrite puts the comment ahead of the second pass and reads back the same.
    const std::string out = write(p, WriteOptions{.gcode_style = GcodeStyle::g5});
    EXPECT_NE(out.find("X10 Y0 F100\n(MSG, half way)\nG5 X20 Y1 "), std::string::npos) << out;
    EXPECT_EQ(read(out).passes.size(), 2u) << out;
}

TEST(Gcode, G5KeepsItsBezierExactlyAndMirrorsTheImplicitControlPoint) {
    const Program p = read("G21 G90\nG0 X0 Y0 Z-1\nG5 X10 Y10 I3 J0 P-3 Q-1 F500\nG5 X20 Y0 P-2 Q2\nG0 Z5\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    const auto b = p.passes[0].path.to_bezier();
    ASSERT_EQ(b.size(), 2u);
    // Hand values: P1 = start + (I, J), P2 = end + (P, Q); the second G5's
    // first control point mirrors (P, Q) = (-3, -1) about (10, 10): (13, 11).
    EXPECT_EQ(b[0].points, (std::vector<Vec3>{{0, 0, -1}, {3, 0, -1}, {7, 9, -1}, {10, 10, -1}}));
    EXPECT_EQ(b[1].points, (std::vector<Vec3>{{10, 10, -1}, {13, 11, -1}, {18, 2, -1}, {20, 0, -1}}));
}

TEST(Gcode, AnAxisOnlyLineAfterG5IsAStraightFeed) {
    // LinuxCNC 2.9 leaves G1 in effect after a G5: X20 Y10 is the line from (10, 10).
    const Program p = read("G21 G90\nG0 X0 Y0 Z-1\nG5 X10 Y10 I3 J0 P-3 Q-1 F500\nX20 Y10\nG0 Z5\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& path = p.passes[0].path;
    EXPECT_LT((path.control_points().back() - Vec3(20, 10, -1)).norm(), 1e-12);
    const double t = path.t_max() - 0.25 * (path.t_max() - path.t_min()) / 2.0;
    EXPECT_NEAR(path.eval(t).y(), 10.0, 1e-12);
    EXPECT_GT(path.eval(t).x(), 10.0);
}

TEST(Gcode, AG5WithoutIJKeepsTheG5ItContinues) {
    // Given a G5 without I J opening a pass (a feed change) right after a
    // G5: it mirrors that G5's P Q, so the pass before keeps its lines.
    const Program adjacent = read("G21 G90\nG0 X0 Y0 Z-1\nG5 X10 Y10 I3 J0 P-3 Q-1 F500\nG5 X20 Y0 P-2 Q2 F900\nM2\n");
    ASSERT_EQ(adjacent.passes.size(), 2u);
    ASSERT_TRUE(adjacent.passes[0].keep_reason);
    EXPECT_NE(adjacent.passes[0].keep_reason->find("line 4"), std::string::npos) << *adjacent.passes[0].keep_reason;
    EXPECT_FALSE(adjacent.passes[1].keep_reason);
    // Given a line between them, the pass before is out already: the G5's
    // own pass is written from its path (I J included), never copied.
    const Program between = read("G21 G90\nG0 X0 Y0 Z-1\nG5 X10 Y10 I3 J0 P-3 Q-1 F500\nM8\nG5 X20 Y0 P-2 Q2\nM2\n");
    ASSERT_EQ(between.passes.size(), 2u);
    EXPECT_FALSE(between.passes[0].keep_reason);
    EXPECT_FALSE(between.passes[0].source_lines.empty());
    EXPECT_TRUE(between.passes[1].source_lines.empty());
    EXPECT_EQ(between.passes[1].path.to_bezier().front().points[1], Vec3(13, 11, -1));
}

TEST(Gcode, AG5WithoutIJTakesTheOffsetLinuxcncKeeps) {
    // LinuxCNC 2.9 puts the first control point of a G5 without I J at its
    // start plus the offset the last G5 left (-P, -Q), whatever moved since,
    // or a G87's I J, and (0, 0) before either. Its preview of these three
    // programs samples the curves at t = 1/60 on exactly these points
    // (lcnc_preview_dump.py: (12.1499954, 10.0417454), (12.0533009, 10.0900926)).
    const auto second_point = [](const std::string& text) {
        const Program p = read(text);
        const auto beziers = p.passes.back().path.to_bezier();
        return beziers.back().points[1];
    };
    EXPECT_EQ(second_point("G21 G90\nG0 X0 Y0 Z-1\nG1 X1 Y0 F600\nG5 X5 Y3 P-1 Q0\nM2\n"), Vec3(1, 0, -1));
    EXPECT_EQ(second_point("G21 G90\nG0 X0 Y0 Z-1\nG5 X10 Y10 I3 J0 P-3 Q-1 F500\nG1 X12 Y10\nG5 X20 Y0 P-2 Q2\nM2\n"),
              Vec3(15, 11, -1));
    EXPECT_EQ(second_point("G21 G90 G17 G98\nG0 X0 Y0 Z10\nM3 S1000\nG87 X10 Y10 Z-5 R2 I1 J2 K3 F100\nG80\n"
                           "G0 Z-1\nG1 X12 Y10 F500\nG5 X20 Y0 P-2 Q2\nM2\n"),
              Vec3(13, 12, -1));
    // The offset is in the program's units as written: in inches, 0.1 in is 2.54 mm.
    EXPECT_EQ(second_point("G20 G90\nG0 X0 Y0 Z-0.1\nG5 X1 Y1 I0.1 J0 P-0.1 Q0 F20\nG1 X2 Y1\nG5 X3 Y0 P0 Q1\nM2\n"),
              Vec3(2 * 25.4 + 0.1 * 25.4, 25.4, -0.1 * 25.4));
}

TEST(Gcode, G51IsAQuadraticBezier) {
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nG5.1 X10 Y0 I5 J5 F100\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    EXPECT_EQ(p.passes[0].path.degree(), 2);
    // Quadratic Bezier (0,0) (5,5) (10,0): at u = 1/2 the point is (5, 2.5).
    EXPECT_LT((p.passes[0].path.eval(0.5 * (p.passes[0].path.t_min() + p.passes[0].path.t_max())) - Vec3(5, 2.5, 0)).norm(), 1e-12);
}

TEST(Gcode, G52NurbsGetsLinuxcncUniformClampedKnots) {
    // Given a G5.2 block of order 4 with the start point and 4 more points (n = 4).
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nF100\nG5.2 X1 Y1 P1 L4\nX2 Y0 P1\nX3 Y1 P1\nX4 Y0 P1\nG5.3\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    // Then knots as LinuxCNC's knot_vector_creator(n = 4, k = 4) builds them:
    // 0 0 0 0 1 2 2 2 2.
    EXPECT_EQ(s.degree(), 3);
    EXPECT_EQ(s.knots(), (std::vector<double>{0, 0, 0, 0, 1, 2, 2, 2, 2}));
    EXPECT_EQ(s.control_points().size(), 5u);
    EXPECT_EQ(s.control_points()[2], Vec3(2, 0, 0));
    EXPECT_EQ(p.passes[0].source_line, 4u);
    EXPECT_EQ(p.passes[0].source_line_end, 8u);
    EXPECT_EQ(p.passes[0].gcode.motion_after, -1);
}

TEST(Gcode, G52NurbsIsCutIntoPassesAtACornerBetweenItsSpans) {
    // Given the fuzz finding nurbs_cusp_split_on_reread.ngc: knots 0 0 0 0 1 2 2 2 2
    // and points (0,0) (3,1) (2,0) (3,1) (4,0). Its Bezier spans (Boehm at 1)
    // are (0,0) (3,1) (2.5,.5) (2.5,.5) and (2.5,.5) (2.5,.5) (3,1) (4,0): a
    // cusp at (2.5, 0.5), coming in along (-1,-1) and leaving along (1,1).
    const std::string text = "G21 G90\nG0 X0 Y0 Z0\nF100\nG5.2 X3 Y1 P1 L4\nX2 Y0 P1\nX3 Y1 P1\nX4 Y0 P1\nG5.3\nM2\n";
    const Program p = read(text);
    // Then it is two passes, as the G5 moves the writer makes of it read back.
    ASSERT_EQ(p.passes.size(), 2u);
    EXPECT_EQ(p.passes[0].path.control_points(),
              (std::vector<Vec3>{{0, 0, 0}, {3, 1, 0}, {2.5, 0.5, 0}, {2.5, 0.5, 0}}));
    EXPECT_EQ(p.passes[1].path.control_points(),
              (std::vector<Vec3>{{2.5, 0.5, 0}, {2.5, 0.5, 0}, {3, 1, 0}, {4, 0, 0}}));
    EXPECT_EQ(p.passes[0].source_line, 4u);
    EXPECT_EQ(p.passes[1].source_line, 4u);
    EXPECT_EQ(read(write(p)).passes.size(), 2u);
    // A triple control point (0,0) in a block with LinuxCNC's uniform knots
    // stops the curve there (zero derivative): it arrives along (1,0) from
    // (-1,0) and leaves along (cos a, sin a). 29 degrees stays one pass
    // (the default break angle is 30), 31 cuts it at (0,0).
    for (const double deg : {29.0, 31.0}) {
        const double a = deg * std::numbers::pi / 180.0;
        const std::string block = fmt::format(
            "G21 G90\nG0 X-2 Y0 Z0\nF100\nG5.2 X-1 Y0 P1 L4\nX0 Y0 P1\nX0 Y0 P1\nX0 Y0 P1\nX{:.17g} Y{:.17g} P1\n"
            "X{:.17g} Y{:.17g} P1\nG5.3\nM2\n",
            std::cos(a), std::sin(a), 2 * std::cos(a), 2 * std::sin(a));
        const Program q = read(block);
        ASSERT_EQ(q.passes.size(), deg < 30 ? 1u : 2u) << deg;
        if (q.passes.size() == 2) {
            EXPECT_LT(q.passes[0].path.back().norm(), 1e-15);
            EXPECT_LT(q.passes[1].path.front().norm(), 1e-15);
            EXPECT_LT((q.passes[1].path.back() - Vec3(2 * std::cos(a), 2 * std::sin(a), 0)).norm(), 1e-15);
        }
        EXPECT_EQ(read(write(q)).passes.size(), q.passes.size()) << deg;
    }
}

TEST(Gcode, InchAndIncrementalProgramsBecomeAbsoluteMillimetres) {
    const Program p = read("G20 G91\nG0 X1 Y1 Z0\nG1 X1 Y0 F10\nX1 Y0.1\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    EXPECT_EQ(p.units, "inch");
    EXPECT_TRUE(p.passes[0].gcode.inch);
    EXPECT_TRUE(p.passes[0].gcode.incremental);
    // (1,1) + (1,0) + (1,0.1) inch = (3, 1.1) inch = (76.2, 27.94) mm.
    EXPECT_LT((p.passes[0].path.front() - Vec3(25.4, 25.4, 0)).norm(), 1e-12);
    EXPECT_LT((p.passes[0].path.back() - Vec3(76.2, 27.94, 0)).norm(), 1e-12);
}

TEST(Gcode, ArcsInIjAndRFormLieOnTheirCircle) {
    // Quarter circles of radius 10 about (0, 10): IJ form, then R form back.
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nG3 X10 Y10 I0 J10 F100\nG0 Z1\nG2 X0 Y0 R10\nM2\n");
    ASSERT_EQ(p.passes.size(), 2u);
    for (const Pass& pass : p.passes) {
        const BSpline& s = pass.path;
        for (int k = 0; k <= 50; ++k) {
            const Vec3 q = s.eval(s.t_min() + (s.t_max() - s.t_min()) * k / 50.0);
            // G3 from (0,0) to (10,10) with centre (0,10); G2 R10 from (10,10) to (0,0):
            // small CW arc, centre (0,10) as well (right of the chord).
            EXPECT_NEAR(std::hypot(q.x() - 0.0, q.y() - 10.0), 10.0, 1e-4);
        }
    }
    EXPECT_EQ(p.passes[1].path.back(), Vec3(0, 0, 1));
}

TEST(Gcode, HelicalArcIsThreeDimensional) {
    const Program p = read("G21 G90\nG0 X10 Y0 Z0\nG2 X10 Y0 Z-2 I-10 J0 F100\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    EXPECT_FALSE(p.passes[0].path.is_planar());
    EXPECT_EQ(p.passes[0].path.back(), Vec3(10, 0, -2));
}

TEST(Gcode, CamStyleProgramFromCorpus) {
    const std::string text = tpsmooth::test::slurp(TPSMOOTH_TEST_DATA "/gcode/cam_style.ngc");
    const Program p = read_gcode(text, "cam_style.ngc");
    // Expected from reading the file by hand: outline (line-arc-line..., all
    // tangent: one pass), a plunge, a corner at the slot's end, retract.
    ASSERT_EQ(p.passes.size(), 3u);
    const auto v = verbatim_lines(p);
    EXPECT_EQ(v.front(), "%");
    EXPECT_EQ(v.back(), "%");
    int passes_seen = 0;
    for (const auto& line : v) passes_seen += line.rfind("<pass", 0) == 0;
    EXPECT_EQ(passes_seen, 3);
    EXPECT_NE(std::find(v.begin(), v.end(), "N40 T1 M6"), v.end());
    EXPECT_NE(std::find(v.begin(), v.end(), "N60 G0 G43 H1 Z15."), v.end());
}

// ---- Writer ------------------------------------------------------------

namespace {

// How far the default chord (0.001 mm, of which a curve's rounding may take
// a twentieth) lets the writer move a G5 control point: half a unit of the
// fifth decimal on X and Y in mm, of the sixth in inches (the fifth would
// move it 1.8e-4 mm).
const double g5_rounding_mm = 0.5 * std::sqrt(2.0) * 1e-5;
const double g5_rounding_inch = 0.5 * std::sqrt(2.0) * 1e-6 * 25.4;

// Decimals of the number starting at `at` in `line`.
std::size_t decimals_at(const std::string& line, std::size_t at) {
    const std::size_t dot = line.find('.', at);
    const std::size_t end = line.find_first_not_of("-+0123456789.", at);
    if (dot == std::string::npos || (end != std::string::npos && dot > end)) return 0;
    return (end == std::string::npos ? line.size() : end) - dot - 1;
}

// The most decimals of any word's number in `line`.
std::size_t most_decimals(const std::string& line) {
    std::size_t most = 0;
    for (std::size_t k = 0; k < line.size(); ++k)
        if (std::isalpha(static_cast<unsigned char>(line[k]))) most = std::max(most, decimals_at(line, k + 1));
    return most;
}

}  // namespace

// Each G5 inside a pass on the grid the chord allows (5 decimals at 0.001 mm);
// only the first G5 (its I J from the exact start) and the last (its end, where
// the next line starts, and its P Q) may have more.
TEST(GcodeWriter, G5WordsHaveTheDecimalsTheChordAllows) {
    const std::string text = tpsmooth::test::slurp(TPSMOOTH_SOURCE_DIR "/examples/programs/02_arcs_g5.ngc");
    const std::string out = write(read(text));
    std::vector<std::vector<std::string>> runs(1);
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("G5 ", 0) == 0) {
            runs.back().push_back(line);
        } else if (!runs.back().empty()) {
            runs.emplace_back();
        }
    }
    std::size_t inner = 0;
    for (const auto& run : runs) {
        for (std::size_t k = 1; k + 1 < run.size(); ++k, ++inner) EXPECT_LE(most_decimals(run[k]), 5u) << run[k];
    }
    EXPECT_GE(inner, 10u) << out;
}

TEST(GcodeWriter, RoundTripKeepsPlanarGeometryWithinTheCurveRounding) {
    const std::string text = tpsmooth::test::slurp(TPSMOOTH_SOURCE_DIR "/examples/programs/02_arcs_g5.ngc");
    const Program a = read(text);
    const std::string out = write(a);
    const Program b = read(out);
    ASSERT_EQ(a.passes.size(), b.passes.size());
    for (std::size_t k = 0; k < a.passes.size(); ++k) {
        EXPECT_LE(max_control_point_difference(a.passes[k].path, b.passes[k].path), g5_rounding_mm + 1e-12)
            << "pass " << k;
    }
    EXPECT_EQ(verbatim_lines(a), verbatim_lines(b));
    // A second write is identical: the written form is a fixed point.
    EXPECT_EQ(write(b), out);
}

TEST(GcodeWriter, InchIncrementalRoundTrip) {
    const std::string src = "G20 G91\nG0 X1 Y1 Z0\nG1 X1 Y0 F10\nX1 Y0.1\nX1 Y0.3\nG0 Z1\nM2\n";
    const Program a = read(src);
    const std::string out = write(a);
    // The pass is written absolute, in inches, wrapped in G90 ... G91.
    EXPECT_NE(out.find("G90\nG5 X2 Y1 "), std::string::npos) << out;
    EXPECT_NE(out.find("G91\nG0 Z1"), std::string::npos) << out;
    const Program b = read(out);
    ASSERT_EQ(b.passes.size(), 1u);
    EXPECT_LE(max_control_point_difference(a.passes[0].path, b.passes[0].path), g5_rounding_inch + 1e-12);
    // The wrap lines are verbatim lines of the reread program, whose pass is
    // absolute: writing it again gives the same text.
    EXPECT_EQ(verbatim_lines(b),
              (std::vector<std::string>{"G20 G91", "G0 X1 Y1 Z0", "G90", "<pass 0>", "G91", "G0 Z1", "M2"}));
    EXPECT_FALSE(b.passes[0].gcode.incremental);
    EXPECT_EQ(write(b), out);
}

TEST(GcodeWriter, OneG5PerBezierSegmentWithExplicitIjpq) {
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\nX20 Y2\nX30 Y5\nM2\n");
    const std::string out = write(p);
    std::size_t g5 = 0;
    for (std::size_t at = out.find("G5 "); at != std::string::npos; at = out.find("G5 ", at + 1)) ++g5;
    EXPECT_EQ(g5, p.passes[0].path.span_count());
    EXPECT_EQ(g5, 3u);  // three G1 moves: three interpolation spans
    EXPECT_NE(out.find(" F100\n"), std::string::npos);
}

TEST(GcodeWriter, ThreeDPassIsAG1PolylineWithinChord) {
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nG1 X10 Y0 Z-1 F100\nX20 Y3 Z-1.5\nX30 Y5 Z-1.2\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    const WriteOptions options{.chord = 0.001};
    const std::string out = write(p, options);
    EXPECT_EQ(out.find("G5"), std::string::npos);
    // Every written point is on the spline but for its rounding (5 decimals at
    // this chord: within sqrt(3)/2 1e-5 mm, and not all exact); the spline is
    // within chord of the polyline (checked densely).
    EXPECT_EQ(tpsmooth::io::detail::g1_decimals(0.001, false), 5);
    const Program back = read(out, ReadOptions{.break_angle_deg = 180});
    const std::vector<Vec3> pts = g1_points(out, Vec3(0, 0, 0));  // the pass starts at the current point
    ASSERT_GT(pts.size(), 10u);
    const BSpline& s = p.passes[0].path;
    double farthest = 0.0;
    for (const Vec3& q : pts) farthest = std::max(farthest, distance_to(s, q));
    EXPECT_LE(farthest, 0.5 * std::sqrt(3.0) * 1e-5);
    EXPECT_GT(farthest, 1e-9);
    EXPECT_EQ(std::regex_search(out, std::regex("[XYZ]-?[0-9]+\\.[0-9]{6,}")), false) << out;
    double worst = 0;
    for (int k = 0; k <= 3000; ++k) {
        const Vec3 c = s.eval(s.t_min() + (s.t_max() - s.t_min()) * k / 3000.0);
        double d = 1e300;
        for (std::size_t i = 1; i < pts.size(); ++i) {
            const Vec3 e = pts[i] - pts[i - 1];
            const double t = std::clamp((c - pts[i - 1]).dot(e) / e.squaredNorm(), 0.0, 1.0);
            d = std::min(d, (c - (pts[i - 1] + t * e)).norm());
        }
        worst = std::max(worst, d);
    }
    EXPECT_LE(worst, 0.001);
    EXPECT_GT(worst, 0.0001);  // not needlessly dense: within a factor 10 of the chord
    (void)back;
}

TEST(GcodeWriter, ChordFinerThanANanometreIsAnError) {
    // The G1 lines grow as 1 / sqrt(chord) without bound: below io::min_chord
    // the writer refuses, naming the chord, and writes nothing; at it, the
    // pass is written, within it of the spline at the written points.
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nG1 X10 Y0 Z-1 F100\nX20 Y3 Z-1.5\nX30 Y5 Z-1.2\nM2\n");
    for (double chord : {0.99e-6, 1e-9, 0.0, -1.0, std::numeric_limits<double>::infinity()}) {
        std::ostringstream out;
        try {
            write_gcode(out, p, WriteOptions{.chord = chord});
            ADD_FAILURE() << "chord " << chord << " was accepted";
        } catch (const tpsmooth::Error& e) {
            EXPECT_NE(std::string(e.what()).find("chord"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("at least 1e-06 mm"), std::string::npos) << e.what();
        }
        EXPECT_EQ(out.str().find("G1 X"), std::string::npos) << chord;  // no line of the pass
    }
    const std::string fine = write(p, WriteOptions{.chord = tpsmooth::io::min_chord});
    const std::vector<Vec3> pts = g1_points(fine, Vec3(0, 0, 0));
    EXPECT_GT(pts.size(), 1000u);  // ~32x the lines of the default 0.001 mm
    // 8 decimals: rounded within sqrt(3)/2 1e-8 mm, a twentieth of the chord.
    for (const Vec3& q : pts) EXPECT_LT(distance_to(p.passes[0].path, q), 0.5 * std::sqrt(3.0) * 1e-8);
}

// Found by the gcode fuzz target: a 3-D pass with a kink of radius ~5 um was
// written as a G1 polyline whose corners (up to 72 degrees at chord 0.001 mm)
// exceeded the reader's 30 degree break angle, so one pass read back as
// several. The writer now also halves pieces until their control polygon
// stays within 5 degrees of the chord: corners of at most 10 degrees.
TEST(GcodeWriter, ThreeDPolylineAroundATightKinkHasCornersOfAtMostTenDegrees) {
    // A line, a quarter circle of radius 5 um (the cubic Bezier with handles
    // 0.5523 r) and a line, at z = -1 but for the first point (a 3-D pass);
    // the tangent is continuous.
    const double r = 0.005, k = 0.5523 * r;
    const std::vector<Vec3> cp{Vec3(-1, 0, -0.99),    Vec3(-2 / 3.0, 0, -1), Vec3(-1 / 3.0, 0, -1), Vec3(0, 0, -1),
                               Vec3(k, 0, -1),      Vec3(r, r - k, -1),    Vec3(r, r, -1),        Vec3(r, 1 / 3.0, -1),
                               Vec3(r, 2 / 3.0, -1), Vec3(r, 1, -1)};
    Program p;
    p.passes.emplace_back(BSpline(3, {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 3}, cp, 3));
    ASSERT_FALSE(p.passes[0].path.is_planar());
    const std::string out = write(p, WriteOptions{.chord = 0.001});
    const std::vector<Vec3> pts = g1_points(out, cp.front());
    ASSERT_GE(pts.size(), 3u);
    EXPECT_LT((pts.back() - cp.back()).norm(), 1e-9);
    double worst = 0;
    for (std::size_t i = 2; i < pts.size(); ++i) {
        const Vec3 a = pts[i - 1] - pts[i - 2], b = pts[i] - pts[i - 1];
        worst = std::max(worst, std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)));
    }
    EXPECT_LE(worst * 180 / std::numbers::pi, 10.0);
    EXPECT_GT(worst * 180 / std::numbers::pi, 5.0);  // not needlessly dense
    // So it reads back as one pass at the default break angle (and at 10).
    EXPECT_EQ(read(out).passes.size(), 1u);
    EXPECT_EQ(read(out, ReadOptions{.break_angle_deg = 10}).passes.size(), 1u);
}

// Found by the gcode fuzz target: a G1 move to X402482 and a G5
// from there whose first control point offset (0.87, -0.22) starts it along
// the move, but which reverses within 4e-7 mm of its start (the rest of it
// runs back 402 480 mm). Read as one pass (14 degrees between the move and
// the G5's control polygon), written as a G1 polyline, it read back as seven:
// the drawing shows the reversal as a corner. The reader now measures corners
// on the G1 drawing (detail/g1_drawing): moves under 1 nm have no direction,
// and a turn across them beyond the break angle cuts the pass.
TEST(GcodeReader, SplineReversingWithinANanometreIsACornerOfItsDrawing) {
    // A cusp in the middle of a G5: (0,0) -> (1,0) -> (0,0) -> (-1,0) runs
    // out to x = sqrt(2) - 1 at t = 1 - 1/sqrt(2), where x' = 0 (x'(t) is
    // 3 (1 - 4t + 2t^2), y' = 0 throughout), and back to -1. The G1 move
    // before it makes the pass 3-D, so it is written as G1.
    const std::string cusp = "G21 G90 F600\nG0 X-5 Y0 Z0\nG1 X0 Y0 Z-0.5\nG5 X-1 Y0 I1 J0 P1 Q0\nM2\n";
    const Program p = read(cusp);
    ASSERT_EQ(p.passes.size(), 2u);
    EXPECT_LT((p.passes[0].path.back() - Vec3(std::sqrt(2.0) - 1.0, 0, -0.5)).norm(), 1e-6);
    EXPECT_EQ(p.passes[1].path.front(), p.passes[0].path.back());
    EXPECT_EQ(p.passes[1].path.back(), Vec3(-1, 0, -0.5));
    const std::string written = write(p, WriteOptions{.gcode_style = GcodeStyle::g1});
    EXPECT_EQ(read(written).passes.size(), 2u) << written;
    // The fuzz input: the same pass count read, written as G1 and read again.
    const std::string fuzz = tpsmooth::test::slurp(TPSMOOTH_SOURCE_DIR
                                                   "/tests/fuzz/regressions/gcode/g5_reversing_within_1_nm_split_on_reread.ngc");
    const Program f = read(fuzz);
    EXPECT_EQ(read(write(f)).passes.size(), f.passes.size());
    // A G1 move shorter than 1 nm has no direction: the corner is measured
    // across it (here none: the moves on either side are collinear).
    EXPECT_EQ(read("G21 G90 F600\nG0 X0 Y0\nG1 X10 Y0\nG1 X10.0000005 Y0.0000005\nG1 X20 Y0\nM2\n").passes.size(), 1u);
    // A G5 turning gently is not cut (the polygon turns under 90 degrees).
    EXPECT_EQ(read("G21 G90 F600\nG0 X0 Y0\nG1 X10 Y0\nG5 X20 Y5 I3 J0 P-3 Q0\nM2\n").passes.size(), 1u);
}

TEST(GcodeWriter, ThreeDPolylineOfAPieceThatDoesNotMoveIsOnePoint) {
    // A Bezier segment whose control points coincide has no chord and no
    // direction: halving it can never make it straight, so it is taken
    // whole, not split 2^40 times (the test would not end).
    const Vec3 a(1, 2, -1), b(3, 2, -1.5);
    Program p;
    p.passes.emplace_back(BSpline(3, {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 3},
                                  {Vec3(0, 0, 0), Vec3(1 / 3.0, 2 / 3.0, -1 / 3.0), Vec3(2 / 3.0, 4 / 3.0, -2 / 3.0), a,
                                   a, a, a, Vec3(5 / 3.0, 2, -7 / 6.0), Vec3(7 / 3.0, 2, -4 / 3.0), b},
                                  3));
    const std::vector<Vec3> pts = g1_points(write(p, WriteOptions{.chord = 0.001}), Vec3(0, 0, 0));
    // Two straight segments and the point between: 0 -> a, a (again), a -> b.
    ASSERT_EQ(pts.size(), 4u);
    EXPECT_LT((pts[1] - a).norm(), 1e-9);
    EXPECT_LT((pts[2] - a).norm(), 1e-9);
    EXPECT_LT((pts[3] - b).norm(), 1e-9);
}

TEST(GcodeWriter, ThreeDPolylineStopsHalvingAtACuspAboveTheWrittenResolution) {
    // r(t) = (u^2, u^3, 0.2 u^2), u = t - 1/3: a cusp (r' = 0) at t = 1/3,
    // which no halving reaches. The corner rule halves the pieces around it
    // only while they are 1 nm or more across: without that floor they went
    // down to 2^-40 of the segment (moves of ~1e-12 mm, which 10 decimals
    // cannot orient).
    auto bezier_of = [](double a0, double a1, double a2, double a3) {  // power form -> Bezier ordinates
        return std::array<double, 4>{a0, a0 + a1 / 3, a0 + 2 * a1 / 3 + a2 / 3, a0 + a1 + a2 + a3};
    };
    const auto x = bezier_of(1.0 / 9, -2.0 / 3, 1, 0), y = bezier_of(-1.0 / 27, 1.0 / 3, -1, 1);
    std::vector<Vec3> cp;
    for (std::size_t i = 0; i < 4; ++i) cp.emplace_back(x[i], y[i], 0.2 * x[i]);
    Program p;
    p.passes.emplace_back(BSpline(3, {0, 0, 0, 0, 1, 1, 1, 1}, cp, 3));
    ASSERT_FALSE(p.passes[0].path.is_planar());
    const std::vector<Vec3> pts = g1_points(write(p, WriteOptions{.chord = 0.001}), cp.front());
    ASSERT_GT(pts.size(), 10u);
    EXPECT_LT(pts.size(), 200u);
    double shortest = 1e300;
    for (std::size_t i = 1; i < pts.size(); ++i) shortest = std::min(shortest, (pts[i] - pts[i - 1]).norm());
    EXPECT_GT(shortest, 1e-8);
    // Every written point is on the curve: y^2 = x^3 and z = 0.2 x.
    for (const Vec3& q : pts) {
        EXPECT_NEAR(q.y() * q.y(), q.x() * q.x() * q.x(), 1e-9);
        EXPECT_NEAR(q.z(), 0.2 * q.x(), 1e-9);
    }
}

TEST(GcodeWriter, ACopiedG5WithoutIJGetsTheOffsetARewrittenPassChanged) {
    // Given a G5 pass rewritten (its last G5's P Q change), then a G5 without
    // I J copied as it was (its end is a probe result): in the input it
    // mirrors P-3 Q-1, so I3 J1 is written into it, and the next copied G5
    // without I J, after a G5 copied alike in both, stays as it was.
    const std::string program = "G21 G90\nG0 X0 Y0 Z-1\nG5 X10 Y10 I3 J0 P-3 Q-1 F500\nX11 Y9\nM8\n"
                                "G5 X20 Y[#5061] P-2 Q2\nG5 X30 Y[#5061] P-1 Q1\nM2\n";
    const std::string out = write(read(program));
    EXPECT_NE(out.find("\nG5 I3 J1 X20 Y[#5061] P-2 Q2\nG5 X30 Y[#5061] P-1 Q1\n"), std::string::npos) << out;
    // A G1 pass written as G5 changes the offset from (0, 0): I0 J0 goes in.
    const std::string g1_pass = "G21 G90\nG0 X0 Y0 Z-1\nG1 X10 Y0 F500\nX20 Y1\nX30 Y0\nM8\n"
                                "G5 X40 Y[#5061] P-2 Q2\nM2\n";
    EXPECT_NE(write(read(g1_pass)).find("\nG5 I0 J0 X40 Y[#5061] P-2 Q2\n"), std::string::npos) << write(read(g1_pass));
    // Written as G1 it leaves the offset alone: the line is copied as it was.
    const std::string as_g1 = write(read(g1_pass), WriteOptions{.gcode_style = GcodeStyle::g1});
    EXPECT_NE(as_g1.find("\nG5 X40 Y[#5061] P-2 Q2\n"), std::string::npos) << as_g1;
}

TEST(GcodeWriter, APassStartingWhereTheRewrittenPassBeforeEndedIsNotReachedAgain) {
    // Given two passes meeting at a corner the smoothing moved off the
    // programmed point (10, 0) to (10, 0.001), both rewritten as G1.
    Program p = read("G21 G90\nG0 X0 Y0 Z-1\nG1 X5 Y0 F500\nX10 Y0\nX10 Y5\nX10 Y10\nG0 Z5\nM2\n");
    ASSERT_EQ(p.passes.size(), 2u);
    const Vec3 joint(10, 0.001, -1);
    for (int k = 0; k < 2; ++k) {
        const BSpline& s = p.passes[static_cast<std::size_t>(k)].path;
        std::vector<Vec3> points = s.control_points();
        (k == 0 ? points.back() : points.front()) = joint;
        p.passes[static_cast<std::size_t>(k)].path = BSpline(s.degree(), s.knots(), points, 3);
    }
    const WriteOptions g1{.gcode_style = GcodeStyle::g1, .chord = 0.001};
    // Then the second pass's first move leaves from where the first ended:
    // no move to that point again after the break.
    const std::string out = write(p, g1);
    EXPECT_NE(out.find("G1 X10 Y0.001\n(tpsmooth: pass break)\nG1 X10 Y"), std::string::npos) << out;
    EXPECT_EQ(out.find("G1 X10 Y0.001 Z-1"), std::string::npos) << out;
    // Given the first pass copied as programmed (it ends at (10, 0)), the
    // second is reached by G1 from there.
    p.passes[0].write_source = true;
    const std::string kept = write(p, g1);
    EXPECT_NE(kept.find("(tpsmooth: pass break)\nG1 X10 Y0.001 Z-1\n"), std::string::npos) << kept;
}

TEST(GcodeWriter, AZeroLengthMoveBetweenTwoPassesKeepsTheBreakBetweenThem) {
    // Given two G1 passes split at a 45 degree corner with a zero-length move
    // (X10) at it: read back, X10 is held inside the next run, so the break
    // must follow it (found by fuzzing: G5 output whose end tangents turn
    // under the break angle read back as one pass).
    const Program p = read("G21 G90\nG0 X0 Y0 Z-1\nG1 X5 Y0 F500\nX10 Y0\nX10\nX15 Y5\nX20 Y10\nG0 Z5\nM2\n");
    ASSERT_EQ(p.passes.size(), 2u);
    const std::string out = write(p);
    EXPECT_NE(out.find("\nX10\n(tpsmooth: pass break)\n"), std::string::npos) << out;
    EXPECT_EQ(read(out).passes.size(), 2u);
}

TEST(GcodeWriter, RestoresModalG1ForFollowingVerbatimLines) {
    // Given a pass followed by a modal (G1) retract "Z5".
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\nX20 Y1\nZ5\nM2\n");
    EXPECT_EQ(verbatim_lines(p).at(3), "Z5");
    const std::string out = write(p);
    // Then a bare G1 precedes it (the output was left in G5).
    EXPECT_NE(out.find("\nG1\nZ5\n"), std::string::npos) << out;
    // Without such a line nothing is added.
    EXPECT_EQ(write(read("G21 G90\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\nX20 Y1\nG0 Z5\nM2\n")).find("\nG1\n"), std::string::npos);
}

// The moves of a program as the reader gives them to the controller model,
// with the path-control mode each runs in.
std::vector<tpsmooth::feed::Move> moves_of(const std::string& text) {
    std::vector<tpsmooth::feed::Move> moves;
    ReadOptions o;
    o.on_move = [&moves](const tpsmooth::feed::Move& m) { moves.push_back(m); };
    read(text, o);
    return moves;
}

// The first move read whose end is `at`.
tpsmooth::feed::Move move_ending_at(const std::vector<tpsmooth::feed::Move>& moves, const Vec3& at) {
    for (const auto& m : moves)
        if ((m.end - at).norm() < 1e-9 && m.kind == tpsmooth::feed::MoveKind::line) return m;
    ADD_FAILURE() << "no line ends at " << at.transpose();
    return {};
}

TEST(GcodeWriter, AWrapIsRoundedDownToAMicrometresDecimals) {
    // Given an inch program whose pass is wrapped in G64 P0.025 mm (0.000984251968... in).
    const std::string program = "G20 G90\nG0 X0 Y0 Z0.2\nG1 Z-0.04 F12\nG1 X0.4 Y0\nX0.8 Y0.04\nX1.2 Y0\nG0 Z0.2\nM2\n";
    const std::string out = write(read(program), WriteOptions{.gcode_style = GcodeStyle::g1, .chord = 0.001, .blend = 0.025});
    // Then the wrap has 7 decimals, rounded down: within the 0.025 mm counted for it.
    const std::smatch m = [&] {
        std::smatch found;
        std::regex_search(out, found, std::regex("G64 P([0-9.]+) Q0\n"));
        return found;
    }();
    ASSERT_FALSE(m.empty()) << out;
    EXPECT_EQ(m[1].str(), "0.0009842") << out;
    EXPECT_LE(std::stod(m[1].str()) * 25.4, 0.025);
}

TEST(GcodeWriter, FeedMovesBesideAWrappedPassRunInItsWrap) {
    // Given a plunge, a comment and a zero-length move with a feed before a
    // pass, and a retract after it, in plain G64 (no bound), the pass
    // rewritten in G64 P0.005 Q0.
    const std::string program = "G21 G90\nG64\nG0 X0 Y0 Z5\nG1 Z-1 F300\n(cut)\nG1 X0 Y0 F1200\nG1 X10 Y0\nX20 Y1\n"
                                "X30 Y0\nG1 Z5\nG0 Z10\nM2\n";
    const WriteOptions wrap{.gcode_style = GcodeStyle::g1, .chord = 0.001, .blend = 0.005};
    const std::string out = write(read(program), wrap);
    // Then the plunge is read back in the pass's wrap (a parabolic blend into
    // the pass takes the plunge's tolerance), with no stop before the pass;
    // the retract, whose own mode has no bound, stays in it.
    const auto moves = moves_of(out);
    const auto plunge = move_ending_at(moves, Vec3(0, 0, -1));
    EXPECT_EQ(plunge.mode, tpsmooth::feed::PathMode::blend);
    EXPECT_DOUBLE_EQ(plunge.p, 0.005) << out;
    EXPECT_DOUBLE_EQ(plunge.q, 0.0) << out;
    EXPECT_DOUBLE_EQ(move_ending_at(moves, Vec3(30, 0, -1)).p, 0.005) << out;
    EXPECT_DOUBLE_EQ(move_ending_at(moves, Vec3(30, 0, 5)).p, 0.0) << out;
    EXPECT_EQ(out.find("G4"), std::string::npos) << out;
    EXPECT_NE(out.find("G64 P0.005 Q0\nG1 Z-1 F300\n(cut)\nG1 X0 Y0 F1200\n"), std::string::npos) << out;

    // Where the program's own mode is narrower than the wrap, the retract runs
    // in the wrap too and the own mode comes back after it.
    std::string narrow = program;
    narrow.replace(narrow.find("G64\n"), 4, "G64 P0.001\n");
    const std::string out_narrow = write(read(narrow), wrap);
    const auto narrow_moves = moves_of(out_narrow);
    EXPECT_DOUBLE_EQ(move_ending_at(narrow_moves, Vec3(30, 0, 5)).p, 0.005) << out_narrow;
    EXPECT_NE(out_narrow.find("G1 Z5\nG64 P0.001\nG0 Z10\n"), std::string::npos) << out_narrow;

    // A plunge that sets more than motion (S1000) is not moved into the wrap:
    // the stop before the pass stays.
    std::string spindle = program;
    spindle.replace(spindle.find("G1 Z-1 F300"), 11, "G1 Z-1 F300 S1000");
    const std::string out_spindle = write(read(spindle), wrap);
    EXPECT_DOUBLE_EQ(move_ending_at(moves_of(out_spindle), Vec3(0, 0, -1)).p, 0.0) << out_spindle;
    EXPECT_NE(out_spindle.find("G4 P0\n"), std::string::npos) << out_spindle;
}

TEST(GcodeWriter, APlungeIntoAPassKeptInGPQRunsInItsPWithoutMerging) {
    // Given a pass copied as programmed in G64 P0.04 Q0.02.
    Program p = read("G21 G90\nG64 P0.01\nG0 X0 Y0 Z5\nG1 Z-1 F300\nG1 X10 Y0 F1200\nX20 Y1\nX30 Y0\nG0 Z10\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    p.passes[0].write_source = true;
    p.passes[0].source_blend = tpsmooth::feed::BlendTolerance{0.04, 0.02};
    const std::string out = write(p, WriteOptions{.gcode_style = GcodeStyle::g1});
    // Then the plunge runs in P0.04 Q0 (canon merges none of it into the
    // pass), the pass in P0.04 Q0.02.
    const auto moves = moves_of(out);
    const auto plunge = move_ending_at(moves, Vec3(0, 0, -1));
    EXPECT_DOUBLE_EQ(plunge.p, 0.04) << out;
    EXPECT_DOUBLE_EQ(plunge.q, 0.0) << out;
    const auto first = move_ending_at(moves, Vec3(10, 0, -1));
    EXPECT_DOUBLE_EQ(first.p, 0.04) << out;
    EXPECT_DOUBLE_EQ(first.q, 0.02) << out;
    EXPECT_NE(out.find("G64 P0.04 Q0\nG1 Z-1 F300\nG64 P0.04 Q0.02\nG1 X10 Y0 F1200\n"), std::string::npos) << out;
}

TEST(GcodeWriter, RestoresModalG1ForAFollowingPassCopiedAsItWas) {
    // Given two passes meeting at a corner, the second copied as programmed:
    // its first line moves by the modal G1.
    Program p = read("G21 G90\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\nX20 Y1\nX20 Y11\nX21 Y20\nM2\n");
    ASSERT_EQ(p.passes.size(), 2u);
    ASSERT_EQ(p.passes[1].source_lines.front(), "X20 Y11");
    p.passes[1].write_source = true;
    // Then after the first, written as G5, a bare G1 restores the mode, and
    // the output reads back to the same moves.
    const std::string out = write(p, WriteOptions{.gcode_style = GcodeStyle::g5});
    const std::size_t bare = out.find("\nG1\n"), copied = out.find("\nX20 Y11\n");
    ASSERT_NE(copied, std::string::npos) << out;
    EXPECT_LT(bare, copied) << out;
    const Program b = read(out);
    ASSERT_EQ(b.passes.size(), 2u) << out;
    EXPECT_LT((b.passes[1].path.back() - Vec3(21, 20, 0)).norm(), 1e-9);
}

TEST(GcodeWriter, WritesTheModalArcIntoAFollowingPassCopiedAsItWas) {
    // Given two passes of G2 arcs meeting at a corner, the second opening
    // with a line that moves by the modal G2: the first keeps its own lines
    // (no bare word restores an arc's mode, so it may not be rewritten).
    const Program adjacent = read("G21 G90\nG0 X0 Y0 Z0\nG2 X10 Y0 R20 F100\nX20 Y0 R20\nX20 Y-10 R20\nM2\n");
    ASSERT_EQ(adjacent.passes.size(), 2u);
    ASSERT_TRUE(adjacent.passes[0].keep_reason);
    EXPECT_NE(adjacent.passes[0].keep_reason->find("line 5"), std::string::npos);
    // Given such passes with a line between them (the first pass was
    // written before the second's first line was read), the second copied
    // as programmed.
    Program p = read("G21 G90\nG0 X0 Y0 Z0\nG2 X10 Y0 R20 F100\nX20 Y0 R20\nM8\nX20 Y-10 R20\nX10 Y-20 R20\nM2\n");
    ASSERT_EQ(p.passes.size(), 2u);
    ASSERT_FALSE(p.passes[0].keep_reason);
    ASSERT_EQ(p.passes[1].source_lines.front(), "X20 Y-10 R20");
    p.passes[1].write_source = true;
    // Then after the first, written as G1, the copied line carries its G2,
    // and the output reads back to the same arcs.
    const std::string out = write(p, WriteOptions{.gcode_style = GcodeStyle::g1, .chord = 0.001});
    EXPECT_NE(out.find("\nM8\nG2 X20 Y-10 R20\nX10 Y-20 R20\n"), std::string::npos) << out;
    const Program b = read(out);
    ASSERT_EQ(b.passes.size(), 2u) << out;
    ASSERT_EQ(b.passes[1].moves.size(), 2u);
    EXPECT_EQ(b.passes[1].moves[0].kind, tpsmooth::feed::MoveKind::arc);
    EXPECT_LT((b.passes[1].path.back() - Vec3(10, -20, 0)).norm(), 1e-9);
    // After a line number the word comes after it.
    Program q = read("G21 G90\nG0 X0 Y0 Z0\nG2 X10 Y0 R20 F100\nX20 Y0 R20\nM8\nN7 X20 Y-10 R20\nX10 Y-20 R20\nM2\n");
    ASSERT_EQ(q.passes.size(), 2u);
    q.passes[1].write_source = true;
    const std::string numbered = write(q, WriteOptions{.gcode_style = GcodeStyle::g1, .chord = 0.001});
    EXPECT_NE(numbered.find("\nN7 G2 X20 Y-10 R20\n"), std::string::npos) << numbered;
}

TEST(GcodeWriter, ProgramWithoutItemsGetsHeaderFeedAndFooter) {
    Program p;
    p.passes.push_back(Pass{BSpline::line(Vec3(0, 0, 0), Vec3(10, 0, 0))});
    const std::string out = write(p);
    EXPECT_EQ(out, "(tpsmooth: 1 passes, mm)\nG21 G90 G17 G94\nF1000\nG0 X0 Y0\nG1 X10 Y0\nM2\n");
}

TEST(GcodeWriter, G52StyleWritesUniformSplinesAsOneBlock) {
    const Program p = read("G21 G90\nG0 X0 Y0 Z0\nF100\nG5.2 X1 Y1 P1 L4\nX2 Y0 P1\nX3 Y1 P1\nX4 Y0 P1\nG5.3\nM2\n");
    const std::string out = write(p, WriteOptions{.gcode_style = GcodeStyle::g5_2});
    EXPECT_NE(out.find("G5.2 X1 Y1 P1 L4\nX2 Y0 P1\nX3 Y1 P1\nX4 Y0 P1\nG5.3\n"), std::string::npos) << out;
    const Program b = read(out);
    EXPECT_EQ(b.passes[0].path.knots(), p.passes[0].path.knots());
    EXPECT_EQ(b.passes[0].path.control_points(), p.passes[0].path.control_points());
}

TEST(GcodeWriter, NumbersAreFixedPointWithoutExponent) {
    using tpsmooth::io::detail::format_number;
    EXPECT_EQ(format_number(1e-12, 10), "0");
    EXPECT_EQ(format_number(-1e-12, 10), "0");
    EXPECT_EQ(format_number(1.5e-7, 10), "0.00000015");
    EXPECT_EQ(format_number(12.5, 10), "12.5");
    EXPECT_EQ(format_number(-3, 10), "-3");
}

// ---- Bad input -----------------------------------------------------------

TEST(GcodeBadInput, MessagesNameTheProblemAndPosition) {
    expect_error("", "t.ngc:1:1: error: empty file, expected G-code");
    expect_error("G21\nG0 Xnan Y0\n", "t.ngc:2:4: error: number of X is not finite (nan), expected a finite decimal number");
    expect_error("G21\nG0 X-inf\n", "t.ngc:2:4: error: number of X is not finite (inf), expected a finite decimal number");
    expect_error("G21\nG0 X Y1\n", "t.ngc:2:4: error: missing number after X, expected a number such as X1.5");
    expect_error("G0 X1e5\n", "t.ngc:1:4: error: exponent notation in X1e..., expected a plain decimal number");
    expect_error("G21\nG7 X0 Y0\n",
                 "t.ngc:2:1: error: unsupported G-code word G7 (lathe diameter mode), expected one of G0 G1 G2 G3 G5 G5.1 "
                 "G5.2 G5.3 G33 G33.1 G38.2-G38.5 G73 G74 G76 G81-G89 or a non-motion word (G4 G8 G10 G17 G18 G19 G20 "
                 "G21 G28 G28.1 G30 G30.1 G40 G41 G41.1 G42 G42.1 G43 G43.1 G43.2 G49 G52 G53 G54-G59.3 G61 G61.1 G64 "
                 "G80 G90 G91 G90.1 G91.1 G92 G92.1 G92.2 G92.3 G93 G94 G95 G96 G97 G98 G99)");
    expect_error("G21\n  G12.5 X1\n",
                 "t.ngc:2:3: error: unknown G-code word G12.5, expected one of G0 G1 G2 G3 G5 G5.1 G5.2 G5.3 G33 G33.1 "
                 "G38.2-G38.5 G73 G74 G76 G81-G89 or a non-motion word (G4 G8 G10 G17 G18 G19 G20 G21 G28 G28.1 G30 "
                 "G30.1 G40 G41 G41.1 G42 G42.1 G43 G43.1 G43.2 G49 G52 G53 G54-G59.3 G61 G61.1 G64 G80 G90 G91 G90.1 "
                 "G91.1 G92 G92.1 G92.2 G92.3 G93 G94 G95 G96 G97 G98 G99)");
    expect_error("o100 sub\n", "t.ngc:1:1: error: o100 sub not closed, expected o100 endsub after it");
    expect_error("G0 X[1+]\n", "t.ngc:1:8: error: missing number in an expression, expected a number, [expression], "
                               "#parameter or function");
    expect_error("G0 X#<nowhere>\n", "t.ngc:1:5: error: named parameter #<nowhere> is not defined, expected it set "
                                     "before it is read");
    expect_error("G1 X1 F100 (open\n", "t.ngc:1:12: error: unclosed comment '(', expected ')' on the same line");
    expect_error("X1 Y1\n", "t.ngc:1:1: error: axis words without a motion mode, expected G0, G1, G2, G3 or G5 first");
}

TEST(GcodeBadInput, ArcRadiusMismatch) {
    // r1 = 10.015, r2 = 9.985: |r1 - r2| = 0.03 mm > 0.0283 mm and 0.3 % > 0.1 %:
    // LinuxCNC 2.9's rs274 rejects this very line (checked by hand).
    expect_error("G21 G90\nG0 X0 Y0 Z0\nG2 X20 Y0 I10.015 J0 F100\n",
                 "t.ngc:3:1: error: radius to end of arc differs from radius to start (G2: r1=10.0150 r2=9.9850 mm), "
                 "expected a difference within LinuxCNC's tolerance 0.0283 mm or 0.1%");
    // 0.08 mm on r = 100 is 0.04 %: accepted, as rs274 accepts it.
    EXPECT_EQ(read("G21 G90\nG0 X0 Y0 Z0\nG2 X200 Y0 I100.04 J0 F100\nM2\n").passes.size(), 1u);
}

TEST(GcodeBadInput, MissingCoordinates) {
    expect_error("G21\nG0 X0 Y0 Z0\nG2 X10 Y0 F100\n",
                 "t.ngc:3:1: error: missing arc centre for G2: none of I J R given, expected I and J (centre) or R (radius)");
    expect_error("G21\nG0 X0 Y0 Z0\nG5 X10 Y0 I1 J0 F100\n",
                 "t.ngc:3:1: error: missing P and Q of G5, expected G5 X Y I J P Q (P Q: second control point offset "
                 "from the end)");
    // A G5 without I J after a G5 whose P is a probe result: its first control point is not known here.
    expect_error("G21\nG0 X0 Y0 Z0\nG5 X5 Y0 I1 J0 P[#5061] Q0 F100\nG5 X10 Y0 P-1 Q0\n",
                 "t.ngc:4:1: error: G5 without I J after a G5 or G87 whose offsets are known only when the program "
                 "runs, expected G5 X Y I J P Q");
    // Fuzz finding (timeout): a helix of 104094 turns would take 3.5 M pieces.
    // 10 mm radius: 0.3 * 2 pi * 104094 * (10 / 1e-4)^(1/4) = 3489208.
    expect_error("G21\nG0 X0 Y0 Z0\nG3 J10 P104094 F100\n",
                 "t.ngc:3:1: error: arc of radius 10 mm over 104094 turn(s) needs at least 3489208 cubic pieces within "
                 "0.0001 mm, expected at most 16384 (split it into shorter arcs)");
    expect_error("G21 F100\nG0 X0 Y0 Z0\nG5.2 X1 Y1 P1 L4\nX2 P1\nG5.3\n",
                 "t.ngc:4:1: error: NURBS control point with only X, expected both X and Y");
    expect_error("G21 F100\nG0 X0 Y0 Z0\nG5.2 X1 Y1 P1 L4\nX2 Y2 P1\n",
                 "t.ngc:3:1: error: G5.2 NURBS block not closed, expected G5.3 after its control points");
    expect_error("G21\nG18\nG0 X0 Y0 Z0\nG2 X10 Z0 I5 J0 F100\n",
                 "t.ngc:4:14: error: J word with G2 in the XZ plane (G18), expected K and I");
    expect_error("G21\nG19\nG0 X0 Y0 Z0\nG2 Y10 Z0 F100\n",
                 "t.ngc:4:1: error: missing arc centre for G2: none of J K R given, expected J and K (centre) or R "
                 "(radius)");
}

// LinuxCNC refuses these programs (tests/io/rs274_test.cpp runs its
// interpreter on the same texts): the feed rate is 0 until the first F word,
// and no F or S word may be negative.
TEST(GcodeBadInput, FeedRatesTheControllerRefuses) {
    expect_error("G21 G90\nG0 X0 Y0\nG1 X10 Y0\nM2\n",
                 "t.ngc:3:1: error: feed move before any F word (a zero feed rate), expected a positive F word first");
    expect_error("G21 G90\nG0 X0 Y0\nF0\nM3 S1000\nG2 X10 Y0 I5 J0\nM2\n",
                 "t.ngc:5:1: error: feed move with a zero feed rate (F0 on line 3), expected a positive F word first");
    // RS274NGC zeroes the rate on every G94 or G95, changed or not; an F word
    // on the same line comes after it.
    expect_error("G21 G90 F600\nG0 X0 Y0\nG94\nG1 X10 Y0\nM2\n",
                 "t.ngc:4:1: error: feed move with a zero feed rate (G94 on line 3 sets it to 0), expected a positive F "
                 "word first");
    expect_error("G21 G90 F600\nG95 G1 X10 Y0\nM2\n",
                 "t.ngc:2:5: error: feed move with a zero feed rate (G95 on line 2 sets it to 0), expected a positive F "
                 "word first");
    EXPECT_EQ(read("G21 G90 F600\nG0 X0 Y0\nG94 F300\nG1 X10 Y0\nM2\n").passes.size(), 1u);
    expect_error("G21 G90 F0\nG0 X0 Y0\nG5.2 X1 Y1 P1 L3\nX2 Y0 P1\nG5.3\nM2\n",
                 "t.ngc:3:1: error: feed move with a zero feed rate (F0 on line 1), expected a positive F word first");
    expect_error("G21 G90\nG0 X0 Y0\nG1 X10 Y0 F-600\nM2\n",
                 "t.ngc:3:11: error: negative feed rate word F-600, expected a feed rate >= 0");
    expect_error("G21 G90\nS-1000 M3\nM2\n", "t.ngc:2:1: error: negative spindle speed word S-1000, expected a spindle speed >= 0");
    // Only a feed move needs a rate: rapids, and an F0 replaced before the
    // first feed move, are fine.
    EXPECT_EQ(read("G21 G90 F0\nG0 X0 Y0\nG0 X5 Y5 Z1\nF600\nG1 X10 Y0\nM2\n").passes.size(), 1u);
    EXPECT_EQ(read("G21 G90\nG0 X0 Y0\nG0 X5 Y5\nM2\n").passes.size(), 0u);
}

// Two codes of one modal group on a line: RS274NGC stops there (so does
// rs274: Rs274.ModalGroupConflictsTpsmoothRefusesAreRefusedByRs274), and
// reading one of them would silently pick units, plane or distance mode.
TEST(GcodeBadInput, TwoCodesOfOneModalGroupOnALine) {
    const std::pair<const char*, const char*> cases[] = {
        {"G20 G21", "t.ngc:2:5: error: G20 and G21 on one line, both of modal group 6 (units), expected at most one"},
        {"G17 G18", "t.ngc:2:5: error: G17 and G18 on one line, both of modal group 2 (plane selection), expected at most one"},
        {"G90 G91", "t.ngc:2:5: error: G90 and G91 on one line, both of modal group 3 (distance mode), expected at most one"},
        {"G90.1 G91.1", "t.ngc:2:7: error: G90.1 and G91.1 on one line, both of modal group 4 (arc distance mode), "
                        "expected at most one"},
        {"G28 G53 G0 X0", "t.ngc:2:5: error: G28 and G53 on one line, both of modal group 0 (non-modal), expected at most one"},
        {"G61 G64", "t.ngc:2:5: error: G61 and G64 on one line, both of modal group 13 (path control mode), expected at most one"},
        {"G54 G59.3", "t.ngc:2:5: error: G54 and G59.3 on one line, both of modal group 12 (coordinate system), expected at "
                      "most one"},
        {"G17 G17", "t.ngc:2:5: error: G17 twice on one line, expected it once"},
        {"S1000 M3 M5", "t.ngc:2:10: error: M3 and M5 on one line, both of modal group 7 (spindle), expected at most one"},
        {"M7 M8", "t.ngc:2:4: error: M7 and M8 on one line, both of modal group 8 (coolant), expected at most one"},
        {"M0 M1", "t.ngc:2:4: error: M0 and M1 on one line, both of modal group 4 (stopping), expected at most one"},
        {"M6 T1 M61 Q1", "t.ngc:2:7: error: M6 and M61 on one line, both of modal group 6 (tool change), expected at most one"},
        {"M48 M49", "t.ngc:2:5: error: M48 and M49 on one line, both of modal group 9 (override switches), expected at most one"},
        {"M9 M9", "t.ngc:2:4: error: M9 twice on one line, expected it once"},
    };
    for (const auto& [line, what] : cases) expect_error(std::string("G21 F600\n") + line + "\nG1 X1 Y1\nM2\n", what);
    // One code of each group is a line RS274NGC runs.
    EXPECT_EQ(read("G21\nG17 G21 G90 G90.1 G94 G40 G49 G54 G64 G97 G98 M5 M9 M48 F600\nG1 X1 Y1\nM2\n").passes.size(), 1u);
}

// Words tpsmooth would only copy but LinuxCNC stops on (rs274 refuses the
// same lines: Rs274.WordsWithoutAUseTpsmoothRefusesAreRefusedByRs274).
TEST(GcodeBadInput, WordsTheControllerHasNoUseFor) {
    const std::pair<const char*, const char*> cases[] = {
        {"G49 H1", "t.ngc:2:5: error: H word without G43 or G43.2, expected H (the tool length offset's tool) only beside "
                   "them"},
        {"M6 T1 H1", "t.ngc:2:7: error: H word without G43 or G43.2, expected H (the tool length offset's tool) only "
                     "beside them"},
        {"G97 S100 D2000", "t.ngc:2:10: error: D word without G41, G42 or G96, expected D (a tool or the maximum spindle "
                           "speed) only beside them"},
        {"G64 P0.1 L2", "t.ngc:2:10: error: L word without G5.2, G10, a canned cycle or M66, expected L only with them"},
        {"G4", "t.ngc:2:1: error: G4 without P, expected G4 P<seconds>"},
        {"G4 P-1", "t.ngc:2:4: error: dwell P-1 with G4, expected P >= 0 seconds"},
        {"T-1", "t.ngc:2:1: error: tool T-1, expected a whole tool number >= 0"},
        {"T1.5 M6", "t.ngc:2:1: error: tool T1.5, expected a whole tool number >= 0"},
    };
    for (const auto& [line, what] : cases) expect_error(std::string("G21 F600\n") + line + "\nG1 X1 Y1\nM2\n", what);
    // Their uses are fine.
    EXPECT_EQ(read("G21 F600\nG43 H1\nG96 S100 D2000\nM66 P0 L3 Q5\nG4 P0.5\nT0 M6\nG0 Z1\nG1 X1 Y1\nM2\n").passes.size(),
              1u);
}

// G53 moves in machine coordinates, absolute only: rs274 stops on it in G91
// ("Cannot use g53 incremental"; Rs274.G53InG91AndTheStoreAndOffsetCodes).
// The distance mode set on the same line counts, as it runs first.
TEST(GcodeBadInput, G53InIncrementalModeIsAnError) {
    const char* what = "error: G53 in incremental distance mode (G91), expected G90 first (G53 moves to machine coordinates, "
                       "which are absolute)";
    expect_error("G21 F600\nG91 G53 G0 X0\nM2\n", std::string("t.ngc:2:5: ") + what);
    expect_error("G21 F600\nG91\nG0 G53 Z0\nM2\n", std::string("t.ngc:3:4: ") + what);
    EXPECT_EQ(read("G21 F600\nG91\nG90 G53 G0 Z0\nG0 X0 Y0 Z1\nG1 X1 Y1\nM2\n").passes.size(), 1u);
}

// G28.1 / G30.1 (store a home position) move nothing and change no reading
// of coordinates: copied. G43.2 (an added tool length offset from the tool
// table) moves the program's Z by a length not known here: the moves after
// it are copied until a Z is programmed.
TEST(Gcode, StoreAndOffsetCodesAreCopied) {
    const Program p = read("G21 G90 F600\nG0 X0 Y0\nG28.1\nG30.1\nG43.2 H1\nG1 X10 Y0\nG0 Z1\nG1 X20 Y1\nX30 Y3\nM2\n");
    EXPECT_EQ(verbatim_lines(p), (std::vector<std::string>{"G21 G90 F600", "G0 X0 Y0", "G28.1", "G30.1", "G43.2 H1",
                                                           "G1 X10 Y0", "G0 Z1", "<pass 0>", "M2"}));
}

// A weighted (rational) G5.2 block is not a polynomial spline: copied as it
// is, and the position after it is its last control point.
TEST(Gcode, RationalNurbsIsCopiedAndFollowed) {
    const Program p = read("G21\nG0 X0 Y0 Z0\nF100\nG5.2 X1 Y1 P1 L4\nX2 Y0 P0.5\nX3 Y1 P1\nX4 Y0 P1\nG5.3\nG1 X10 Y0\nX20 Y1\nM2\n");
    EXPECT_EQ(verbatim_lines(p), (std::vector<std::string>{"G21", "G0 X0 Y0 Z0", "F100", "G5.2 X1 Y1 P1 L4", "X2 Y0 P0.5",
                                                           "X3 Y1 P1", "X4 Y0 P1", "G5.3", "<pass 0>", "M2"}));
    ASSERT_EQ(p.passes.size(), 1u);
    EXPECT_LT((p.passes[0].path.front() - Vec3(4, 0, 0)).norm(), 1e-12);
}

TEST(GcodeBadInput, CliExitsWithStatus2AndWritesNothing) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("tpsmooth-gcode-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    {
        std::ofstream(dir / "bad.ngc") << "G21\nG0 X0 Y0 Z0\nG7 X1 Y1\nM2\n";
    }
    const auto r = tpsmooth::test::run_cli("convert bad.ngc out.ngc", dir.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("bad.ngc:3:1: error: unsupported G-code word G7 (lathe diameter mode)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.ngc"));
    fs::remove_all(dir);
}

// Found by the gcode fuzz target (tests/fuzz/regressions/gcode): a G or M
// number beyond int (G0314098297) was cast to int, undefined behaviour.
TEST(GcodeBadInput, FuzzFoundCodeBeyondIntIsAnUnknownWord) {
    using tpsmooth::io::detail::code_times_ten;
    EXPECT_EQ(code_times_ten(314098297.0), -1);
    EXPECT_EQ(code_times_ten(-2235961059.0), -1);
    EXPECT_EQ(code_times_ten(5.1), 51);
    try {
        read("G21 G90\nG0314098297 X1\n");
        ADD_FAILURE() << "no ParseError";
    } catch (const ParseError& e) {
        EXPECT_EQ(tpsmooth::test::located(e).rfind("t.ngc:2:1: error: unknown G-code word G314098297, expected one of", 0), 0u)
            << e.what();
    }
}

// Found by the gcode fuzz target: a G1 pass read in the G19 plane was written
// as G5, which LinuxCNC (and our reader) accept in G17 only.
TEST(Gcode, FuzzFoundPassInAnotherPlaneIsWrittenInG17AndThePlaneRestored) {
    const Program a = read("G19 G91\nG0 X1 Y1 Z0\nG1 X1 Y0 F10\nX1 Y0.1\nM2\n");
    ASSERT_EQ(a.passes.size(), 1u);
    const std::string out = write(a);
    const Program b = read(out);
    ASSERT_EQ(b.passes.size(), 1u);
    EXPECT_NE(out.find("G90\nG17\nG5 "), std::string::npos) << out;
    EXPECT_NE(out.find("\nG19\nG91\n"), std::string::npos) << out;
    EXPECT_LE(max_control_point_difference(a.passes[0].path, b.passes[0].path), g5_rounding_mm + 1e-12);
}

// Found by the gcode fuzz target: X61895542145 read, and writing the 3-D pass
// as G1 within 0.001 mm took minutes (millions of points).
TEST(GcodeBadInput, FuzzFoundCoordinateBeyondMaxCoordinateIsAnError) {
    expect_error("G21\nG1 X61895542145 F100\n",
                 "t.ngc:2:4: error: number of X is 61895542145, expected at most 1e+06 in magnitude");
    expect_error("G21\nG2 X0 Y0 I-1000000.5 J0 F100\n",
                 "t.ngc:2:10: error: number of I is -1000000.5, expected at most 1e+06 in magnitude");
    EXPECT_EQ(read("G21 G90\nG0 X0 Y0 Z0\nG1 X1000000 Y-1000000 F100\nM2\n").passes.size(), 1u);
    // Each number within the bound, the position beyond it: 2 x 600 000 mm in
    // G91, and 50 000 inch = 1 270 000 mm.
    expect_error("G21 G91\nG1 X600000 F100\nX600000\n",
                 "t.ngc:3:1: error: X position 1.2e+06 mm (sum of G91 moves), expected at most 1e+06 mm in magnitude");
    expect_error("G20 G90\nG1 Y50000 F100\n", "t.ngc:2:4: error: Y position 1.27e+06 mm, expected at most 1e+06 mm in magnitude");
    // Found by the gcode fuzz target: the end points in range, the circle
    // not: a full turn of radius 34 118 in = 866 597 mm around X = -866 343 mm
    // reaches X = -1.73e6 mm (a little beyond: cubic control points).
    try {
        read("G20 G90\nG0 X10 Y0 Z0\nG2 X10 Y0 Z-2 I-34118 F10\nM1\n");
        ADD_FAILURE() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(tpsmooth::test::located(e).rfind("t.ngc:3:1: error: arc reaches a coordinate of 1.73", 0), 0u) << e.what();
    }
    // G5 from X = 500 000 with I = 900 000: its first control point is at 1.4e6 mm.
    expect_error("G21 G90\nG0 X500000 Y0\nG5 X500001 Y0 I900000 J0 P-900000 Q0 F100\n",
                 "t.ngc:3:1: error: spline reaches a coordinate of 1.4e+06 mm, expected at most 1e+06 mm in magnitude");
}

// Found by the gcode fuzz target in CI: "G1 X12 I8 Z-1.1" read, the I word
// became a line of its own in the rewrite and the pass split there. RS274NGC
// rejects I/J/K beside G0/G1, and P/Q/R when no other code on the line takes
// them; so do we. With G64 on the line, its P is kept.
TEST(GcodeBadInput, FuzzFoundArcWordsBesideG1AreAnError) {
    expect_error("G21 G90\nG0 X0 Y0\nG1 X12 I8 Z-1.1 F100\n",
                 "t.ngc:3:8: error: I word with G1, expected it only with G2, G3, G5, G5.1 or a G-code that takes it");
    expect_error("G21 G90\nG0 X0 Y0\nG1 X1 F100\nX17 Y8 P-0.5 Q-0.1\n",
                 "t.ngc:4:8: error: P word with G1, expected it only with G2, G3, G5, G5.1 or a G-code that takes it");
    expect_error("G21 G90\nG0 X0 Y0 K2\n",
                 "t.ngc:2:10: error: K word with G0, expected it only with G2, G3, G5, G5.1 or a G-code that takes it");
    EXPECT_EQ(read("G21 G90\nG0 X0 Y0 Z0\nG64 P0.01 G1 X10 Y0 F100\nX20 Y1\nM2\n").passes.size(), 1u);
}

// Found by the gcode fuzz target: passes split at a corner of the G1 chords
// (31 degrees here, break angle 30) were written as G5 chains whose tangents
// meet at less than 30 degrees, so the reread merged them. The writer now
// puts its pass break comment between passes that meet.
TEST(GcodeWriter, FuzzFoundPassesSplitAtACornerStaySplitWhenReadBack) {
    // The chords after the corner turn on by 10 degrees each, so the
    // interpolating spline leaves the corner at less than their 31 degrees.
    const double deg = std::numbers::pi / 180.0;
    std::string text = "G21 G90 G17\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\n(a comment)\n";
    Vec3 at(10, 0, 0);
    for (const double a : {31.0, 41.0, 51.0}) {
        at += Vec3(std::cos(a * deg), std::sin(a * deg), 0);
        text += fmt::format("X{:.6f} Y{:.6f}\n", at.x(), at.y());
    }
    text += "M2\n";
    const Program p = read(text);
    ASSERT_EQ(p.passes.size(), 2u);
    const std::string out = write(p);
    EXPECT_NE(out.find("\n(a comment)\n(tpsmooth: pass break)\nG5 "), std::string::npos) << out;
    const Program back = read(out);
    EXPECT_EQ(back.passes.size(), 2u) << out;
    EXPECT_EQ(verbatim_lines(back), verbatim_lines(p));
    EXPECT_EQ(write(back), out);
    // Without the break line the written tangents merge the passes: the
    // reason for it (if this fails, the case no longer exercises the fix).
    std::string bare = out;
    bare.erase(bare.find("(tpsmooth: pass break)\n"), 23);
    EXPECT_EQ(read(bare).passes.size(), 1u) << bare;
    // A pass after a line that ends passes anyway gets no break line.
    EXPECT_EQ(write(read("G21 G90 G17\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\nG0 Z5\nG1 X20 Y1\nX30 Y1\nM2\n"))
                  .find("pass break"),
              std::string::npos);
}

TEST(Gcode, PassBreakLineEndsAPassAndIsDropped) {
    const Program p = read("G21 G90 G17\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\n( TPSmooth : Pass Break )\nX20 Y0\nM2\n");
    ASSERT_EQ(p.passes.size(), 2u);
    EXPECT_EQ(p.passes[1].path.front(), Vec3(10, 0, 0));
    EXPECT_EQ(verbatim_lines(p), (std::vector<std::string>{"G21 G90 G17", "G0 X0 Y0 Z0", "<pass 0>", "<pass 1>", "M2"}));
    // Any other comment there is absorbed by the pass.
    EXPECT_EQ(read("G21 G90 G17\nG0 X0 Y0 Z0\nG1 X10 Y0 F100\n(tpsmooth: pass)\nX20 Y0\nM2\n").passes.size(), 1u);
}

// LinuxCNC 2.9 runs a straight G5 (collinear control points) off the path:
// measured, a G5 from X70 Y5 to X60 Y10 ran on past X-60 Y70 and never
// ended. A straight piece of a pass (a G1 move inside a G5 pass) is
// written as G1 in the G5 style.
TEST(GcodeWriter, StraightPiecesOfASplinePassAreG1) {
    const Program p = read("G21 G90 G17\nG0 X0 Y0 Z0\nG5 X10 Y0 I3 J-1 P-3 Q-1 F600\nG1 X20 Y0\n"
                           "G5 X30 Y2 I3 J0 P-3 Q0\nM2\n");
    ASSERT_EQ(p.passes.size(), 1u);
    const std::string out = write(p, WriteOptions{.gcode_style = GcodeStyle::g5});
    EXPECT_NE(out.find("\nG1 X20 Y0\nG5 X30 Y2 "), std::string::npos) << out;
    const Program back = read(out);
    ASSERT_EQ(back.passes.size(), 1u);
    EXPECT_LT(max_control_point_difference(p.passes[0].path, back.passes[0].path), 1e-9);
}
