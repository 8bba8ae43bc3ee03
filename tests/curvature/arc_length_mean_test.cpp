// Curvature averaged over arc length (integral kappa ds / L) against closed
// forms, a second quadrature, and the knot changes that move the paper's
// parameter-uniform average.
#include <gtest/gtest.h>

#include "support/random_spline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "tpsmooth/bspline/arc.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/curvature/arc_length_mean.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"

using tpsmooth::arc_length_curvature;
using tpsmooth::BSpline;
using tpsmooth::Vec3;

namespace {

constexpr unsigned kSeed = 20080514;  // fixed: failures must reproduce
constexpr double pi = std::numbers::pi;

// y = x^2 / 2 over x in [0, 1] as one quadratic Bezier (x = t): the middle
// point is where the end tangents meet, (1/2, 0).
BSpline half_parabola() { return BSpline(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(1, 0.5, 0)}); }

}  // namespace

TEST(ArcLengthCurvature, ParabolaTurnsByItsTangentAngle) {
    // Given y = x^2 / 2 on [0, 1]: the tangent angle atan(y') = atan(x) runs
    // from 0 to atan(1) without reversing, so integral kappa ds = pi / 4,
    // and L = integral sqrt(1 + x^2) dx = (sqrt 2 + asinh 1) / 2.
    const auto r = arc_length_curvature(half_parabola());
    const double length = 0.5 * (std::sqrt(2.0) + std::asinh(1.0));
    // Then both integrals match to rounding (the integrands are smooth:
    // 10-point Gauss on 16 pieces is far below 1e-12 here)
    EXPECT_NEAR(r.turning, pi / 4.0, 1e-12);
    EXPECT_NEAR(r.length, length, 1e-12);
    EXPECT_NEAR(r.mean, (pi / 4.0) / length, 1e-12);
}

TEST(ArcLengthCurvature, InflectionCountsBothTurnsUnsigned) {
    // Given y = x^3 on [-1, 2] (x = -1 + 3t; Bezier y-points from the blossom
    // of (-1 + 3t)^3: -1, 2, -4, 8): the tangent angle atan(3x^2) falls from
    // atan(3) to 0 at the inflection x = 0 (t = 1/3, not a piece boundary),
    // then rises to atan(12), so integral |kappa| ds = atan(3) + atan(12).
    const BSpline s(3, {0, 0, 0, 0, 1, 1, 1, 1}, {Vec3(-1, -1, 0), Vec3(0, 2, 0), Vec3(1, -4, 0), Vec3(2, 8, 0)});
    const double turning = std::atan(3.0) + std::atan(12.0);
    // Then the adaptive rule gets it to 1e-9 despite the kink of |kappa| at
    // the inflection (a fixed 16 x 10-point rule is off by 3e-4 here), from
    // any number of starting pieces,
    for (const int pieces : {1, 4, 16}) EXPECT_NEAR(arc_length_curvature(s, pieces).turning, turning, 1e-9) << pieces;
    // and the length matches arc_length's adaptive quadrature.
    EXPECT_NEAR(arc_length_curvature(s).length, tpsmooth::arc_length(s), 1e-10);
}

TEST(ArcLengthCurvature, CircleGivesOneOverRadius) {
    // Given a whole circle of radius 3 as cubics within 1e-9 mm: it turns
    // by 2 pi exactly (convex, end tangents exact), and L = 6 pi within the
    // deviation times 2 pi.
    const double r = 3.0;
    const BSpline s = tpsmooth::arc_to_cubic({Vec3(1, -2, 0), r, 0.3, 2 * pi}, 1e-9);
    const auto a = arc_length_curvature(s);
    EXPECT_NEAR(a.turning, 2 * pi, 1e-10);
    EXPECT_NEAR(a.length, 2 * pi * r, 2 * pi * 1e-9 + 1e-10);
    // Then the mean is 1/r to the relative deviation of the length
    EXPECT_NEAR(a.mean, 1.0 / r, 1e-9);
    // and a clockwise half circle the same.
    const auto half = arc_length_curvature(tpsmooth::arc_to_cubic({Vec3(0, 0, 0), r, 1.0, -pi}, 1e-9));
    EXPECT_NEAR(half.turning, pi, 1e-10);
    EXPECT_NEAR(half.mean, 1.0 / r, 1e-9);
}

