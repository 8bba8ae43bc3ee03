// Curvature two ways (analytic and the paper's eq. 3.3), its invariances,
// the 'precision' samples and the statistics over them.
#include <gtest/gtest.h>

#include "support/random_spline.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;

namespace {

constexpr unsigned kSeed = 20080513;  // fixed: failures must reproduce

using tpsmooth::test::random_spline;

// The quadratic Bezier of the parabola y = a x^2 over [x0, x1]: its middle
// point is where the end tangents meet, (xm, a x0 x1), and x is linear in t.
BSpline parabola(double a, double x0, double x1) {
    return BSpline(2, {0, 0, 0, 1, 1, 1},
                   {Vec3(x0, a * x0 * x0, 0), Vec3(0.5 * (x0 + x1), a * x0 * x1, 0), Vec3(x1, a * x1 * x1, 0)});
}

// Rounding in r' x r'' is about eps |r'| |r''|, so near-straight points carry
// an absolute error of order eps |r''| / |r'|^2 in kappa: the tolerance is
// relative 1e-9 plus that conditioning term (1e-13 ~ 450 eps).
double kappa_tolerance(const BSpline& s, double t, double kappa) {
    const auto d = s.derivatives(t, 2);
    return 1e-9 * kappa + 1e-13 * d[2].norm() / d[1].squaredNorm();
}

// Closed form of the curvature of y = a x^2.
double parabola_kappa(double a, double x) { return std::abs(2 * a) / std::pow(1 + 4 * a * a * x * x, 1.5); }

}  // namespace

TEST(Curvature, AnalyticAndControlPolygonAgreeOnRandomSplines) {
    // Given random 2-D and 3-D splines of degree 2..7
    std::mt19937 rng(kSeed);
    int checked = 0;
    for (int degree = 2; degree <= 7; ++degree) {
        for (int c = 0; c < 40; ++c) {
            const BSpline s = random_spline(rng, degree, c % 2 ? 3 : 2);
            std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
            for (int i = 0; i < 25; ++i) {
                // When both formulas are evaluated at a random t
                const double t = at(rng);
                const double k1 = tpsmooth::curvature(s, t);
                const double k2 = tpsmooth::curvature_control_polygon(s, t);
                // Then they agree (relative 1e-9: two algorithms, same number)
                ASSERT_NEAR(k2, k1, kappa_tolerance(s, t, k1)) << "degree " << degree << " t " << t;
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, 6 * 40 * 25);
}

TEST(Curvature, BothFormulasAgreeAtKnotsAndBothEnds) {
    // Given random splines; at knots both formulas use the span starting there,
    // at t_max eq. 3.3 uses the last segment read backwards.
    std::mt19937 rng(kSeed + 1);
    for (int degree = 2; degree <= 7; ++degree) {
        for (int c = 0; c < 20; ++c) {
            const BSpline s = random_spline(rng, degree, 2);
            for (const double t : s.breakpoints()) {
                const double k1 = tpsmooth::curvature(s, t);
                EXPECT_NEAR(tpsmooth::curvature_control_polygon(s, t), k1, kappa_tolerance(s, t, k1))
                    << degree << " " << t;
            }
        }
    }
}

TEST(Curvature, ParabolaMatchesClosedFormEverywhere) {
    // Given y = 0.7 x^2 over x in [-1, 2] as one quadratic Bezier (x = -1 + 3t)
    const double a = 0.7;
    const BSpline s = parabola(a, -1.0, 2.0);
    for (int i = 0; i <= 30; ++i) {
        const double t = i / 30.0;
        const double x = -1.0 + 3.0 * t;
        // Then both formulas give |2a| / (1 + (2ax)^2)^(3/2)
        EXPECT_NEAR(tpsmooth::curvature(s, t), parabola_kappa(a, x), 1e-12) << x;
        EXPECT_NEAR(tpsmooth::curvature_control_polygon(s, t), parabola_kappa(a, x), 1e-12) << x;
    }
    // At the vertex x = 0 (t = 1/3): kappa = 2a = 1.4
    EXPECT_NEAR(tpsmooth::curvature(s, 1.0 / 3.0), 1.4, 1e-12);
}

TEST(Curvature, StraightLinesHaveZeroCurvature) {
    // Given a cubic whose control points lie on one line, unevenly spaced
    const BSpline cubic(3, {0, 0, 0, 0, 0.3, 1, 1, 1, 1},
                        {Vec3(0, 0, 0), Vec3(0.5, 1, 0), Vec3(2, 4, 0), Vec3(2.5, 5, 0), Vec3(4, 8, 0)});
    const BSpline line = BSpline::line(Vec3(1, 1, 0), Vec3(3, -2, 0));
    for (int i = 0; i <= 10; ++i) {
        const double t = i / 10.0;
        // Then both formulas give 0 (up to rounding of the cross product)
        EXPECT_NEAR(tpsmooth::curvature(cubic, t), 0.0, 1e-12);
        EXPECT_NEAR(tpsmooth::curvature_control_polygon(cubic, t), 0.0, 1e-12);
        // and degree 1 is exactly 0
        EXPECT_EQ(tpsmooth::curvature(line, t), 0.0);
        EXPECT_EQ(tpsmooth::curvature_control_polygon(line, t), 0.0);
    }
}

TEST(Curvature, DegenerateSegmentReportsZero) {
    // Given a quadratic whose first two control points coincide: |r'(0)| = 0
    const BSpline s(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 0)});
    // Then the tangent is undefined at t = 0 and both report 0 (tol::tiny_speed)
    EXPECT_EQ(tpsmooth::curvature(s, 0.0), 0.0);
    EXPECT_EQ(tpsmooth::curvature_control_polygon(s, 0.0), 0.0);
}

