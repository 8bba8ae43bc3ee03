// Direction vectors of the paper's section 3.3: eq. 3.4 (endpoints), eq. 3.5
// (ripple points, single apexes), eq. 3.6 (double apexes), eqs. 3.7-3.8
// (non-apex smooth points) and their reversal rules. Every expected vector
// is worked out by hand in the comment next to it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tpsmooth/smooth/paper.hpp"

using tpsmooth::Vec3;
using tpsmooth::smooth::categorize;
using tpsmooth::smooth::direction_vectors;
using tpsmooth::smooth::EndLegs;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kEps = 1e-12;

std::vector<Vec3> polygon_from_legs(const std::vector<double>& angles_deg) {
    std::vector<Vec3> pts{Vec3(0, 0, 0)};
    for (const double a : angles_deg) pts.push_back(pts.back() + Vec3(std::cos(a * kDeg), std::sin(a * kDeg), 0));
    return pts;
}

void expect_vec(const Vec3& got, double x, double y) {
    EXPECT_NEAR(got.x(), x, kEps) << got.transpose();
    EXPECT_NEAR(got.y(), y, kEps) << got.transpose();
    EXPECT_EQ(got.z(), 0.0);
}

std::vector<Vec3> directions(const std::vector<Vec3>& pts, double alpha = 9.5, bool fix_ends = false) {
    return direction_vectors(pts, categorize(pts), alpha, fix_ends);
}

// A triangle P0 = (-3,-4), P1 = (0,0), P2 = (5,0): P1 turns right with no
// turning neighbour (a single apex, i.e. the ripple rule).
const std::vector<Vec3> kTriangle{Vec3(-3, -4, 0), Vec3(0, 0, 0), Vec3(5, 0, 0)};

}  // namespace

TEST(PaperDirections, RippleBisectorEq35) {
    // unit(P0 - P1) = (-0.6, -0.8), unit(P2 - P1) = (1, 0); sum (0.4, -0.8),
    // |sum| = sqrt(0.8): DV = (1, -2) / sqrt(5)
    const auto dv = directions(kTriangle);
    expect_vec(dv[1], 1 / std::sqrt(5.0), -2 / std::sqrt(5.0));
}

TEST(PaperDirections, SawToothRipplesPointAtTheirNeighboursLine) {
    // (0,0), (1,1), (2,0), (3,1): at (1,1) the legs to the neighbours are
    // (-1,-1)/sqrt2 and (1,-1)/sqrt2, sum (0,-sqrt2): DV = (0,-1); at (2,0)
    // by symmetry (0, 1)
    const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0)};
    const auto dv = directions(pts);
    expect_vec(dv[1], 0, -1);
    expect_vec(dv[2], 0, 1);
}

TEST(PaperDirections, EndpointEq34AndItsReversal) {
    // First point: d = P1 - P0 = (3, 4), (dY, -dX)/|d| = (0.8, -0.6). The line
    // through P1, P2 is y = 0 and P0 lies below it, so the move must have
    // dy > 0: the signed distance is negative and the vector is reversed to
    // (-0.8, 0.6).
    const auto dv = directions(kTriangle);
    expect_vec(dv[0], -0.8, 0.6);
    // Last point: d = P1 - P2 = (-5, 0), (dY, -dX)/5 = (0, 1). The line
    // through P1, P0 is y = 4x/3; the foot of P2 = (5,0) on it is (1.8, 2.4),
    // so towards the line is (-3.2, 2.4): dot (0,1) > 0, kept.
    expect_vec(dv[2], 0, 1);
}

TEST(PaperDirections, EndpointUsesTheTubeLegWhenGiven) {
    // Tube leg (1, 0) at the start: (dY, -dX) = (0, -1), reversed towards
    // y = 0 from P0 = (-3,-4): (0, 1). Tube leg (-1, 1) at the end: (dY, -dX)
    // = (1, 1)/sqrt2; towards the foot is (-3.2, 2.4) (see above), dot =
    // -0.8/sqrt2 < 0, so reversed: (-1, -1)/sqrt2.
    const auto pts = kTriangle;
    const auto dv = direction_vectors(pts, categorize(pts), 9.5, false, EndLegs{Vec3(1, 0, 0), Vec3(-1, 1, 0)});
    expect_vec(dv[0], 0, 1);
    expect_vec(dv[2], -1 / std::sqrt(2.0), -1 / std::sqrt(2.0));
}

TEST(PaperDirections, EndpointOnItsLineIsNull) {
    // P0 = (0,0) lies on the line y = 0 through P1 = (1,0), P2 = (2,0):
    // signed distance zero, null vector.
    const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 1, 0)};
    const auto dv = directions(pts);
    expect_vec(dv[0], 0, 0);
    // The last point (3,1) is off the line through (2,0), (1,0): not null.
    EXPECT_NEAR(dv[3].norm(), 1.0, kEps);
}

