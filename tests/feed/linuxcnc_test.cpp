// The LinuxCNC 2.9 planner model against closed forms (trapezoidal motion,
// the segment-per-servo-period cap, the arc's centripetal limit) and against
// times LinuxCNC's own planner measured (tools/linuxcnc's simulator, 400 mm/s,
// 4000 mm/s^2 on every axis, 1 ms servo period).
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/io/gcode_time.hpp"
#include "support/run_cli.hpp"

using namespace tpsmooth;
using namespace tpsmooth::feed;

namespace {

Move line(const Vec3& a, const Vec3& b, double feed_mm_s, PathMode mode = PathMode::blend, double p = 0, double q = 0) {
    Move m;
    m.kind = MoveKind::line;
    m.start = a;
    m.end = b;
    m.feed = feed_mm_s;
    m.mode = mode;
    m.p = p;
    m.q = q;
    return m;
}

Move stop() {
    Move m;
    m.kind = MoveKind::stop;
    return m;
}

// A polyline through `points` at one feed.
std::vector<Move> polyline(const std::vector<Vec3>& points, double feed, PathMode mode = PathMode::blend,
                           double p = 0, double q = 0) {
    std::vector<Move> moves;
    for (std::size_t k = 1; k < points.size(); ++k) moves.push_back(line(points[k - 1], points[k], feed, mode, p, q));
    return moves;
}

// Rest to rest on a line, trapezoidal: accelerating at a1, braking at a2.
double trapezoid(double L, double v, double a1, double a2) { return L / v + v / (2 * a1) + v / (2 * a2); }

// Rest to rest at a over L on tangent segments of length l, cruising at v,
// the last segment being the planner's unfinished tail: LinuxCNC's
// look-ahead keeps half of the tail for a blend that never comes, so braking
// ends at sqrt(a l) where the tail starts, and the tail rises to
// sqrt(1.5 a l) before it stops.
double tail_trapezoid(double L, double l, double v, double a) {
    const double v1 = std::sqrt(a * l), peak = std::sqrt(1.5 * a * l);
    const double up = v * v / (2 * a), down = (v * v - v1 * v1) / (2 * a);
    return v / a + (L - l - up - down) / v + (v - v1) / a + (2 * peak - v1) / a;
}

}  // namespace

TEST(LinuxcncModel, ExactStopLineIsTheTrapezoid) {
    // G61: the full acceleration both ways; LinuxCNC measured 1.025 s.
    const std::vector<Move> moves{line({0, 0, 0}, {100, 0, 0}, 100.0, PathMode::exact_stop)};
    EXPECT_NEAR(linuxcnc_time(moves, {}).motion, trapezoid(100, 100, 4000, 4000), 1e-12);
    EXPECT_NEAR(linuxcnc_time(moves, {}).motion, 1.025, 0.001);
}

TEST(LinuxcncModel, BlendModeEndsOnHalfAcceleration) {
    // G64: the last segment keeps its parabolic term condition, which halves
    // its acceleration; LinuxCNC measured 1.050 s for one line, 1.038 s when
    // it is cut in two collinear halves (the first then accelerates at A).
    const std::vector<Move> one{line({0, 0, 0}, {100, 0, 0}, 100.0)};
    EXPECT_NEAR(linuxcnc_time(one, {}).motion, trapezoid(100, 100, 2000, 2000), 1e-12);
    const auto two = polyline({{0, 0, 0}, {50, 0, 0}, {100, 0, 0}}, 100.0);
    EXPECT_NEAR(linuxcnc_time(two, {}).motion, trapezoid(100, 100, 4000, 2000), 1e-12);
    EXPECT_NEAR(linuxcnc_time(two, {}).motion, 1.038, 0.001);
}

TEST(LinuxcncModel, StopsBetweenMovesMakeEachRestToRest) {
    // M8 between ten 10 mm moves: LinuxCNC measured 1.500 s (1.050 s without).
    std::vector<Move> moves;
    for (int i = 0; i < 10; ++i) {
        moves.push_back(line({10.0 * i, 0, 0}, {10.0 * (i + 1), 0, 0}, 100.0, PathMode::blend, 0.01, 0.01));
        moves.push_back(stop());
    }
    EXPECT_NEAR(linuxcnc_time(moves, {}).motion, 10 * trapezoid(10, 100, 2000, 2000), 1e-12);
    moves.erase(std::remove_if(moves.begin(), moves.end(), [](const Move& m) { return m.kind == MoveKind::stop; }),
                moves.end());
    // G64 P0.01 (Q = P) merges the collinear moves into one line.
    const ControllerTime merged = linuxcnc_time(moves, {});
    EXPECT_EQ(merged.segments, 1u);
    EXPECT_NEAR(merged.motion, trapezoid(100, 100, 2000, 2000), 1e-12);
}

