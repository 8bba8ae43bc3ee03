// Every G-code file tpsmooth writes must be accepted by LinuxCNC's own
// interpreter (rs274 from Debian's linuxcnc-uspace), which must see exactly
// the moves the writer meant, in order.

#include <gtest/gtest.h>

#include "support/distance.hpp"
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "support/rs274.hpp"
#include "support/run_cli.hpp"
#include "io/gcode/lexer.hpp"
#include "tpsmooth/io/gcode.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;
using namespace tpsmooth::io;
namespace fs = std::filesystem;

namespace {

using tpsmooth::test::intended_moves;
using tpsmooth::test::Move;
using tpsmooth::test::rs274;
using tpsmooth::test::Rs274Result;
using tpsmooth::test::run_rs274;

void require_rs274() {
    ASSERT_TRUE(fs::exists(rs274)) << rs274 << " is missing: install Debian's linuxcnc-uspace (make test does: "
                                   << "apt-get install --no-install-recommends linuxcnc-uspace)";
}

std::string written(const Program& p, const WriteOptions& options = {}) {
    std::ostringstream out;
    write_gcode(out, p, options);
    return out.str();
}

// Given a written program, then rs274 accepts it and runs exactly the
// intended moves; the printed end points of straight moves match the text.
void check_accepted(const std::string& program, const std::string& what) {
    const Rs274Result r = run_rs274(program);
    EXPECT_EQ(r.status, 0) << what << ": " << r.err << "\n" << program;
    EXPECT_EQ(r.err, "") << what;
    const std::vector<Move> intended = intended_moves(program);
    EXPECT_EQ(r.moves, intended) << what << "\n" << program;
}

using tpsmooth::test::distance_to;

std::vector<std::string> example_programs() {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(TPSMOOTH_SOURCE_DIR "/examples/programs")) {
        if (e.path().extension() == ".ngc") out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST(Rs274, InterpreterIsInstalled) { require_rs274(); }

TEST(Rs274, BundledExamplesAndTheirRewritesAreAccepted) {
    require_rs274();
    const auto files = example_programs();
    ASSERT_GE(files.size(), 3u);
    for (const std::string& file : files) {
        const std::string text = tpsmooth::test::slurp(file);
        check_accepted(text, file + " (as bundled)");
        const Program p = read_gcode(text, file);
        for (const GcodeStyle style : {GcodeStyle::automatic, GcodeStyle::g1, GcodeStyle::g5, GcodeStyle::g5_2, GcodeStyle::arcs}) {
            check_accepted(written(p, WriteOptions{.gcode_style = style}),
                           file + " style " + std::to_string(static_cast<int>(style)));
        }
    }
}

TEST(Rs274, PlanarPassesBecomeOneNurbsFeedPerSegment) {
    require_rs274();
    const Program p = read_gcode(tpsmooth::test::slurp(TPSMOOTH_SOURCE_DIR "/examples/programs/01_contour_2d.ngc"),
                                 "01_contour_2d.ngc");
    ASSERT_EQ(p.passes.size(), 1u);
    const Rs274Result r = run_rs274(written(p, WriteOptions{.gcode_style = GcodeStyle::g5}));
    ASSERT_EQ(r.status, 0) << r.err;
    std::size_t nurbs = 0;
    for (const Move& m : r.moves) nurbs += m.kind == "NURBS_FEED" && m.points == 4;
    // Straight segments (a two-point G1 run between the arcs) are G1: LinuxCNC
    // runs a straight G5 off the path.
    std::size_t straight = 0;
    for (const tpsmooth::Bezier& b : p.passes[0].path.to_bezier()) {
        const Vec3 d = (b.points.back() - b.points.front()).normalized();
        bool line = true;
        for (const Vec3& q : b.points) line = line && ((q - b.points.front()) - (q - b.points.front()).dot(d) * d).norm() < 1e-9;
        straight += line ? 1 : 0;
    }
    EXPECT_GE(straight, 1u);
    EXPECT_EQ(nurbs + straight, p.passes[0].path.span_count());
    // The retract after the pass starts where the pass ends: rs274's
    // position after the last G5 is the spline's end (4 decimals).
    const auto after = std::find_if(r.moves.begin(), r.moves.end(), [](const Move& m) { return m.kind == "NURBS_FEED"; });
    ASSERT_NE(after, r.moves.end());
    const auto last_nurbs = std::find_if(r.moves.rbegin(), r.moves.rend(), [](const Move& m) { return m.kind == "NURBS_FEED"; });
    const Move& next = *(last_nurbs.base());
    EXPECT_LT((Vec3(next.end.x(), next.end.y(), 0) - Vec3(p.passes[0].path.back().x(), p.passes[0].path.back().y(), 0)).norm(), 1e-3);
}

TEST(Rs274, ThreeDPassesBecomeG1PointsOnTheSpline) {
    require_rs274();
    const Program p = read_gcode(tpsmooth::test::slurp(TPSMOOTH_SOURCE_DIR "/examples/programs/03_raster_3d.ngc"),
                                 "03_raster_3d.ngc");
    ASSERT_GE(p.passes.size(), 4u);
    const Rs274Result r = run_rs274(written(p));
    ASSERT_EQ(r.status, 0) << r.err;
    std::vector<Vec3> feeds;
    for (const Move& m : r.moves) {
        if (m.kind == "STRAIGHT_FEED") feeds.push_back(m.end);
    }
    // Every feed point is on one of the passes (or is the plunge / zero-length
    // positioning move at the start of the raster).
    std::size_t on_pass = 0;
    for (const Vec3& q : feeds) {
        double best = 1e300;
        for (const Pass& pass : p.passes) best = std::min(best, distance_to(pass.path, q));
        on_pass += best < 1e-3;
    }
    EXPECT_GE(on_pass + 2, feeds.size());
    EXPECT_GT(feeds.size(), 84u);  // more points than programmed: the chord refinement added some
}

TEST(Rs274, GeneratedProgramsAreAccepted) {
    require_rs274();
    // Inch, incremental, a modal retract after the pass, G5 continuation, R arcs.
    const std::string inch = "G20 G91 G17\nG0 X1 Y1 Z0.1\nG1 Z-0.2 F20\nG1 X1 Y0 F40\nX1 Y0.1\nX1 Y0.3\nG3 X1 Y1 R1\n"
                             "G1 X1 Y0\nZ0.5\nG90\nG0 X0 Y0\nM2\n";
    const Program a = read_gcode(inch, "inch.ngc");
    ASSERT_GE(a.passes.size(), 1u);
    for (const GcodeStyle style : {GcodeStyle::automatic, GcodeStyle::g1, GcodeStyle::g5_2, GcodeStyle::arcs}) {
        check_accepted(written(a, WriteOptions{.gcode_style = style}), "inch incremental");
    }
    // Programs without G-code state: a 2-D cubic, a 3-D cubic, a degree-5
    // planar spline (G5.2 of order 6) and a polyline.
    Program paths;
    paths.passes.push_back(Pass{BSpline(3, {0, 0, 0, 0, 1, 2, 2, 2, 2}, {{0, 0, 0}, {5, 5, 0}, {10, 0, 0}, {15, 5, 0}, {20, 0, 0}}, 2)});
    paths.passes.push_back(Pass{BSpline(3, {0, 0, 0, 0, 1, 1, 1, 1}, {{0, 10, -1}, {5, 15, -2}, {10, 10, -1}, {15, 15, 0}}, 3)});
    paths.passes.push_back(Pass{BSpline(5, {0, 0, 0, 0, 0, 0, 0.3, 1, 1, 1, 1, 1, 1},
                                        {{0, 20, 0}, {2, 24, 0}, {4, 20, 0}, {6, 24, 0}, {8, 20, 0}, {10, 24, 0}, {12, 20, 0}}, 2)});
    paths.passes.push_back(Pass{BSpline(1, {0, 0, 1, 2, 2}, {{0, 30, 0}, {10, 30, 0}, {10, 40, 0}}, 2)});
    for (const GcodeStyle style : {GcodeStyle::automatic, GcodeStyle::g1, GcodeStyle::g5_2, GcodeStyle::arcs}) {
        check_accepted(written(paths, WriteOptions{.gcode_style = style}), "paths");
    }
}

TEST(Rs274, BadProgramIsRejectedByRs274Too) {
    require_rs274();
    // A check that the harness can fail: the arc tpsmooth rejects, rs274 rejects.
    const Rs274Result r = run_rs274("G21 G90\nG0 X0 Y0 Z0\nG2 X20 Y0 I10.015 J0 F100\nM2\n");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("Radius to end of arc differs from radius to start"), std::string::npos) << r.err;
}

// tpsmooth's feed-rate errors (GcodeBadInput.FeedRatesTheControllerRefuses)
// are LinuxCNC's: each program is refused by its interpreter with its own
// message, and the same program with a positive F is accepted.
TEST(Rs274, FeedRatesTpsmoothRefusesAreRefusedByRs274) {
    require_rs274();
    struct Case {
        std::string bad, good, message;
    };
    const Case cases[] = {
        {"G21 G90\nG0 X0 Y0\nG1 X10 Y0\nM2\n", "G21 G90\nG0 X0 Y0\nG1 X10 Y0 F600\nM2\n",
         "Cannot do g1 with zero feed rate"},
        {"G21 G90\nG0 X0 Y0\nF0\nG2 X10 Y0 I5 J0\nM2\n", "G21 G90\nG0 X0 Y0\nF1\nG2 X10 Y0 I5 J0\nM2\n",
         "zero feed rate"},
        {"G21 G90\nG0 X0 Y0\nG1 X10 Y0 F-600\nM2\n", "G21 G90\nG0 X0 Y0\nG1 X10 Y0 F600\nM2\n",
         "Negative f word used"},
        {"G21 G90\nS-1000 M3\nM2\n", "G21 G90\nS1000 M3\nM2\n", "Negative spindle speed used"},
        {"G21 G90 F600\nG0 X0 Y0\nG94\nG1 X10 Y0\nM2\n", "G21 G90 F600\nG0 X0 Y0\nG94 F300\nG1 X10 Y0\nM2\n",
         "zero feed rate"},
        {"G21 G90 F600\nG95 G1 X10 Y0\nM2\n", "G21 G90 F600\nS1000 M3\nG95 G1 X10 Y0 F0.1\nM2\n",
         "zero feed rate"},
    };
    for (const Case& c : cases) {
        const Rs274Result bad = run_rs274(c.bad);
        EXPECT_NE(bad.status, 0) << c.bad;
        EXPECT_NE(bad.err.find(c.message), std::string::npos) << c.bad << "\n" << bad.err;
        const Rs274Result good = run_rs274(c.good);
        EXPECT_EQ(good.status, 0) << c.good << "\n" << good.err;
    }
}

// The modal-group conflicts of GcodeBadInput.TwoCodesOfOneModalGroupOnALine
// are LinuxCNC's: rs274 stops on each line, and runs one code of each group.
TEST(Rs274, ModalGroupConflictsTpsmoothRefusesAreRefusedByRs274) {
    require_rs274();
    const char* lines[] = {"G20 G21", "G17 G18", "G90 G91", "G90.1 G91.1", "G28 G53 G0 X0", "G61 G64", "G54 G59.3",
                           "G17 G17", "S1000 M3 M5", "M7 M8", "M0 M1", "M6 T1 M61 Q1", "M48 M49", "M9 M9"};
    for (const char* line : lines) {
        const std::string program = std::string("G21 F600\n") + line + "\nG1 X1 Y1\nM2\n";
        const Rs274Result r = run_rs274(program);
        EXPECT_NE(r.status, 0) << program;
        EXPECT_NE(r.err.find(line[0] == 'G' ? "Two g codes used from same modal group" : "Two m codes used from same modal group"),
                  std::string::npos)
            << program << "\n" << r.err;
    }
    const Rs274Result ok = run_rs274("G21\nG17 G21 G90 G90.1 G94 G40 G49 G54 G64 G97 G98 M5 M9 M48 F600\nG1 X1 Y1\nM2\n");
    EXPECT_EQ(ok.status, 0) << ok.err;
}

// The reading of Gcode.SpacesInsideNumbersAreIgnoredAsInRs274ngc is rs274's.
TEST(Rs274, SpacesInsideNumbersAreReadAsRs274ReadsThem) {
    require_rs274();
    const Rs274Result r = run_rs274("G21 G90 F600\nG0 X0 Y0\nG 0 1 X1 0 . 5 Y - 2 F3 00 M 8\nM2\n");
    EXPECT_EQ(r.status, 0) << r.err;
    ASSERT_FALSE(r.moves.empty());
    EXPECT_EQ(r.moves.back(), intended_moves("G21 G90 F600\nG0 X0 Y0\nG1 X10.5 Y-2 F300\nM2\n").back());
}

// The lines of GcodeBadInput.WordsTheControllerHasNoUseFor: rs274 stops on
// each, and runs their uses.
TEST(Rs274, WordsWithoutAUseTpsmoothRefusesAreRefusedByRs274) {
    require_rs274();
    const std::pair<const char*, const char*> lines[] = {
        {"G49 H1", "H word with no G43"},    {"M6 T1 H1", "H word with no G43"},
        {"G97 S100 D2000", "D word with no"}, {"G64 P0.1 L2", "L word with no"},
        {"G4", "Dwell time missing"},         {"G4 P-1", "Dwell time missing"},
        {"T-1", "Negative tool id"},          {"T1.5 M6", "Non integer value"},
    };
    for (const auto& [line, message] : lines) {
        const std::string program = std::string("G21 F600\n") + line + "\nG1 X1 Y1\nM2\n";
        const Rs274Result r = run_rs274(program);
        EXPECT_NE(r.status, 0) << program;
        EXPECT_NE(r.err.find(message), std::string::npos) << program << "\n" << r.err;
    }
    const Rs274Result ok = run_rs274("G21 F600\nG43 H1\nG96 S100 D2000\nM66 P0 L3 Q5\nG4 P0.5\nT0 M6\nG1 X1 Y1\nM2\n");
    EXPECT_EQ(ok.status, 0) << ok.err;
}


// GcodeBadInput.G53InIncrementalModeIsAnError and
// Gcode.StoreAndOffsetCodesAreCopied against rs274.
TEST(Rs274, G53InG91AndTheStoreAndOffsetCodes) {
    require_rs274();
    for (const char* program : {"G21 F600\nG91 G53 G0 X0\nM2\n", "G21 F600\nG91\nG0 G53 Z0\nM2\n"}) {
        const Rs274Result r = run_rs274(program);
        EXPECT_NE(r.status, 0) << program;
        EXPECT_NE(r.err.find("Cannot use g53 incremental"), std::string::npos) << program << "\n" << r.err;
    }
    const Rs274Result ok = run_rs274("G21 G90 F600\nG0 X0 Y0\nG28.1\nG30.1\nG43.2 H1\nG1 X10 Y0\nX20 Y1\nM2\n");
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_EQ(ok.err, "");
}