TEST(ArcLengthCurvature, StraightLinesAreZero) {
    // Given a cubic with collinear, unevenly spaced control points and a line
    const BSpline cubic(3, {0, 0, 0, 0, 0.3, 1, 1, 1, 1},
                        {Vec3(0, 0, 0), Vec3(0.5, 1, 0), Vec3(2, 4, 0), Vec3(2.5, 5, 0), Vec3(4, 8, 0)});
    const BSpline line = BSpline::line(Vec3(1, 1, 0), Vec3(3, -2, 0));
    // Then the turning is 0 up to the rounding of the cross product, the
    // length is |(4, 8)| = sqrt 80, and degree 1 is exactly 0.
    const auto c = arc_length_curvature(cubic);
    EXPECT_NEAR(c.turning, 0.0, 1e-12);
    EXPECT_NEAR(c.mean, 0.0, 1e-12);
    EXPECT_NEAR(c.length, std::sqrt(80.0), 1e-12);
    const auto l = arc_length_curvature(line);
    EXPECT_EQ(l.turning, 0.0);
    EXPECT_EQ(l.mean, 0.0);
    EXPECT_NEAR(l.length, std::sqrt(13.0), 1e-12);
}

TEST(ArcLengthCurvature, TurningIsTheLengthOfTheTangentIndicatrix) {
    // Second method, no curvature formula: integral kappa ds is the length of
    // the unit tangent's path on the sphere, here the sum of the angles
    // between unit tangents at 200001 parameter-uniform points: an inscribed
    // polygon, so never longer than the truth (triangle inequality), short
    // where the tangent turns within a step (exact where a planar tangent
    // turns one way; short by O(h) where its turning reverses at a C1 knot:
    // measured <= 1.2e-6 relative on these splines). No repeated knots: a C0
    // corner's jump would count here but not in kappa.
    std::mt19937 rng(kSeed);
    for (int degree = 2; degree <= 7; ++degree) {
        for (int c = 0; c < 4; ++c) {
            const BSpline s = tpsmooth::test::random_spline(rng, degree, c % 2 ? 3 : 2, false);
            constexpr int n = 200000;
            const double h = (s.t_max() - s.t_min()) / n;
            double turning = 0.0;
            Vec3 prev = s.derivative_at(s.t_min(), 1).normalized();
            for (int i = 1; i <= n; ++i) {
                const Vec3 t = s.derivative_at(s.t_min() + h * i, 1).normalized();
                turning += std::atan2(prev.cross(t).norm(), prev.dot(t));
                prev = t;
            }
            const auto a = arc_length_curvature(s);
            EXPECT_NEAR(a.length, tpsmooth::arc_length(s), 1e-9 * a.length) << degree;
            EXPECT_GE(a.turning, turning * (1 - 1e-12)) << degree << " " << c;
            EXPECT_LE(a.turning, turning * (1 + 1e-5)) << degree << " " << c;
        }
    }
}

TEST(ArcLengthCurvature, IndependentOfTheKnotVector) {
    // Given random splines and the same curves reversed, reparameterized and
    // with knots inserted
    std::mt19937 rng(kSeed + 1);
    for (int degree = 2; degree <= 7; ++degree) {
        for (int c = 0; c < 10; ++c) {
            const BSpline s = tpsmooth::test::random_spline(rng, degree, c % 2 ? 3 : 2);
            std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
            std::vector<double> extra{at(rng), at(rng), at(rng)};
            std::sort(extra.begin(), extra.end());
            const auto a = arc_length_curvature(s);
            // Then the shape's turning and length do not change (the nodes
            // move, so agreement is to the quadrature error, not to rounding)
            for (const BSpline& same : {s.reversed(), s.reparameterized(10.0, 13.5), s.refine(extra)}) {
                const auto b = arc_length_curvature(same);
                EXPECT_NEAR(b.turning, a.turning, 1e-9 * a.turning) << degree << " " << c;
                EXPECT_NEAR(b.length, a.length, 1e-9 * a.length) << degree << " " << c;
            }
        }
    }
}

TEST(ArcLengthCurvature, KnotsMoveThePaperAverageButNotThisMean) {
    // Given the half parabola and the same curve with 9 knots crowded into
    // x < 0.1, where kappa = (1 + x^2)^(-3/2) is largest
    const BSpline s = half_parabola();
    const BSpline crowded = s.refine(std::vector<double>{0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09});
    // Then the paper's mean over parameter-uniform samples per span rises
    // (half its samples now sit where kappa ~ 1, against kappa(1) = 0.354)
    EXPECT_GT(tpsmooth::curvature_stats(crowded).average, tpsmooth::curvature_stats(s).average + 0.1);
    // while integral kappa ds / L is the same number.
    EXPECT_NEAR(arc_length_curvature(crowded).mean, arc_length_curvature(s).mean, 1e-12);
}

TEST(ArcLengthCurvature, NonPositivePiecesThrow) {
    EXPECT_THROW(arc_length_curvature(half_parabola(), 0), tpsmooth::Error);
    EXPECT_THROW(arc_length_curvature(half_parabola(), -3), tpsmooth::Error);
}