TEST(LinuxcncModel, DwellsAreCountedApart) {
    std::vector<Move> moves{line({0, 0, 0}, {10, 0, 0}, 100.0)};
    Move dwell;
    dwell.kind = MoveKind::dwell;
    dwell.seconds = 0.25;
    moves.push_back(dwell);
    moves.push_back(line({10, 0, 0}, {20, 0, 0}, 100.0));
    const ControllerTime t = linuxcnc_time(moves, {});
    EXPECT_NEAR(t.motion, 2 * trapezoid(10, 100, 2000, 2000), 1e-12);
    EXPECT_DOUBLE_EQ(t.dwell, 0.25);
    EXPECT_NEAR(t.total(), t.motion + 0.25, 1e-15);
}

TEST(LinuxcncModel, ShortSegmentsAreCappedAtOnePerServoPeriod) {
    // 500 collinear 0.1 mm moves (G61: tangent joints run through, no
    // merging): each at most 0.1 mm / (1.02 ms), whatever the feed. LinuxCNC
    // measured 0.537 s.
    std::vector<Vec3> pts;
    for (int i = 0; i <= 500; ++i) pts.emplace_back(0.1 * i, 0, 0);
    const ControllerTime t = linuxcnc_time(polyline(pts, 400.0, PathMode::exact_stop), {});
    const double v = 0.1 / (1.02 * 0.001);
    EXPECT_EQ(t.segments, 500u);
    EXPECT_NEAR(t.motion, tail_trapezoid(50, 0.1, v, 4000), 1e-9);
    EXPECT_NEAR(t.motion, 0.537, 0.0015);
}

TEST(LinuxcncModel, LookAheadWindowLimitsTheSpeed) {
    // 0.5 mm moves, a window of 5 segments behind the unfinished tail, half
    // of which the planner keeps for a blend: the machine must be able to
    // stop within 2.75 mm, so it cruises at sqrt(2 A 2.75 mm) = 148.3 mm/s.
    std::vector<Vec3> pts;
    for (int i = 0; i <= 400; ++i) pts.emplace_back(0.5 * i, 0, 0);
    Machine m;
    m.lookahead = 5;
    const double t = linuxcnc_time(polyline(pts, 400.0, PathMode::exact_stop), m).motion;
    const double cruise = std::sqrt(2 * 4000 * 2.75);
    EXPECT_NEAR(t, 200 / cruise, 0.01 * 200 / cruise);
    m.lookahead = 50;  // 25 mm: 447 mm/s, the feed binds
    EXPECT_NEAR(linuxcnc_time(polyline(pts, 400.0, PathMode::exact_stop), m).motion,
                tail_trapezoid(200, 0.5, 400, 4000), 1e-9);
}

TEST(LinuxcncModel, ArcRunsAtItsCentripetalLimit) {
    // A full circle of radius 10 mm in G61 at F 400 mm/s: sqrt(0.866 A r) =
    // 186.1 mm/s, reached and left at half the acceleration (the arc's
    // tangential share).
    Move arc;
    arc.kind = MoveKind::arc;
    arc.start = {10, 0, 0};
    arc.end = {10, 0, 0};
    arc.center = {0, 0, 0};
    arc.axis = Vec3::UnitZ();
    arc.sweep = 2 * std::numbers::pi;
    arc.feed = 400.0;
    arc.mode = PathMode::exact_stop;
    const double v = std::sqrt(std::sqrt(3.0) / 2 * 4000 * 10);
    const std::vector<Move> moves{arc};
    EXPECT_NEAR(linuxcnc_time(moves, {}).motion, trapezoid(2 * std::numbers::pi * 10, v, 2000, 2000), 1e-9);
}

