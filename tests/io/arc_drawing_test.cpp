// The writer's arc drawing of a spline (io/arc_drawing): the bound against
// closed forms (a line's offset, the quarter-circle Bezier's known radial
// error) and, for helices, against the same-angle distance found by dense
// sampling; every move within the tolerance by a second method (dense
// samples of each arc against the spline), tangent where the spline is, and
// the rounding the written numbers add.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "io/arc_drawing.hpp"
#include "io/g1_drawing.hpp"
#include "support/distance.hpp"
#include "tpsmooth/bspline/interpolate.hpp"

using namespace tpsmooth;
using io::detail::ArcMove;

namespace {

constexpr double pi = std::numbers::pi;

std::vector<ArcMove> draw(const BSpline& s, double tolerance) {
    std::vector<ArcMove> moves;
    io::detail::arc_drawing(s, io::detail::arc_plane(s), tolerance, [&](const ArcMove& m) { moves.push_back(m); });
    return moves;
}

// Points along a move: its arc (or line) from `start`; a helix's height
// linear in the angle.
std::vector<Vec3> samples(const Vec3& start, const ArcMove& m, int n) {
    std::vector<Vec3> out;
    if (!m.arc) {
        for (int k = 0; k <= n; ++k) out.push_back(start + (m.end - start) * (static_cast<double>(k) / n));
        return out;
    }
    const Vec3 u = start - m.center;
    const double r = u.head<2>().norm(), a0 = std::atan2(u.y(), u.x());
    for (int k = 0; k <= n; ++k) {
        const double a = a0 + (m.ccw ? 1.0 : -1.0) * m.sweep * k / n;
        out.emplace_back(m.center.x() + r * std::cos(a), m.center.y() + r * std::sin(a),
                         start.z() + (m.end.z() - start.z()) * k / n);
    }
    return out;
}

// The largest distance of sampled points of the drawing from the spline.
double sampled_distance(const BSpline& s, const std::vector<ArcMove>& moves) {
    double worst = 0.0;
    Vec3 at = s.front();
    for (const ArcMove& m : moves) {
        for (const Vec3& q : samples(at, m, 24)) worst = std::max(worst, test::distance_to(s, q));
        at = m.end;
    }
    return worst;
}

// The direction a move leaves its start with, and arrives at its end with.
Vec3 direction(const Vec3& start, const ArcMove& m, bool at_end) {
    if (!m.arc) return (m.end - start).normalized();
    const Vec3 r = (at_end ? m.end : start) - m.center;
    const Vec3 t(-r.y(), r.x(), 0.0);
    return (m.ccw ? t : Vec3(-t)).normalized();
}

BSpline wavy_quarter() {
    std::vector<Vec3> pts;
    for (int i = 0; i <= 120; ++i) {
        const double a = 0.5 * pi * i / 120.0;
        const double r = 20.0 + 0.01 * std::sin(7.0 * a);
        pts.emplace_back(r * std::cos(a), r * std::sin(a), -1.5);
    }
    return interpolate_cubic(pts, 3);
}

}  // namespace

TEST(ArcDrawing, BoundOfALineIsTheOffsetOfAParallelSegment) {
    // A straight Bezier 0.003 mm beside the move: every Bernstein
    // coefficient of the cross product is the offset, so the bound is exact.
    const Bezier b{{Vec3(0, 0.003, 0), Vec3(1, 0.003, 0), Vec3(2, 0.003, 0), Vec3(3, 0.003, 0)}, 0.0, 1.0};
    ArcMove line;
    line.end = Vec3(3, 0, 0);
    const Bezier pieces[] = {b};
    const double bound = io::detail::move_to_spline_bound(Vec3(0, 0, 0), line, pieces, 0.01);
    // Plus the ends' gaps: each end 0.003 from its projection, which is the end itself.
    EXPECT_NEAR(bound, 0.003, 1e-15);
    EXPECT_TRUE(std::isinf(io::detail::move_to_spline_bound(Vec3(0, 0, 0), line, pieces, 0.002)));
}

