// The difference spline (eq. 2.5), the common basis (degree elevation + knot
// refinement) and the certified max-norm bound (convex hull, section 2.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;

namespace {

constexpr unsigned kSeed = 25;
constexpr int kCases = 300;  // random property cases (adjustable)

// A random spline over [0, 4]: `interior` knots drawn from a small grid of
// values (so two splines share some knots, some with multiplicity > 1).
BSpline random_on_grid(std::mt19937& rng, int degree, int dim, double scale = 10.0) {
    std::uniform_int_distribution<int> count(0, 7), grid(1, 15);
    std::uniform_real_distribution<double> coord(-scale, scale);
    std::vector<double> interior;
    const int m = count(rng);
    for (int i = 0; i < m; ++i) interior.push_back(grid(rng) * 0.25);
    std::sort(interior.begin(), interior.end());
    // Keep interior multiplicity <= degree.
    std::vector<double> kept;
    for (const double v : interior)
        if (std::count(kept.begin(), kept.end(), v) < degree) kept.push_back(v);
    const std::size_t n = kept.size() + static_cast<std::size_t>(degree) + 1;
    std::vector<Vec3> pts(n);
    for (auto& p : pts) p = Vec3(coord(rng), coord(rng), dim == 3 ? coord(rng) : 0.0);
    return BSpline(degree, tpsmooth::clamped_knots(degree, 0.0, 4.0, kept), pts, dim);
}

// Dense lower bound of max |q(t) - p(t)|: 4001 parameter-uniform samples.
double dense_max(const BSpline& q, const BSpline& p) {
    double m = 0.0;
    for (int i = 0; i <= 4000; ++i) {
        const double t = 4.0 * i / 4000.0;
        m = std::max(m, (q.eval(t) - p.eval(t)).norm());
    }
    return m;
}

}  // namespace

TEST(Difference, ControlPointsAreDifferences) {
    // eq. 2.5 by hand: Q - P point by point on the knots [0,0,0,1,1,1]
    const BSpline p(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(2, 0, 0)});
    const BSpline q(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(3, 0, 0)});
    const BSpline d = tpsmooth::difference(q, p);
    EXPECT_EQ(d.control_points()[0], Vec3(0, 1, 0));
    EXPECT_EQ(d.control_points()[1], Vec3(0, -1, 0));
    EXPECT_EQ(d.control_points()[2], Vec3(1, 0, 0));
    EXPECT_EQ(d.knots(), p.knots());
}

TEST(Difference, DifferentBasesAreRejected) {
    const BSpline p(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(2, 0, 0)});
    const BSpline q(2, {0, 0, 0, 2, 2, 2}, {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(2, 0, 0)});
    try {
        (void)tpsmooth::difference(q, p);
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidSpline& e) {
        EXPECT_STREQ(e.what(), "knot 3 is 2 in one spline and 1 in the other, expected the same knot vector (use "
                               "common_basis)");
    }
    const BSpline line = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
    EXPECT_THROW((void)tpsmooth::difference(line, p), tpsmooth::InvalidSpline);
}

TEST(CommonBasis, HandExampleMergesMultiplicitiesByMaximum) {
    // Given a polyline on [0,0,1,2,2] and a quadratic on [0,0,0,1,1.5,2,2,2]
    const BSpline a(1, {0, 0, 1, 2, 2}, {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)});
    const BSpline b(2, {0, 0, 0, 1, 1.5, 2, 2, 2},
                    {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(1.5, 1, 0), Vec3(2, 1, 0), Vec3(2, 0, 0)});
    const auto [ca, cb] = tpsmooth::common_basis(a, b);
    // Then elevation makes a's knot 1 double ([0,0,0,1,1,2,2,2]); the union keeps
    // max(2, 1) = 2 copies of 1 (not 3) and adds 1.5 once.
    const std::vector<double> expected{0, 0, 0, 1, 1, 1.5, 2, 2, 2};
    EXPECT_EQ(ca.knots(), expected);
    EXPECT_EQ(cb.knots(), expected);
    EXPECT_EQ(ca.degree(), 2);
}

TEST(CommonBasis, PreservesBothCurvesOnRandomPairs) {
    std::mt19937 rng(kSeed);
    std::uniform_int_distribution<int> deg(1, 7);
    for (int c = 0; c < kCases; ++c) {
        const int dim = c % 3 == 0 ? 3 : 2;
        const BSpline a = random_on_grid(rng, deg(rng), dim);
        const BSpline b = random_on_grid(rng, deg(rng), c % 5 == 0 ? 3 : 2);
        const auto [ca, cb] = tpsmooth::common_basis(a, b);
        ASSERT_EQ(ca.knots(), cb.knots());
        ASSERT_EQ(ca.degree(), std::max(a.degree(), b.degree()));
        for (int i = 0; i <= 50; ++i) {
            const double t = 4.0 * i / 50.0;
            // Elevation and Boehm refinement are exact: only rounding changes.
            EXPECT_LT((ca.eval(t) - a.eval(t)).norm(), 1e-12) << c;
            EXPECT_LT((cb.eval(t) - b.eval(t)).norm(), 1e-12) << c;
        }
    }
}