TEST(LinuxcncModel, G5IsThirtyTwoSegments) {
    // G5 I10 J10 P-10 Q10 X40 Y0 at F24000 in G61: canon sends 32 arcs to
    // motion (its motion log), which LinuxCNC 2.9 runs in 0.306 s.
    Move g5;
    g5.kind = MoveKind::spline;
    g5.start = {0, 0, 0};
    g5.end = {40, 0, 0};
    g5.control_points = {{0, 0, 0}, {10, 10, 0}, {30, 10, 0}, {40, 0, 0}};
    g5.degree = 3;
    g5.feed = 400.0;
    g5.mode = PathMode::exact_stop;
    const std::vector<Move> moves{g5};
    const ControllerTime t = linuxcnc_time(moves, {});
    EXPECT_EQ(t.segments, 32u);
    EXPECT_NEAR(t.motion, 0.306, 0.005 * 0.306);
}

TEST(LinuxcncModel, CornersAgreeWithLinuxcnc) {
    // Measured on LinuxCNC 2.9: a 50 mm square in G64 P0.01 at 100 mm/s,
    // 2.122 s; a 1.15-degree kink between 50 mm moves at 400 mm/s, 0.533 s.
    const auto square = polyline({{0, 0, 0}, {50, 0, 0}, {50, 50, 0}, {0, 50, 0}, {0, 0, 0}}, 100.0,
                                 PathMode::blend, 0.01, 0.01);
    EXPECT_NEAR(linuxcnc_time(square, {}).motion, 2.122, 0.02 * 2.122);
    const auto kink = polyline({{0, 0, 0}, {50, 0, 0}, {100, 1, 0}, {150, 0, 0}}, 400.0, PathMode::blend, 0.01, 0.01);
    EXPECT_NEAR(linuxcnc_time(kink, {}).motion, 0.533, 0.02 * 0.533);
}

namespace {

// Chords of a circle of radius r about `center`, from angle a0 in steps of `step` (rad).
std::vector<Vec3> chords(const Vec3& center, double r, double a0, double step, int n) {
    std::vector<Vec3> pts;
    for (int k = 1; k <= n; ++k)
        pts.push_back(center + r * Vec3(std::cos(a0 + step * k), std::sin(a0 + step * k), 0));
    return pts;
}

}  // namespace

TEST(LinuxcncModel, BlendArcsLeaveTheFullAccelerationToTheLines) {
    // 100 mm lines turning 11 to 28 degrees in G64 P0.05 at 400 mm/s: the
    // lines brake and accelerate at the full 4000 mm/s^2, not the kink's 90 %
    // of it. LinuxCNC measured 1.371 s (1.416 s with the kink's reduction).
    const auto corners = polyline({{0, 0, 0}, {100, 0, 0}, {200, 20, 0}, {300, 0, 0}, {400, 30, 0}}, 400.0,
                                  PathMode::blend, 0.05, 0.05);
    EXPECT_NEAR(linuxcnc_time(corners, {}).motion, 1.371, 0.01 * 1.371);
}

TEST(LinuxcncModel, BlendArcsRunAtHalfTheAcceleration) {
    // 120 chords of 0.5 mm on a 200 mm radius after a 60 mm line, in G64
    // P0.005 Q0 at 400 mm/s, then a stop: blend arcs take in the chords and
    // the machine brakes along them at 2000 mm/s^2, however gentle the turn.
    // LinuxCNC measured 0.476 s (0.415 s at the full acceleration).
    std::vector<Vec3> pts{{0, 0, 0}, {60, 0, 0}};
    const auto arc = chords({60, 200, 0}, 200, -std::numbers::pi / 2, 0.5 / 200, 120);
    pts.insert(pts.end(), arc.begin(), arc.end());
    EXPECT_NEAR(linuxcnc_time(polyline(pts, 400.0, PathMode::blend, 0.005, 0.0), {}).motion, 0.476, 0.01 * 0.476);
}

TEST(LinuxcncModel, ShortMovesSlowDownBeforeALongMove) {
    // A 60 mm line, 45 chords of 2 degrees on a 20 mm radius, a 60 mm line, in
    // G64 P0.005 Q0 at 400 mm/s. The look-ahead walk that the last line
    // starts stops after five segments at their limit, so the chords before
    // keep the speeds of the walks that ended on them: LinuxCNC slows from
    // 263 to 133 mm/s six chords before the line, and measured 0.630 s
    // (0.604 s without the walk's cut-off).
    std::vector<Vec3> pts{{0, 0, 0}, {60, 0, 0}};
    const auto arc = chords({60, 20, 0}, 20, -std::numbers::pi / 2, 2 * std::numbers::pi / 180, 45);
    pts.insert(pts.end(), arc.begin(), arc.end());
    const double a = -std::numbers::pi / 2 + 90 * std::numbers::pi / 180;  // the last chord's angle
    pts.push_back(pts.back() + 60 * Vec3(-std::sin(a), std::cos(a), 0));
    EXPECT_NEAR(linuxcnc_time(polyline(pts, 400.0, PathMode::blend, 0.005, 0.0), {}).motion, 0.630, 0.01 * 0.630);
}

