// The shortest polyline within a band (smooth/taut_polyline.hpp): against
// closed-form shortest paths of the band, and its deviation bound against
// the distance measured densely both ways.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "smooth/taut_polyline.hpp"
#include "support/distance.hpp"

using namespace tpsmooth;
using smooth::detail::taut_polyline;

namespace {

double length(const std::vector<Vec3>& poly) {
    double l = 0.0;
    for (std::size_t k = 1; k < poly.size(); ++k) l += (poly[k] - poly[k - 1]).norm();
    return l;
}

// Two legs of 10 mm turning 90 degrees at (10, 0), a vertex every 0.05 mm.
std::vector<Vec3> corner() {
    std::vector<Vec3> p;
    for (int k = 0; k <= 200; ++k) p.emplace_back(0.05 * k, 0.0, -1.0);
    for (int k = 1; k <= 200; ++k) p.emplace_back(10.0, 0.05 * k, -1.0);
    return p;
}

}  // namespace

TEST(TautPolyline, ARippleInsideTheBandBecomesTheStraightLine) {
    // 400 moves zigzagging 0.01 mm either side of the x axis, ends on it.
    std::vector<Vec3> p{Vec3(0, 0, 0)};
    for (int k = 1; k < 400; ++k) p.emplace_back(0.02 * k, k % 2 ? 0.01 : -0.01, 0.0);
    p.emplace_back(8.0, 0.0, 0.0);
    for (const double merge : {0.0, 0.003, 0.015}) {
        const auto t = taut_polyline(p, 0.03, merge);
        EXPECT_NEAR(length(t.points), 8.0, 1e-6) << merge;  // the end-to-end distance
        EXPECT_LE(t.deviation, 0.03);
        EXPECT_GE(t.deviation, 0.01 - 1e-12);  // the ripple's vertices are that far from any line through the ends
    }
    // Pulled straight, its vertices lie on one line: one move.
    EXPECT_EQ(smooth::detail::turning_vertices(taut_polyline(p, 0.03, 0.0).points, 1e-5).size(), 2u);
}

TEST(TautPolyline, TurningVerticesAreThoseOffTheLineOfTheirRun) {
    std::vector<Vec3> p;
    for (int k = 0; k <= 10; ++k) p.emplace_back(k, 0.0, 0.0);
    EXPECT_EQ(smooth::detail::turning_vertices(p, 1e-8), (std::vector<std::size_t>{0, 10}));
    p[4].y() = 1e-6;  // off the line by 100 eta: a vertex of its own, and the runs end beside it
    EXPECT_EQ(smooth::detail::turning_vertices(p, 1e-8), (std::vector<std::size_t>{0, 3, 4, 5, 10}));
    p[4].y() = 5e-9;
    EXPECT_EQ(smooth::detail::turning_vertices(p, 1e-8), (std::vector<std::size_t>{0, 10}));
}

TEST(TautPolyline, ACornerIsCutNoShorterThanTheBandAllows) {
    const std::vector<Vec3> p = corner();
    const double band = 0.04;
    // The shortest path within `band` of the legs turns at the band's inner
    // corner (10 - band, band): two straight lines from the ends to it.
    const double shortest = 2.0 * std::hypot(10.0 - band, band);
    for (const double merge : {0.004, 0.012}) {
        const auto t = taut_polyline(p, band, merge);
        const double l = length(t.points);
        EXPECT_GE(l, shortest - 1e-9) << merge;
        EXPECT_LT(20.0 - l, 20.0 - shortest) << merge;
        EXPECT_GT(20.0 - l, 0.5 * (20.0 - shortest)) << merge;  // most of what the band allows
        EXPECT_LE(t.deviation, band);
    }
}

TEST(TautPolyline, TheBoundHoldsBothWaysAndTheEndsAndPlanesStay) {
    // A wavy pass at z = -1: 0.3 mm steps along a sine of amplitude 0.05 mm
    // and period 2 mm, with a 0.004 mm ripple on every other vertex.
    std::vector<Vec3> p;
    for (int k = 0; k <= 300; ++k) {
        const double x = 0.3 * k;
        p.emplace_back(x, 0.05 * std::sin(std::numbers::pi * x) + (k % 2 ? 0.004 : 0.0), -1.0);
    }
    for (const double merge : {0.0, 0.005, 0.02}) {
        const auto t = taut_polyline(p, 0.03, merge);
        ASSERT_EQ(t.points.size(), t.kept.size());
        EXPECT_EQ(t.points.front(), p.front());
        EXPECT_EQ(t.points.back(), p.back());
        for (const Vec3& q : t.points) EXPECT_EQ(q.z(), -1.0);
        EXPECT_LE(t.deviation, 0.03);
        EXPECT_LE(test::polyline_one_way(t.points, p), t.deviation + 1e-12) << merge;
        EXPECT_LE(test::polyline_one_way(p, t.points), t.deviation + 1e-12) << merge;
        EXPECT_LT(length(t.points), length(p));
    }
}

TEST(TautPolyline, PulledVertexIsTheNearestPointOfItsReach) {
    const std::array<bool, 3> none{};
    const Vec3 home(0, 1, 0.5), a(-1, 0, 0), b(1, 0, 0);
    // The segment is 1.118 away (at (0, 0, 0)): half a unit along the way to it.
    const Vec3 half = smooth::detail::pulled_vertex(home, a, b, 0.5, none);
    EXPECT_NEAR((half - home).norm(), 0.5, 1e-15);
    EXPECT_NEAR(half.y() / half.z(), 2.0, 1e-12);
    EXPECT_EQ(smooth::detail::pulled_vertex(home, a, b, 2.0, none), Vec3(0, 0, 0));
    // z held: only y moves, by the reach.
    const Vec3 flat = smooth::detail::pulled_vertex(home, a, b, 0.25, {false, false, true});
    EXPECT_NEAR(flat.y(), 1.0 - 0.25 * 2.0 / std::sqrt(5.0), 1e-12);
    EXPECT_EQ(flat.z(), 0.5);
}