TEST(CommonBasis, DifferentRangesAreRejected) {
    const BSpline a = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
    const BSpline b = a.reparameterized(0.0, 2.0);
    try {
        (void)tpsmooth::common_basis(a, b);
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidSpline& e) {
        EXPECT_STREQ(e.what(), "parameter ranges [0, 1] and [0, 2], expected the same range");
    }
}

TEST(MaxNormBound, TranslationGivesExactlyTheOffset) {
    // Given q = p shifted by (0.3, -0.4): D(t) = (0.3, -0.4) everywhere, |D| = 0.5
    std::mt19937 rng(kSeed + 1);
    for (int degree = 1; degree <= 7; ++degree) {
        const BSpline p = random_on_grid(rng, degree, 2);
        std::vector<Vec3> moved = p.control_points();
        for (auto& v : moved) v += Vec3(0.3, -0.4, 0);
        const auto bound = tpsmooth::deviation_bound(p.with_control_points(moved), p);
        // Then every control point of D is the offset (up to rounding of x + 0.3 - x)
        EXPECT_NEAR(bound.certified, 0.5, 1e-14);
        EXPECT_NEAR(bound.sampled, 0.5, 1e-14);
    }
}

TEST(MaxNormBound, PolylineAgainstItsElevatedCubicIsZero) {
    // Given a polyline and the same polyline raised to degree 3 (exact)
    const BSpline poly(1, {0, 0, 1, 2.5, 3, 3},
                       {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 2, 0), Vec3(4, -1, 0)});
    const BSpline cubic = poly.elevate_degree(2);
    ASSERT_EQ(cubic.degree(), 3);
    // Then the curves coincide and the certified deviation is 0 (rounding only)
    const auto bound = tpsmooth::deviation_bound(cubic, poly);
    EXPECT_LT(bound.certified, 1e-14);
}

TEST(MaxNormBound, WithoutSubdivisionIsTheLargestBezierPointNorm) {
    // Given D on two quadratic spans; its Bezier points by hand (A5.6):
    // knots [0,0,0,1,2,2,2], D points (0,0),(2,0),(0,2),(0,0): the joint
    // point is the midpoint (1,1) of (2,0) and (0,2), so the segments are
    // [(0,0),(2,0),(1,1)] and [(1,1),(0,2),(0,0)]: max norm 2.
    const BSpline d(2, {0, 0, 0, 1, 2, 2, 2}, {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, 0)});
    const auto raw = tpsmooth::max_norm_bound(d, 1e-3, 0);
    EXPECT_DOUBLE_EQ(raw.certified, 2.0);
    // The samples are the segment ends and midpoints: D(0) = D(2) = 0,
    // D(0.5) = 0.25 P0 + 0.5 P1 + 0.25 P2 = (1.25, 0.25) and D(1.5) = (0.25, 1.25)
    // (norm sqrt(1.625)), and the joint D(1) = (1, 1): the largest, sqrt(2).
    EXPECT_DOUBLE_EQ(raw.sampled, std::sqrt(2.0));
    // Subdivision tightens, and stays a bound of the true maximum
    const auto tight = tpsmooth::max_norm_bound(d);
    EXPECT_LT(tight.certified, raw.certified);
    EXPECT_GE(tight.certified, tight.sampled);
}

TEST(MaxNormBound, CertifiedBoundsTheDenseMaximumOnRandomPairs) {
    std::mt19937 rng(kSeed + 2);
    std::uniform_int_distribution<int> deg(1, 7);
    int depth_limited = 0;
    for (int c = 0; c < kCases; ++c) {
        const BSpline q = random_on_grid(rng, deg(rng), c % 4 == 0 ? 3 : 2);
        const BSpline p = random_on_grid(rng, deg(rng), 2);
        const double dense = dense_max(q, p);
        for (const int depth : {0, 3, 12}) {
            const auto bound = tpsmooth::deviation_bound(q, p, 1e-3, depth);
            // Then the bound is a proof: >= every point of |D| we can find
            // (1e-12: rounding of the two evaluations)
            ASSERT_GE(bound.certified, dense - 1e-12) << c << " depth " << depth;
            EXPECT_GE(bound.certified, bound.sampled);
            if (depth == 12) {
                // and, after subdivision, tight: within slack of the true max
                // (dense <= true max, so the ratio can only look worse than it is)
                EXPECT_LE(bound.certified, (1 + 1e-3) * dense * (1 + 1e-6)) << c;
                if (bound.certified > (1 + 1e-3) * bound.sampled) ++depth_limited;
            }
        }
    }
    EXPECT_EQ(depth_limited, 0);
}

TEST(MaxNormBound, SmoothCloseCurvesAreCertifiedTightly) {
    // Given a cubic and a slightly perturbed copy (the optimizer's situation)
    std::mt19937 rng(kSeed + 3);
    std::uniform_real_distribution<double> bump(-0.01, 0.01);
    for (int c = 0; c < 50; ++c) {
        const BSpline p = random_on_grid(rng, 3, 2);
        std::vector<Vec3> moved = p.control_points();
        for (auto& v : moved) v += Vec3(bump(rng), bump(rng), 0);
        const BSpline q = p.with_control_points(moved);
        const auto bound = tpsmooth::deviation_bound(q, p);
        const double dense = dense_max(q, p);
        EXPECT_GE(bound.certified, dense);
        EXPECT_LE(bound.certified, (1 + 1e-3) * dense * (1 + 1e-6));
    }
}