TEST(LinuxcncModel, PerAxisLimitsBindDiagonals) {
    // X and Y at 100 mm/s each: a 45-degree move may go 141.4 mm/s, capped by
    // the path's own 120 mm/s limit.
    Machine m;
    m.axis_velocity = {100, 100, 100};
    m.max_velocity = 120;
    const std::vector<Move> diag{line({0, 0, 0}, {100, 100, 0}, 1000.0, PathMode::exact_stop)};
    const double L = 100 * std::sqrt(2.0);
    // The axes allow 4000 sqrt(2) mm/s^2 along it, and LinuxCNC 2.9 takes
    // that: [TRAJ]'s acceleration does not bind a line (on its simulator a
    // 30 mm line at 45 degrees in G64, the last segment at half its limit,
    // accelerated at 2828 mm/s^2 and ran 0.206 s).
    const double a = 4000 * std::sqrt(2.0);
    EXPECT_NEAR(linuxcnc_time(diag, m).motion, trapezoid(L, 120, a, a), 1e-9);
    const std::vector<Move> along_x{line({0, 0, 0}, {100, 0, 0}, 1000.0, PathMode::exact_stop)};
    EXPECT_NEAR(linuxcnc_time(along_x, m).motion, trapezoid(100, 100, 4000, 4000), 1e-9);
}

TEST(LinuxcncModel, RejectsBadLimits) {
    Machine m;
    m.servo_period = 0;
    EXPECT_THROW(linuxcnc_time(std::vector<Move>{}, m), Error);
}

TEST(MergeDeviation, ChainIsOneLineAsFarAsItsFarthestPoint) {
    // All four points lie within Q = 0.02 of the line from the first to the
    // last: one chain; (1, 0.01) is |1 * 0.004 - 0.01 * 3| / |(3, 0.004)| off it.
    MergeDeviation d(0.02);
    for (const Move& m : polyline({{0, 0, 0}, {1, 0.01, 0}, {2, 0, 0}, {3, 0.004, 0}}, 10.0)) d.add(m);
    EXPECT_NEAR(d.largest(), 0.026 / std::hypot(3.0, 0.004), 1e-15);
    EXPECT_NEAR(blended_deviation_bound(polyline({{0, 0, 0}, {1, 0.01, 0}, {2, 0, 0}, {3, 0.004, 0}}, 10.0), 0.03, 0.02),
                0.03 + 0.026 / std::hypot(3.0, 0.004), 1e-15);
}

TEST(MergeDeviation, PointsBeyondQStartANewChain) {
    // (1, 0.03) is 0.03 from the line (0,0)-(2,0): no chain has an inner point.
    MergeDeviation d(0.02);
    for (const Move& m : polyline({{0, 0, 0}, {1, 0.03, 0}, {2, 0, 0}}, 10.0)) d.add(m);
    EXPECT_EQ(d.largest(), 0.0);
    // A change of feed flushes the chain too.
    MergeDeviation f(0.02);
    f.add(line({0, 0, 0}, {1, 0.01, 0}, 10.0));
    f.add(line({1, 0.01, 0}, {2, 0, 0}, 20.0));
    EXPECT_EQ(f.largest(), 0.0);
}

// An arc of `sweep` rad on radius r about +Z from angle a0, at `feed` mm/s in G64 P Q.
Move arc_at(double r, double a0, double sweep, double feed, double p, double q) {
    Move m;
    m.kind = MoveKind::arc;
    m.start = {r * std::cos(a0), r * std::sin(a0), 0};
    m.end = {r * std::cos(a0 + sweep), r * std::sin(a0 + sweep), 0};
    m.center = Vec3::Zero();
    m.sweep = sweep;
    m.feed = feed;
    m.p = p;
    m.q = q;
    return m;
}