TEST(ArcDrawing, BoundOfAQuarterCircleBezierIsItsKnownRadialError) {
    // The usual quarter-circle cubic (k = 4 (sqrt 2 - 1) / 3) strays at most
    // 2.7253e-4 r from its circle, outwards (a closed form).
    const double r = 10.0, k = 4.0 * (std::sqrt(2.0) - 1.0) / 3.0;
    const Bezier b{{Vec3(r, 0, 0), Vec3(r, k * r, 0), Vec3(k * r, r, 0), Vec3(0, r, 0)}, 0.0, 1.0};
    ArcMove arc;
    arc.arc = true;
    arc.end = Vec3(0, r, 0);
    arc.center = Vec3::Zero();
    arc.ccw = true;
    arc.sweep = 0.5 * pi;
    const Bezier pieces[] = {b};
    const double truth = 2.7253e-4 * r;
    const double bound = io::detail::move_to_spline_bound(Vec3(r, 0, 0), arc, pieces, 1.01 * truth);
    EXPECT_GE(bound, truth * (1.0 - 1e-4));
    EXPECT_LE(bound, 1.01 * truth);
    EXPECT_TRUE(std::isinf(io::detail::move_to_spline_bound(Vec3(r, 0, 0), arc, pieces, 0.99 * truth)));
    // The other way round the circle is not this arc.
    ArcMove cw = arc;
    cw.ccw = false;
    cw.sweep = 1.5 * pi;
    EXPECT_TRUE(std::isinf(io::detail::move_to_spline_bound(Vec3(r, 0, 0), cw, pieces, 1.0)));
}

TEST(ArcDrawing, CircleIsDrawnAsArcsOfItsRadius) {
    // A circle of radius 10 as four quarter-circle cubics, each within
    // 2.7253e-3 mm of it: a drawing within 0.005 mm is arcs of radius 10
    // within 0.0078 mm.
    const double r = 10.0, k = 4.0 * (std::sqrt(2.0) - 1.0) / 3.0;
    std::vector<Bezier> quarters;
    for (int q = 0; q < 4; ++q) {
        const double a = 0.5 * pi * q;
        const Vec3 u(std::cos(a), std::sin(a), 0), v(-std::sin(a), std::cos(a), 0);
        quarters.push_back({{r * u, r * u + k * r * v, r * v + k * r * u, r * v}, double(q), double(q + 1)});
    }
    const BSpline s = from_bezier(quarters, 2);
    const auto moves = draw(s, 0.005);
    ASSERT_FALSE(moves.empty());
    EXPECT_LE(moves.size(), 8u);
    Vec3 at = s.front();
    for (const ArcMove& m : moves) {
        ASSERT_TRUE(m.arc);
        EXPECT_TRUE(m.ccw);
        EXPECT_NEAR((at - m.center).norm(), r, 0.0078);
        EXPECT_NEAR((m.end - m.center).norm(), (at - m.center).norm(), 1e-9);
        at = m.end;
    }
    EXPECT_LT((at - s.back()).norm(), 1e-12);
    EXPECT_LE(sampled_distance(s, moves), 0.005);
}

TEST(ArcDrawing, StraightSplineIsOneLine) {
    const std::vector<Vec3> pts{Vec3(0, 0, 2), Vec3(1, 1, 2), Vec3(2.5, 2.5, 2), Vec3(4, 4, 2)};
    const BSpline s = interpolate_cubic(pts, 3);
    const auto moves = draw(s, 1e-4);
    ASSERT_EQ(moves.size(), 1u);
    EXPECT_FALSE(moves[0].arc);
    EXPECT_LT((moves[0].end - Vec3(4, 4, 2)).norm(), 1e-12);
}