TEST(Curvature, InvariantUnderReversalReparameterizationAndKnotInsertion) {
    std::mt19937 rng(kSeed + 2);
    for (int degree = 2; degree <= 7; ++degree) {
        for (int c = 0; c < 20; ++c) {
            const BSpline s = random_spline(rng, degree, c % 2 ? 3 : 2);
            const double a = s.t_min();
            const double b = s.t_max();
            const BSpline rev = s.reversed();
            const BSpline rep = s.reparameterized(10.0, 13.5);
            std::uniform_real_distribution<double> at(a, b);
            const double u = at(rng);
            const BSpline ins = s.insert_knot(u, std::min(degree - tpsmooth::multiplicity(s.knots(), u), 2));
            for (int i = 0; i < 10; ++i) {
                const double t = at(rng);
                const double k = tpsmooth::curvature(s, t);
                const double tol = kappa_tolerance(s, t, k);
                // Reversal maps t to a + b - t; the curvature is unsigned: the same.
                EXPECT_NEAR(tpsmooth::curvature(rev, a + b - t), k, tol);
                // The affine map to [10, 13.5] does not change the geometry.
                EXPECT_NEAR(tpsmooth::curvature(rep, 10.0 + (t - a) * 3.5 / (b - a)), k, tol);
                // Boehm insertion changes no point, so no curvature.
                EXPECT_NEAR(tpsmooth::curvature(ins, t), k, tol);
                EXPECT_NEAR(tpsmooth::curvature_control_polygon(ins, t), k, tol);
            }
        }
    }
}

TEST(CurvaturePrecision, SamplesFollowTheHandRule) {
    // Given knots [0,0,0,1,3,3,3] (spans [0,1] and [1,3]) and precision 2
    const BSpline s(2, {0, 0, 0, 1, 3, 3, 3}, {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0)});
    // Then u = a + j(b-a)/2, j = 0, 1 per span, plus the end once: 2*2 + 1 values
    EXPECT_EQ(tpsmooth::precision_samples(s, 2), (std::vector<double>{0, 0.5, 1, 2, 3}));
    // Default precision 5: 5 * 2 + 1
    EXPECT_EQ(tpsmooth::precision_samples(s).size(), 11u);
}

TEST(CurvaturePrecision, EmptySpansAreSkipped) {
    // Given a repeated interior knot 1 (multiplicity 2 = degree): spans [0,1], [1,2]
    const BSpline s(2, {0, 0, 0, 1, 1, 2, 2, 2},
                    {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0), Vec3(4, 0, 0)});
    EXPECT_EQ(tpsmooth::precision_samples(s, 4), (std::vector<double>{0, 0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2}));
}

