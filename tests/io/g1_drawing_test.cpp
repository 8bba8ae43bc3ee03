// The writer's G1 drawing of a spline (io/detail/g1_drawing): within the
// chord of the spline by a second method (dense sampling against the
// polyline), moves merged up to the controller's servo length, gentle turns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "tpsmooth/bspline/interpolate.hpp"
#include "io/g1_drawing.hpp"

using namespace tpsmooth;

namespace {

// A wavy arc: 200 points on a radius-20 mm quarter circle with 0.01 mm ripples.
BSpline wavy() {
    std::vector<Vec3> pts;
    for (int i = 0; i <= 200; ++i) {
        const double a = 0.5 * std::numbers::pi * i / 200.0;
        const double r = 20.0 + (i % 2 ? 0.01 : 0.0);
        pts.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    }
    return interpolate_cubic(pts, 2);
}

std::vector<Vec3> drawing(const BSpline& s, double chord, double min_move) {
    std::vector<Vec3> poly{s.front()};
    io::detail::g1_polyline(s, chord, min_move, [&](const Vec3& p) { poly.push_back(p); });
    return poly;
}

double distance_to_polyline(const Vec3& q, const std::vector<Vec3>& poly) {
    double best = 1e300;
    for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
        const Vec3 d = poly[i + 1] - poly[i];
        const double t = std::clamp((q - poly[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (q - (poly[i] + t * d)).norm());
    }
    return best;
}

double turn_deg(const Vec3& u, const Vec3& v) {
    return std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

}  // namespace

TEST(G1Drawing, MergedDrawingStaysWithinTheChord) {
    const BSpline s = wavy();
    for (const double chord : {0.001, 0.005, 0.02}) {
        SCOPED_TRACE(chord);
        const auto poly = drawing(s, chord, 1e9);
        double worst = 0.0;
        for (int k = 0; k <= 20000; ++k) {
            const double t = s.t_min() + (s.t_max() - s.t_min()) * k / 20000.0;
            worst = std::max(worst, distance_to_polyline(s.eval(t), poly));
        }
        EXPECT_LE(worst, chord);
        EXPECT_GT(worst, 0.05 * chord);  // the chord is used, not wasted
        EXPECT_EQ((poly.back() - s.back()).norm(), 0.0);
    }
}

TEST(G1Drawing, MovesAreMergedUpToTheServoLengthAndTurnGently) {
    const BSpline s = wavy();
    const auto fine = drawing(s, 0.005, 0.0);
    const double min_move = 0.42;  // 400 mm/s for 1.05 ms
    const auto merged = drawing(s, 0.005, min_move);
    EXPECT_LT(merged.size(), fine.size());
    for (std::size_t k = 1; k + 1 < merged.size(); ++k) {
        EXPECT_LE(turn_deg(merged[k] - merged[k - 1], merged[k + 1] - merged[k]), io::detail::polyline_corner_deg + 1e-9);
        // A move stops growing once it reaches min_move (the last one may be short).
        const double len = (merged[k] - merged[k - 1]).norm();
        EXPECT_LT(len, 2.0 * min_move + 0.5) << k;
    }
    // Without a length to reach, nothing is merged.
    std::size_t pieces = 0;
    for (const Bezier& b : s.to_bezier())
        io::detail::g1_pieces(b, 0.0025, 0.0, 0.0, [&](const Bezier&) { ++pieces; });
    EXPECT_EQ(fine.size(), pieces + 1);
}

TEST(G1Rounding, DecimalsOfTheUnitWhereTheChordAllowsThem) {
    // Hand values: half a unit on three axes is sqrt(3)/2 10^-d (mm; 25.4 times it in inches),
    // and the usual decimals hold while that is within a twentieth of the chord.
    EXPECT_DOUBLE_EQ(io::detail::g1_rounding_bound(4, false), 0.5 * std::sqrt(3.0) * 1e-4);
    EXPECT_DOUBLE_EQ(io::detail::g1_rounding_bound(5, true), 0.5 * std::sqrt(3.0) * 25.4e-5);
    EXPECT_EQ(io::detail::g1_decimals(0.005, false), 4);  // 8.7e-5 <= 2.5e-4
    EXPECT_EQ(io::detail::g1_decimals(0.001, false), 5);  // 8.7e-5 > 5e-5
    EXPECT_EQ(io::detail::g1_decimals(0.005, true), 5);   // 2.2e-4 <= 2.5e-4
    EXPECT_DOUBLE_EQ(io::detail::g1_fit_tolerance(0.005, false), 0.005 - 0.5 * std::sqrt(3.0) * 1e-4);
}

TEST(G1Rounding, FewerDecimalsOnlyWhereMovesAndCornersStayAsDrawn) {
    // Given a zigzag of 0.5 mm moves turning by 20 degrees, in mm: 4 decimals
    // keep every corner far from the 30 degree break; the first move of
    // 0.5 mm is under 10^4 units of 4 decimals (1 mm) and over those of 5,
    // so its vertex takes 5.
    std::vector<Vec3> zig;
    Vec3 at(0, 0, 0);
    for (int k = 0; k < 6; ++k) {
        const double a = (k % 2 ? 10.0 : -10.0) * std::numbers::pi / 180.0;
        at += Vec3(std::cos(a), std::sin(a), 0.0) * 0.5000123;
        zig.push_back(at);
    }
    const auto r = io::detail::polyline_rounding(Vec3::Zero(), zig, 4, 10, false, 30.0);
    EXPECT_EQ(r.decimals, 4);
    EXPECT_EQ(r.first_decimals, 5);
    // Given corners within a hundredth of a degree of the break, no fewer decimals keep them.
    std::vector<Vec3> edge;
    at = Vec3::Zero();
    for (int k = 0; k < 4; ++k) {
        const double a = (k % 2 ? 14.9975 : -14.9975) * std::numbers::pi / 180.0;
        at += Vec3(std::cos(a), std::sin(a), 0.0) * 1.0000123;
        edge.push_back(at);
    }
    EXPECT_EQ(io::detail::polyline_rounding(Vec3::Zero(), edge, 4, 10, false, 30.0).decimals, 10);
    // Given a move of 0.005 mm (50 units of 4 decimals, 500 of 5), the drawing takes 5.
    std::vector<Vec3> short_move{Vec3(1, 0, 0), Vec3(1.005, 0.0001, 0), Vec3(2, 0.0002, 0)};
    EXPECT_EQ(io::detail::polyline_rounding(Vec3::Zero(), short_move, 4, 10, false, 30.0).decimals, 5);
    // Given a first move of 20 mm (over 10^4 units of 1e-4 mm), its vertex is rounded too.
    std::vector<Vec3> long_first{Vec3(20.000012, 0, 0), Vec3(30.000031, 1.000047, 0), Vec3(40, 2, 0)};
    EXPECT_EQ(io::detail::polyline_rounding(Vec3::Zero(), long_first, 4, 10, false, 30.0).first_decimals, 4);
    // Given a first move of 5e-7 mm, no decimals up to 10 make it 10^4 units: exact.
    std::vector<Vec3> tiny_first{Vec3(5e-7, 0, 0), Vec3(1, 0.5, 0), Vec3(2, 0, 0)};
    EXPECT_EQ(io::detail::polyline_rounding(Vec3::Zero(), tiny_first, 4, 10, false, 30.0).first_decimals, 10);
}