TEST(ArcDrawing, MovesStayWithinTheToleranceAndTangentWhereTheSplineIs) {
    const BSpline s = wavy_quarter();
    for (const double tol : {0.0005, 0.002, 0.01}) {
        SCOPED_TRACE(tol);
        const auto moves = draw(s, tol);
        EXPECT_LE(sampled_distance(s, moves), tol * (1.0 + 1e-9));
        EXPECT_LT(moves.size(), 120u);  // fewer moves than the points it was made from
        Vec3 at = s.front();
        for (std::size_t k = 0; k + 1 < moves.size(); ++k) {
            const Vec3 arrive = direction(at, moves[k], true);
            const Vec3 leave = direction(moves[k].end, moves[k + 1], false);
            EXPECT_LT(std::acos(std::clamp(arrive.dot(leave), -1.0, 1.0)), 1e-6) << k;
            EXPECT_NEAR(moves[k].end.z(), -1.5, 0.0);
            at = moves[k].end;
        }
        EXPECT_LT((moves.back().end - s.back()).norm(), 1e-12);
    }
}

TEST(ArcDrawing, CornersOfTheSplineAreEndsOfMoves) {
    // Two cubic legs meeting at a 90 degree corner at (10, 0).
    std::vector<Vec3> a, b;
    for (int i = 0; i <= 10; ++i) a.emplace_back(i, 0.01 * std::sin(pi * i / 10.0), 0);
    for (int i = 0; i <= 10; ++i) b.emplace_back(10, i, 0);
    const BSpline first = interpolate_cubic(a, 2), second = interpolate_cubic(b, 2);
    const BSpline s = concatenate(std::vector<BSpline>{first, second});
    const auto moves = draw(s, 0.001);
    bool corner = false;
    for (const ArcMove& m : moves) corner = corner || (m.end - Vec3(10, 0, 0)).norm() < 1e-9;
    EXPECT_TRUE(corner);
    EXPECT_LE(sampled_distance(s, moves), 0.001 * (1.0 + 1e-9));
}

TEST(ArcDrawing, RandomSplinesAreDrawnWithinTheTolerance) {
    std::mt19937 rng(7);
    for (int k = 0; k < 12; ++k) {
        SCOPED_TRACE(k);
        std::vector<Vec3> pts;
        std::uniform_real_distribution<double> step(0.3, 2.0), turn(-0.6, 0.6);
        Vec3 p(0, 0, 0);
        double heading = 0;
        for (int i = 0; i < 30; ++i) {
            pts.push_back(p);
            heading += turn(rng);
            p += step(rng) * Vec3(std::cos(heading), std::sin(heading), 0);
        }
        const BSpline s = interpolate_cubic(pts, 2);
        const auto moves = draw(s, 0.002);
        EXPECT_LE(sampled_distance(s, moves), 0.002 * (1.0 + 1e-9));
    }
}

TEST(ArcDrawing, PassInAnXzPlaneIsTheXyDrawingTurned) {
    // The same spline with (x, y, z) -> (y, z, x): in G18's (Z, X) axes it
    // is the XY spline, so its drawing is the XY drawing turned, exactly.
    const BSpline xy = wavy_quarter();
    std::vector<Vec3> turned;
    for (const Vec3& p : xy.control_points()) turned.emplace_back(p.y(), p.z(), p.x());
    const BSpline xz(xy.degree(), xy.knots(), turned, 3);
    ASSERT_EQ(io::detail::arc_plane(xy), 170);
    ASSERT_EQ(io::detail::arc_plane(xz), 180);
    const auto a = draw(xy, 0.002), b = draw(xz, 0.002);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(b[k].end, Vec3(a[k].end.y(), a[k].end.z(), a[k].end.x()));
        EXPECT_EQ(b[k].arc, a[k].arc);
        EXPECT_EQ(b[k].ccw, a[k].ccw);
        EXPECT_EQ(b[k].sweep, a[k].sweep);
    }
}