TEST(CurvaturePrecision, NonPositivePrecisionThrows) {
    const BSpline s = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
    try {
        (void)tpsmooth::precision_samples(s, 0);
        FAIL() << "no throw";
    } catch (const tpsmooth::Error& e) {
        EXPECT_STREQ(e.what(), "curvature precision 0, expected at least 1 sample per span");
    }
    EXPECT_THROW((void)tpsmooth::curvature_stats(s, -1), tpsmooth::Error);
}

TEST(CurvatureStats, AverageIsTheMeanOverThePrecisionSamples) {
    // Second method: curvature() at every precision_samples value, averaged.
    std::mt19937 rng(kSeed + 3);
    for (int degree = 1; degree <= 7; ++degree) {
        for (int c = 0; c < 10; ++c) {
            const BSpline s = random_spline(rng, degree, c % 2 ? 3 : 2);
            for (const int precision : {1, 5, 7}) {
                double sum = 0.0;
                const auto ts = tpsmooth::precision_samples(s, precision);
                for (const double t : ts) sum += tpsmooth::curvature(s, t);
                const double mean = sum / static_cast<double>(ts.size());
                EXPECT_NEAR(tpsmooth::curvature_stats(s, precision).average, mean, 1e-9 * mean)
                    << degree << " " << precision;
                // The average alone: the same value against the same second
                // method, and the very bits of curvature_stats' (the optimizer
                // reports it in place of that).
                EXPECT_NEAR(tpsmooth::curvature_average(s, precision), mean, 1e-9 * mean);
                EXPECT_EQ(tpsmooth::curvature_average(s, precision), tpsmooth::curvature_stats(s, precision).average);
            }
        }
    }
}

TEST(CurvatureStats, MaximumOfParabolaIsAtItsVertex) {
    // Given y = 0.7 x^2, x = -1 + 3t: the maximum 2a = 1.4 is at t = 1/3,
    // between the dense samples i/32, so golden-section search must find it.
    const BSpline s = parabola(0.7, -1.0, 2.0);
    const auto st = tpsmooth::curvature_stats(s);
    EXPECT_NEAR(st.maximum, 1.4, 1e-12);
    // kappa is flat at its maximum (kappa ~ 1.4(1 - 2.94 x^2)): t to about sqrt(eps)
    EXPECT_NEAR(st.t_at_maximum, 1.0 / 3.0, 1e-6);
}

TEST(CurvatureStats, MaximumBoundsEveryDenseSampleAndIsReached) {
    std::mt19937 rng(kSeed + 4);
    for (int degree = 2; degree <= 7; ++degree) {
        for (int c = 0; c < 8; ++c) {
            const BSpline s = random_spline(rng, degree, c % 2 ? 3 : 2);
            const auto st = tpsmooth::curvature_stats(s);
            // Second method: 20001 parameter-uniform evaluations of curvature()
            double brute = 0.0;
            for (int i = 0; i <= 20000; ++i)
                brute = std::max(brute, tpsmooth::curvature(s, s.t_min() + (s.t_max() - s.t_min()) * i / 20000.0));
            EXPECT_GE(st.maximum, brute * (1 - 1e-12)) << degree;
            // and the maximum is really attained where it says; at a knot it may
            // be the limit from the span before (curvature jumps at C1 joints).
            const double t = st.t_at_maximum;
            const double here = std::max(tpsmooth::curvature(s, t),
                                         tpsmooth::curvature(s, std::nextafter(t, s.t_min())));
            EXPECT_NEAR(here, st.maximum, 1e-7 * st.maximum) << degree << " t " << t;
        }
    }
}

TEST(CurvatureStats, DegreeOneIsZero) {
    const BSpline s(1, {0, 0, 1, 2, 2}, {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)});
    const auto st = tpsmooth::curvature_stats(s);
    EXPECT_EQ(st.average, 0.0);
    EXPECT_EQ(st.maximum, 0.0);
}
