// Corner rounding (smooth/corner_rounding.hpp): the tangent arc against
// hand values and dense sampling of its distance from the legs; the written
// line as the controller runs it; the stream of passes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/corner_rounding.hpp"

using namespace tpsmooth;

namespace {

double to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 d = b - a;
    const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (a + u * d)).norm();
}

// A point of an arc move at fraction f of its sweep.
Vec3 arc_point(const feed::Move& m, double f) {
    const Vec3 r = m.start - m.center;
    const double angle = f * m.sweep * (m.axis.z() > 0 ? 1.0 : -1.0);
    return m.center + Vec3(r.x() * std::cos(angle) - r.y() * std::sin(angle),
                           r.x() * std::sin(angle) + r.y() * std::cos(angle), 0.0);
}

// Largest distance of an arc from the two legs, by sampling.
double sampled_deviation(const feed::Move& m, const Vec3& a, const Vec3& v, const Vec3& b) {
    double worst = 0.0;
    for (int k = 0; k <= 20000; ++k) {
        const Vec3 p = arc_point(m, k / 20000.0);
        worst = std::max(worst, std::min(to_segment(p, a, v), to_segment(p, v, b)));
    }
    return worst;
}

Vec3 direction(double degrees) {
    const double r = degrees * std::numbers::pi / 180.0;
    return Vec3(std::cos(r), std::sin(r), 0.0);
}

}  // namespace