TEST(PaperDirections, FixEndsNullsOnlyTheEnds) {
    const auto free_ends = directions(kTriangle);
    const auto fixed = directions(kTriangle, 9.5, true);
    expect_vec(fixed[0], 0, 0);
    expect_vec(fixed[2], 0, 0);
    EXPECT_EQ(fixed[1], free_ends[1]);
}

TEST(PaperDirections, DoubleApexEq36) {
    // Fig. 10's shape (turns of 20 degrees at 4..9, apexes 6 and 7). The apex
    // line d = P7 - P6 is the leg at 60 degrees, (cos60, sin60); eq. 3.6
    // gives (-sin60, cos60). P8 - P6 = legs at 60 and 80 degrees; its dot
    // with (-sin60, cos60) is sin(80 - 60) > 0: no reversal.
    const auto pts = polygon_from_legs({0, 0, 0, 0, 20, 40, 60, 80, 100, 120, 120});
    const auto dv = directions(pts);
    expect_vec(dv[6], -std::sin(60 * kDeg), std::cos(60 * kDeg));
    expect_vec(dv[7], -std::sin(60 * kDeg), std::cos(60 * kDeg));
}

TEST(PaperDirections, DoubleApexReversedWhenTheNextPointIsOnTheNegativeSide) {
    // The mirror image (y -> -y) turns right: d = (cos60, -sin60), eq. 3.6
    // gives (sin60, cos60), and P8 lies on its negative side (dot = -sin20),
    // so it is reversed to (-sin60, -cos60): the mirror of the result above.
    const auto pts = polygon_from_legs({0, 0, 0, 0, -20, -40, -60, -80, -100, -120, -120});
    const auto dv = directions(pts);
    expect_vec(dv[6], -std::sin(60 * kDeg), -std::cos(60 * kDeg));
    expect_vec(dv[7], -std::sin(60 * kDeg), -std::cos(60 * kDeg));
}

TEST(PaperDirections, NonApexEq37And38) {
    // At middle point 5 of Fig. 10's shape the legs are at 20 and 40
    // degrees, so the eq. 3.5 bisector is the inward normal at 120 degrees,
    // (-1/2, sqrt3/2); B reverses it: (1/2, -sqrt3/2). C = 9.5 * A_apex =
    // 9.5 * (-sqrt3/2, 1/2) (eq. 3.7). DV = (B + C)/|B + C| (eq. 3.8).
    const auto pts = polygon_from_legs({0, 0, 0, 0, 20, 40, 60, 80, 100, 120, 120});
    const double r3 = std::sqrt(3.0);
    const double bx = 0.5 - 9.5 * r3 / 2, by = -r3 / 2 + 9.5 / 2;
    const double len = std::hypot(bx, by);
    expect_vec(directions(pts)[5], bx / len, by / len);
    // With alpha = 0 only the outward B is left
    expect_vec(directions(pts, 0.0)[5], 0.5, -r3 / 2);
}

TEST(PaperDirections, SingleApexGroupUsesTheRippleRule) {
    // Turns of -30 degrees at 1..5 (legs 0, -30, ..., -150): apex 3 has legs at
    // -60 and -90, its bisector is the inward normal at -75 - 90 = -165
    // degrees; the non-apex point 1 (legs 0, -30: outward normal at 75
    // degrees) gets normalize((cos75, sin75) + 9.5 (cos-165, sin-165)).
    const auto pts = polygon_from_legs({0, -30, -60, -90, -120, -150});
    const auto dv = directions(pts);
    expect_vec(dv[3], std::cos(-165 * kDeg), std::sin(-165 * kDeg));
    const double x = std::cos(75 * kDeg) + 9.5 * std::cos(-165 * kDeg);
    const double y = std::sin(75 * kDeg) + 9.5 * std::sin(-165 * kDeg);
    expect_vec(dv[1], x / std::hypot(x, y), y / std::hypot(x, y));
}

TEST(PaperDirections, StraightAndDegeneratePointsHaveNoDirection) {
    // A straight polygon: every point is on its neighbours' line
    const std::vector<Vec3> line{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
    for (const Vec3& v : directions(line)) expect_vec(v, 0, 0);
    // Two points: nothing to head for
    for (const Vec3& v : directions({Vec3(0, 0, 0), Vec3(1, 1, 0)})) expect_vec(v, 0, 0);
    // Coincident points: no NaN anywhere
    const std::vector<Vec3> dup{Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 0)};
    for (const Vec3& v : directions(dup)) EXPECT_TRUE(v.allFinite());
}