TEST(ArcDrawing, DecimalsFollowTheUnitsAndTheChord) {
    EXPECT_EQ(io::detail::arc_decimals(0.005, false), 4);
    EXPECT_EQ(io::detail::arc_decimals(0.005, true), 5);
    // 5 * 10^-4 / sqrt 2 = 3.5e-4 mm is over a quarter of 0.001 mm.
    EXPECT_EQ(io::detail::arc_decimals(0.001, false), 5);
    EXPECT_NEAR(io::detail::arc_rounding_bound(4, false), 5e-4 / std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(io::detail::arc_rounding_bound(5, true), 25.4 * 5e-5 / std::sqrt(2.0), 1e-15);
}

TEST(ArcDrawing, BoundOfALineInSpaceIsTheOffsetOfAParallelSegment) {
    // A straight Bezier 0.003 mm beside a climbing line (offset along the
    // line's normal in the XZ plane): the bound is the offset.
    const Vec3 d = Vec3(3, 0, 1).normalized(), n(-d.z(), 0.0, d.x());
    std::array<Vec3, 4> pts;
    for (int i = 0; i < 4; ++i) pts[static_cast<std::size_t>(i)] = Vec3(3, 0, 1) * (i / 3.0) + 0.003 * n;
    const Bezier b{{pts.begin(), pts.end()}, 0.0, 1.0};
    ArcMove line;
    line.end = Vec3(3, 0, 1);
    const Bezier pieces[] = {b};
    EXPECT_NEAR(io::detail::move_to_spline_bound(Vec3(0, 0, 0), line, pieces, 0.01), 0.003, 1e-12);
    EXPECT_TRUE(std::isinf(io::detail::move_to_spline_bound(Vec3(0, 0, 0), line, pieces, 0.0029)));
}

TEST(ArcDrawing, BoundOfAHelixIsTheSameAngleDistance) {
    // The quarter-circle cubic climbing 0.2 mm, linearly in its parameter,
    // against the helix climbing 0.2 mm linearly in the angle: the bound is
    // at least the largest distance between points of the two at the same
    // angle (found by dense sampling), and within 5 % of it once halved.
    const double r = 10.0, k = 4.0 * (std::sqrt(2.0) - 1.0) / 3.0, rise = 0.2;
    const Bezier b{{Vec3(r, 0, 0), Vec3(r, k * r, rise / 3), Vec3(k * r, r, 2 * rise / 3), Vec3(0, r, rise)}, 0.0, 1.0};
    ArcMove helix;
    helix.arc = true;
    helix.end = Vec3(0, r, rise);
    helix.center = Vec3::Zero();
    helix.ccw = true;
    helix.sweep = 0.5 * pi;
    double truth = 0.0;
    for (int i = 0; i <= 100000; ++i) {
        const Vec3 p = b.eval(i / 100000.0);
        const double a = std::atan2(p.y(), p.x());
        const double radial = std::hypot(p.x(), p.y()) - r, height = p.z() - rise * a / (0.5 * pi);
        truth = std::max(truth, std::hypot(radial, height));
    }
    ASSERT_GT(truth, 2.7253e-4 * r);  // the climb adds to the radial error
    const Bezier pieces[] = {b};
    const double bound = io::detail::move_to_spline_bound(Vec3(r, 0, 0), helix, pieces, 1.05 * truth);
    EXPECT_GE(bound, truth * (1.0 - 1e-6));
    EXPECT_LE(bound, 1.05 * truth);
    EXPECT_TRUE(std::isinf(io::detail::move_to_spline_bound(Vec3(r, 0, 0), helix, pieces, 0.99 * truth)));
    // Climbing the other way is not this helix.
    ArcMove down = helix;
    down.end.z() = -rise;
    EXPECT_TRUE(std::isinf(io::detail::move_to_spline_bound(Vec3(r, 0, 0), down, pieces, 0.1)));
}

TEST(ArcDrawing, HelixIsDrawnAsHelicesOfItsRadius) {
    // Two turns of radius 10 falling 1 mm a turn, as quarter-circle cubics
    // (within 2.7253e-3 mm of the circle) falling linearly in their
    // parameter: a drawing within 0.01 mm is helices about the axis.
    const double r = 10.0, k = 4.0 * (std::sqrt(2.0) - 1.0) / 3.0, fall = 0.25;
    std::vector<Bezier> quarters;
    for (int q = 0; q < 8; ++q) {
        const double a = 0.5 * pi * q, z = -fall * q;
        const Vec3 u(std::cos(a), std::sin(a), 0), v(-std::sin(a), std::cos(a), 0), dz(0, 0, -fall / 3);
        quarters.push_back({{r * u + Vec3(0, 0, z), r * u + k * r * v + Vec3(0, 0, z) + dz,
                             r * v + k * r * u + Vec3(0, 0, z) + 2 * dz, r * v + Vec3(0, 0, z - fall)},
                            double(q), double(q + 1)});
    }
    const BSpline s = from_bezier(quarters, 3);
    ASSERT_EQ(io::detail::arc_plane(s), 0);
    const auto moves = io::detail::arc_moves(s, 0.01);
    ASSERT_TRUE(moves);
    EXPECT_LE(moves->size(), 16u);
    Vec3 at = s.front();
    for (const ArcMove& m : *moves) {
        ASSERT_TRUE(m.arc);
        EXPECT_TRUE(m.ccw);
        EXPECT_NEAR((at - m.center).head<2>().norm(), r, 0.01);
        EXPECT_LT(m.end.z(), at.z());
        at = m.end;
    }
    EXPECT_LT((at - s.back()).norm(), 1e-12);
    EXPECT_LE(sampled_distance(s, *moves), 0.01);
}

TEST(ArcDrawing, SplinesInSpaceAreDrawnWithinTheTolerance) {
    // Random walks that climb and fall, with a vertical plunge in each (a
    // part where the drawing in XY has no direction).
    std::mt19937 rng(11);
    for (int k = 0; k < 4; ++k) {
        SCOPED_TRACE(k);
        std::vector<Vec3> pts;
        std::uniform_real_distribution<double> step(0.3, 2.0), turn(-0.6, 0.6), climb(-0.3, 0.3);
        Vec3 p(0, 0, 0);
        double heading = 0;
        for (int i = 0; i < 30; ++i) {
            pts.push_back(p);
            heading += turn(rng);
            p += step(rng) * Vec3(std::cos(heading), std::sin(heading), climb(rng));
        }
        std::vector<Vec3> plunge{pts.back(), pts.back() - Vec3(0, 0, 1), pts.back() - Vec3(0, 0, 2)};
        const BSpline s = concatenate(std::vector<BSpline>{interpolate_cubic(pts, 3), interpolate_cubic(plunge, 3)});
        for (const double tol : {0.002, 0.02}) {
            const auto moves = io::detail::arc_moves(s, tol);
            ASSERT_TRUE(moves);
            std::size_t lines = 0;  // the G1 drawing's within the same tolerance
            io::detail::g1_polyline(s, tol, 0.0, [&](const Vec3&) { ++lines; });
            EXPECT_LT(moves->size(), lines);
            EXPECT_LE(sampled_distance(s, *moves), tol * (1.0 + 1e-9));
            EXPECT_LT((moves->back().end - s.back()).norm(), 1e-12);
        }
    }
}

TEST(ArcDrawing, HeightsAddHalfAUnitOfRounding) {
    EXPECT_NEAR(io::detail::arc_rounding_bound(4, false, true), 5e-4 / std::sqrt(2.0) + 0.5e-4, 1e-15);
    EXPECT_NEAR(io::detail::arc_rounding_bound(5, true, true), 25.4 * (5e-5 / std::sqrt(2.0) + 0.5e-5), 1e-15);
}