TEST(CornerArc, SquareCornerHandValues) {
    // Given a 90-degree left turn at the origin and a band of 0.05 mm.
    const Vec3 a(-10, 0, 0), v(0, 0, 0), b(0, 10, 0);
    const auto arc = smooth::corner_arc(a, v, b, 0.05, 10, 10, 0.0);
    ASSERT_TRUE(arc);
    // Then the radius is R / (1 - cos 45 deg) = 0.05 / 0.292893 = 0.170711
    // mm, its centre at (0.170711, -0.170711) + ... : (-0.170711, 0.170711),
    // and it leaves each leg r tan 45 = 0.170711 mm from the corner.
    EXPECT_NEAR(arc->radius, 0.1707106781, 1e-9);
    EXPECT_NEAR(arc->start.x(), -0.1707106781, 1e-9);
    EXPECT_NEAR(arc->start.y(), 0.0, 1e-15);
    EXPECT_NEAR(arc->end.y(), 0.1707106781, 1e-9);
    EXPECT_NEAR(arc->move.center.x(), -0.1707106781, 1e-9);
    EXPECT_NEAR(arc->move.center.y(), 0.1707106781, 1e-9);
    // A left turn: G3, a quarter turn. The point nearest the corner is
    // r (sqrt 2 - 1) = 0.070711 mm from it, 0.05 from the legs.
    EXPECT_GT(arc->move.axis.z(), 0);
    EXPECT_NEAR(arc->move.sweep, std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(arc->deviation, 0.05, 1e-15);
    const Vec3 mid = arc_point(arc->move, 0.5);
    EXPECT_NEAR(mid.norm(), 0.0707106781, 1e-9);
    EXPECT_NEAR(-mid.x(), 0.05, 1e-9);
}

TEST(CornerArc, TangentArcWithinTheBandAtEveryTurn) {
    for (const double turn : {31.0, 45.0, 60.0, 90.0, 120.0, 135.0, 160.0, 170.0}) {
        for (const double sign : {1.0, -1.0}) {
            SCOPED_TRACE(sign * turn);
            const Vec3 ta = direction(20.0), tb = direction(20.0 + sign * turn);
            const Vec3 v(3, -2, -1.5), a = v - 40 * ta, b = v + 40 * tb;
            const double R = 0.05;
            const auto arc = smooth::corner_arc(a, v, b, R, 20, 20, 0.0);
            ASSERT_TRUE(arc);
            const feed::Move& m = arc->move;
            // On the legs at its ends, of its radius there, tangent to them.
            EXPECT_LT((m.start - arc->start).norm(), 1e-12);
            EXPECT_LT((m.end - arc->end).norm(), 1e-12);
            EXPECT_LT(to_segment(arc->start, a, v), 1e-12);
            EXPECT_LT(to_segment(arc->end, v, b), 1e-12);
            EXPECT_NEAR((m.start - m.center).norm(), arc->radius, 1e-12);
            EXPECT_NEAR((m.end - m.center).norm(), arc->radius, 1e-12);
            EXPECT_NEAR((m.start - m.center).dot(ta), 0.0, 1e-12);
            EXPECT_NEAR((m.end - m.center).dot(tb), 0.0, 1e-12);
            EXPECT_DOUBLE_EQ(m.start.z(), v.z());
            EXPECT_DOUBLE_EQ(m.center.z(), v.z());
            // Turning with the corner, by the turn.
            EXPECT_EQ(m.axis.z() > 0, sign > 0);
            EXPECT_NEAR(m.sweep, turn * std::numbers::pi / 180, 1e-12);
            // The closed form is the sampled largest distance from the legs: reached, never passed.
            const double sampled = sampled_deviation(m, a, v, b);
            EXPECT_LE(sampled, arc->deviation * (1 + 1e-9));
            EXPECT_GE(sampled, arc->deviation * (1 - 1e-6));
            EXPECT_NEAR(arc->radius, R / (1 - std::cos(turn * std::numbers::pi / 360)), 1e-9);
        }
    }
}

TEST(CornerArc, ShortLegsShrinkTheBandUsed) {
    const Vec3 a(-10, 0, 0), v(0, 0, 0), b(0, 10, 0);
    const auto whole = smooth::corner_arc(a, v, b, 0.05, 10, 10, 0.0);
    ASSERT_TRUE(whole);
    const double trim = (whole->start - v).norm();
    // Half the room on leg b: the arc takes half as much of both legs, within half the band.
    const auto half = smooth::corner_arc(a, v, b, 0.05, 10, trim / 2, 0.0);
    ASSERT_TRUE(half);
    EXPECT_NEAR((half->end - v).norm(), trim / 2, 1e-12);
    EXPECT_NEAR((half->start - v).norm(), trim / 2, 1e-12);
    EXPECT_NEAR(half->deviation, 0.025, 1e-12);
    EXPECT_NEAR(half->radius, whole->radius / 2, 1e-12);
    // Under the smallest deviation asked for: none.
    EXPECT_FALSE(smooth::corner_arc(a, v, b, 0.05, 10, trim / 2, 0.03));
}

TEST(CornerArc, NoArcWithoutACornerInAPlane) {
    const Vec3 v(0, 0, 0);
    EXPECT_FALSE(smooth::corner_arc(Vec3(-1, 0, 0), v, Vec3(1, 0, 0), 0.05, 1, 1, 0));     // straight on
    EXPECT_FALSE(smooth::corner_arc(Vec3(-1, 0, 0), v, Vec3(-1, 1e-4, 0), 0.05, 1, 1, 0));  // turning back
    EXPECT_FALSE(smooth::corner_arc(Vec3(-1, 0, 0), v, Vec3(0, 1, 0.1), 0.05, 1, 1, 0));    // leaving the plane
    EXPECT_FALSE(smooth::corner_arc(v, v, Vec3(0, 1, 0), 0.05, 1, 1, 0));                   // no leg
}

TEST(CornerArc, WrittenLineRunsWithinTheBandAndPassesTheRadiusCheck) {
    // The line as the controller reads it: from where the leg before ended
    // (written with the same decimals), its centre that point plus I J.
    for (const bool inch : {false, true}) {
        SCOPED_TRACE(inch);
        const Vec3 a(-10, 1, 0), v(0.123456789, 0.987654321, 0), b(3, 12, 0);
        const auto arc = smooth::corner_arc(a, v, b, 0.05, 5, 5, 0.0);
        ASSERT_TRUE(arc);
        const int decimals = inch ? 5 : 4;
        const std::vector<std::string> lines = smooth::corner_lines(*arc, inch, decimals);
        ASSERT_EQ(lines.size(), 2u);
        EXPECT_EQ(lines.back(), "G1");
        const double scale = inch ? 25.4 : 1.0;
        const std::regex form(R"((G[23]) X(-?[0-9.]+) Y(-?[0-9.]+) I(-?[0-9.]+) J(-?[0-9.]+))");
        std::smatch m;
        ASSERT_TRUE(std::regex_match(lines[0], m, form)) << lines[0];
        EXPECT_EQ(m[1] == "G3", arc->move.axis.z() > 0);
        for (int g = 2; g <= 5; ++g) {  // at most `decimals` decimals
            const std::string n = m[g];
            const auto dot = n.find('.');
            EXPECT_TRUE(dot == std::string::npos || n.size() - dot - 1 <= static_cast<std::size_t>(decimals)) << n;
        }
        const double unit = std::pow(10.0, decimals);
        const auto written = [&](double mm) { return std::round(mm / scale * unit) / unit * scale; };
        const Vec3 at(written(arc->start.x()), written(arc->start.y()), 0);
        const Vec3 end(std::stod(m[2]) * scale, std::stod(m[3]) * scale, 0);
        const Vec3 centre = at + Vec3(std::stod(m[4]) * scale, std::stod(m[5]) * scale, 0);
        const double r0 = (at - centre).norm(), r1 = (end - centre).norm();
        EXPECT_LT(std::abs(r0 - r1), 0.005);  // Grbl's and LinuxCNC's radius check
        EXPECT_LT(std::abs(r0 - r1), smooth::corner_rounding_bound(decimals, inch));
        // The arc as run (its radius going from r0 to r1) against the legs.
        const Vec3 s0 = at - centre, s1 = end - centre;
        const double ccw = arc->move.axis.z() > 0 ? 1 : -1;
        double sweep = std::atan2(ccw * (s0.x() * s1.y() - s0.y() * s1.x()), s0.dot(s1));
        if (sweep < 0) sweep += 2 * std::numbers::pi;
        double worst = 0.0;
        for (int j = 0; j <= 4000; ++j) {
            const double f = j / 4000.0, angle = ccw * f * sweep, r = r0 + f * (r1 - r0);
            const Vec3 p = centre + (r / r0) * Vec3(std::cos(angle) * s0.x() - std::sin(angle) * s0.y(),
                                                    std::sin(angle) * s0.x() + std::cos(angle) * s0.y(), 0);
            worst = std::max(worst, std::min(to_segment(p, a, v), to_segment(p, v, b)));
        }
        const double bound = smooth::corner_rounding_bound(decimals, inch);
        EXPECT_LE(worst, arc->deviation + bound);
        EXPECT_GT(worst, arc->deviation - bound);
        EXPECT_LT((end - arc->end).norm(), bound);
    }
}

TEST(CornerRounder, RoundsTheCornersBetweenG1PassesAndNothingElse) {
    // Given a staircase of four 2 mm G1 legs at 20 mm/s turning by 90
    // degrees, left, right and left (four passes, split at the corners),
    // then a comment, then one more pass after a corner.
    const std::string program =
        "G21 G90 G17\nG0 X0 Y0 Z1\nG1 Z0 F600\nG1 X0 Y0 F1200\nX2 Y0\nX2 Y2\nX4 Y2\nX4 Y4\n(done)\nX-5 Y4\nG0 Z5\nM2\n";
    smooth::CornerOptions o;
    o.tolerance = 0.05;
    o.blend = 0.005;
    std::vector<io::GcodeItem> items;
    smooth::CornerRounder rounder(o, [&](io::GcodeItem&& item) { items.push_back(std::move(item)); });
    std::istringstream in(program);
    io::read_gcode(in, "square.ngc", {}, [&](io::GcodeItem&& item) { rounder.push(std::move(item)); });
    rounder.finish();
    // Then the three corners inside the run are rounded (the comment ends
    // the run: the corner after it stays), each by a pass of one arc
    // between the legs cut short: on legs this short the model runs the arc
    // faster than LinuxCNC's widest blend within R.
    EXPECT_EQ(rounder.rounded(), 3u);
    std::vector<const io::Pass*> passes;
    for (const auto& item : items)
        if (const auto* p = std::get_if<io::Pass>(&item)) passes.push_back(p);
    ASSERT_EQ(passes.size(), 4u + 3u + 1u);  // 4 legs and 3 corners, the last leg
    for (std::size_t k = 1; k <= 5; k += 2) {
        const io::Pass& corner = *passes[k];
        ASSERT_TRUE(corner.corner);
        EXPECT_TRUE(corner.write_source);
        ASSERT_EQ(corner.moves.size(), 1u);
        ASSERT_EQ(corner.source_lines.size(), 2u);
        EXPECT_EQ(corner.source_lines[0].substr(0, 2), k == 3 ? "G2" : "G3");  // left, right, left
        ASSERT_TRUE(corner.source_blend);
        EXPECT_EQ(corner.source_blend->p, 0.005);
        // The legs around it end and start where its arcs do.
        EXPECT_LT((passes[k - 1]->programmed->control_points().back() - corner.moves.front().start).norm(), 1e-12);
        EXPECT_LT((passes[k + 1]->programmed->control_points().front() - corner.moves.back().end).norm(), 1e-12);
        EXPECT_LT((passes[k - 1]->path.back() - corner.moves.front().start).norm(), 1e-12);
        EXPECT_LT((passes[k + 1]->path.front() - corner.moves.back().end).norm(), 1e-12);
    }
    // A leg cut at its end writes its own moves; one cut at its start keeps its lines.
    EXPECT_TRUE(passes[0]->source_lines.empty());
    EXPECT_EQ(passes[6]->source_lines.front(), "X4 Y4");
    EXPECT_FALSE(passes[7]->corner);
    // Written and read back: the arcs are G2/G3 moves and the program ends where it did.
    std::ostringstream out;
    io::GcodeItemWriter writer(out, {});
    for (auto& item : items) {
        if (auto* p = std::get_if<io::Pass>(&item)) writer.pass(*p);
        else if (auto* l = std::get_if<io::VerbatimLine>(&item)) writer.verbatim(l->text, l->role);
    }
    writer.finish();
    const io::Program back = io::read_gcode(out.str(), "back.ngc");
    std::size_t arcs = 0;
    for (const io::Pass& p : back.passes)
        for (const feed::Move& m : p.moves) arcs += m.kind == feed::MoveKind::arc;
    EXPECT_EQ(arcs, 3u) << out.str();
    // The legs end and start on the arcs' grid: no coordinate with more than
    // the 4 decimals of a millimetre program.
    EXPECT_FALSE(std::regex_search(out.str(), std::regex("[XYIJ]-?[0-9]+\\.[0-9]{5,}"))) << out.str();
    EXPECT_LT((back.passes.back().path.back() - Vec3(-5, 4, 0)).norm(), 1e-9);
}