TEST(MergeDeviation, ArcsCanonRunsAsLinesCountQAndTheirBulge) {
    constexpr double deg = std::numbers::pi / 180;
    // A quarter circle of radius 1: its chord is 0.29 mm off, beyond Q, and
    // it runs as the arc it is.
    MergeDeviation big(0.02);
    big.add(arc_at(1, 0, 90 * deg, 10, 0.01, 0.02));
    EXPECT_EQ(big.largest(), 0.0);
    // 1 degree on radius 20: chord 0.00076 mm off, run as two lines through
    // its middle, chained within Q; the arc bulges 20 (1 - cos 0.25 deg) from them.
    MergeDeviation small(0.02);
    small.add(arc_at(20, 0, 1 * deg, 10, 0.01, 0.02));
    EXPECT_NEAR(small.largest(), 0.02 + 20 * (1 - std::cos(0.25 * deg)), 1e-15);
    EXPECT_EQ(MergeDeviation(0.0).largest(), 0.0);
}

namespace {

// The model's time of a short G-code program, and the planner segments it makes.
double program_seconds(const std::string& text) {
    return io::gcode_text_time(text, "arc.ngc", {}, Machine{}).motion;
}
std::size_t program_segments(const std::string& text) {
    return io::gcode_text_time(text, "arc.ngc", {}, Machine{}).segments;
}

}  // namespace

TEST(LinuxcncModel, ArcsWithinQRunAsCanonsChains) {
    // 180 G3 arcs of 1 degree on radius 20 at F60 in G64 P0.01 Q0.01 (every
    // joint tangent, no blend arcs): LinuxCNC's motion log of this program
    // shows 54 SET_LINE moves (two rapids and 52 chains), no SET_CIRCLE.
    std::string text = "G21 G90 G17\nG64 P0.01 Q0.01\nG0 X20 Y0 Z0\nG1 X20 Y0 F60\n";
    for (int i = 1; i <= 180; ++i) {
        const double a = i * std::numbers::pi / 180, a0 = (i - 1) * std::numbers::pi / 180;
        text += fmt::format("G3 X{:.6f} Y{:.6f} I{:.6f} J{:.6f}\n", 20 * std::cos(a), 20 * std::sin(a),
                            -20 * std::cos(a0), -20 * std::sin(a0));
    }
    text += "G0 Z5\nM2\n";
    EXPECT_EQ(program_segments(text), 54u);
    text.replace(text.find("Q0.01"), 5, "Q0");
    EXPECT_EQ(program_segments(text), 182u);  // Q0: the rapids and the arcs as they are
}

TEST(MergeDeviation, MergingMakesTheModelFasterOnServoCappedMoves) {
    // 2000 collinear-ish 0.005 mm moves at 10 mm/s: each alone is capped at
    // 0.005 mm / 1.02 ms = 4.9 mm/s; merged within Q they run at the feed.
    std::vector<Vec3> pts;
    for (int i = 0; i <= 2000; ++i) pts.push_back({0.005 * i, i % 2 ? 0.001 : 0.0, 0});
    const double plain = linuxcnc_time(polyline(pts, 10.0, PathMode::blend, 0.01, 0.0), {}).motion;
    const double merged = linuxcnc_time(polyline(pts, 10.0, PathMode::blend, 0.01, 0.002), {}).motion;
    EXPECT_NEAR(plain, 10.0 / (0.005 / 1.02e-3), 0.05 * plain);
    EXPECT_LT(merged, 0.55 * plain);
}

TEST(LinuxcncModel, SplineArcsWithinQRunAsCanonsChains) {
    // G5 X40 Y0 I10 J10 P-10 Q10 from the origin at F24000, then a short
    // line on: canon's 32 biarc arcs go to motion as they are in G64 P0.002
    // Q0.002 (32 SET_CIRCLE, LinuxCNC 0.299 s) and as 16 chained lines in
    // G64 P0.04 Q0.04 (no SET_CIRCLE; LinuxCNC 0.285 s, which the model puts
    // at 0.256 s: it keeps the first line, which LinuxCNC runs at an arc's
    // acceleration).
    const auto g5 = [](const char* mode) {
        return fmt::format("G21 G90 G17 {}\nG0 X0 Y0 Z0\nF24000\nG5 X40 Y0 I10 J10 P-10 Q10\nG1 X40.001\nM2\n", mode);
    };
    // The 32 arcs, the line and the blend arc between them.
    EXPECT_EQ(program_segments(g5("G64 P0.002 Q0.002")), 34u);
    EXPECT_EQ(program_segments(g5("G64 P0.04 Q0")), 34u);
    EXPECT_NEAR(program_seconds(g5("G64 P0.002 Q0.002")), 0.299, 0.005 * 0.299);
    const std::size_t merged = program_segments(g5("G64 P0.04 Q0.04"));
    EXPECT_GE(merged, 14u);  // 16 lines or so, with the blend arcs that consume most of them
    EXPECT_LT(merged, 25u);
    // 02_arcs_g5 (G5, G5.1, G5.2) in G64 P0.04 Q0.04: LinuxCNC 10.732 s
    // (its motion log: 52 lines and one arc where Q0 gives 129 arcs).
    std::string p02 = test::slurp(TPSMOOTH_SOURCE_DIR "/examples/programs/02_arcs_g5.ngc");
    p02.replace(p02.find("G64 P0.005"), 10, "G64 P0.04 Q0.04");
    EXPECT_NEAR(program_seconds(p02), 10.732, 0.001 * 10.732);
}

TEST(LinuxcncModel, ArcsAccelerateAtHalfTheLimitAtEverySpeed) {
    // A half circle from rest in G61 starts at 2000 mm/s^2 (BLEND_ACC_RATIO_TANGENTIAL
    // of 4000) whatever its radius and feed; LinuxCNC measured these times.
    const auto half_circle = [](int r, int feed) {
        return fmt::format("G21 G90 G61\nG0 X0 Y0 Z0\nG2 X{} Y0 I{} J0 F{}\nM2\n", 2 * r, r, feed);
    };
    EXPECT_NEAR(program_seconds(half_circle(10, 6000)), 0.365, 0.005 * 0.365);
    EXPECT_NEAR(program_seconds(half_circle(100, 6000)), 3.192, 0.005 * 3.192);
    EXPECT_NEAR(program_seconds(half_circle(40, 24000)), 0.524, 0.005 * 0.524);
    EXPECT_NEAR(program_seconds(half_circle(100, 24000)), 0.986, 0.005 * 0.986);
}

TEST(LinuxcncModel, HelicesRunAsArcsOfTheirCurvature) {
    // A helix accelerates as an arc does and turns with its own curvature,
    // r / (r^2 + c^2) for a climb of c a radian. LinuxCNC measured these
    // times (a 10 mm rapid first where the helix starts off the origin).
    const std::string g61 = "G21 G90 G61\n";
    EXPECT_NEAR(program_seconds(g61 + "G0 X10 Y0 Z0\nG3 X-10 Y0 Z-2 I-10 J0 F6000\nM2\n"), 0.465, 0.005 * 0.465);
    EXPECT_NEAR(program_seconds(g61 + "G0 X40 Y0 Z0\nG3 X-40 Y0 Z-5 I-40 J0 F24000\nM2\n"), 0.724, 0.005 * 0.724);
    // Six half turns falling 0.5 mm each, blended.
    std::string turns = "G21 G90 G64 P0.005 Q0\nG0 X10 Y0 Z0\nF24000\n";
    for (int k = 0; k < 6; ++k) {
        const int x = k % 2 == 0 ? -10 : 10;
        turns += fmt::format("G3 X{} Y0 Z{} I{} J0\n", x, -0.5 * (k + 1), x);
    }
    EXPECT_NEAR(program_seconds(turns + "M2\n"), 1.254, 0.005 * 1.254);
    // A steep one (32 degrees) the model takes 4 % longer over than LinuxCNC.
    EXPECT_NEAR(program_seconds(g61 + "G0 X5 Y0 Z0\nG3 X-5 Y0 Z-10 I-5 J0 F24000\nM2\n"), 0.257, 0.05 * 0.257);
}

TEST(LinuxcncModel, APlungeIntoAnArcIsBlendedParabolically) {
    // A Z plunge into an XY arc leaves the arc's plane: no blend arc, the
    // parabolic blend halves the arc's acceleration (1000 mm/s^2 along it,
    // 263 mm/s at most on a 40 mm radius). LinuxCNC measured these times.
    const auto plunge = [](int r, int feed) {
        return fmt::format("G21 G90 G64 P0.005 Q0\nG0 X0 Y0 Z1\nG1 Z0 F{}\nG3 X{} Y0 I{} J0\nG1 X{} Y-20\nM2\n", feed,
                           2 * r, r, 2 * r);
    };
    EXPECT_NEAR(program_seconds(plunge(10, 24000)), 0.644, 0.01 * 0.644);
    EXPECT_NEAR(program_seconds(plunge(40, 24000)), 1.014, 0.01 * 1.014);
    EXPECT_NEAR(program_seconds(plunge(40, 6000)), 1.680, 0.01 * 1.680);
}
