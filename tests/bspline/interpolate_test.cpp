#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

using tpsmooth::BSpline;
using tpsmooth::chord_length_parameters;
using tpsmooth::interpolate_cubic;
using tpsmooth::InterpolationEnds;
using tpsmooth::InvalidArgument;
using tpsmooth::polyline;
using tpsmooth::Vec3;
using tpsmooth::without_repeated_points;

namespace {

// Seeded random points with uneven spacing (steps from 1e-3 to 10 mm), so the
// tridiagonal system sees badly graded knots.
std::vector<Vec3> random_points(std::size_t n, unsigned seed, bool planar) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> dir(-1.0, 1.0);
    std::uniform_real_distribution<double> log_step(-3.0, 1.0);
    std::vector<Vec3> p{Vec3(100.0, -50.0, planar ? 0.0 : 5.0)};
    for (std::size_t i = 1; i < n; ++i) {
        Vec3 d(dir(rng), dir(rng), planar ? 0.0 : dir(rng));
        d.normalize();
        p.push_back(p.back() + std::pow(10.0, log_step(rng)) * d);
    }
    return p;
}

double scale_of(const std::vector<Vec3>& p) {
    double s = 1.0;
    for (const Vec3& q : p) s = std::max(s, q.cwiseAbs().maxCoeff());
    return s;
}

}  // namespace

TEST(Interpolate, ChordLengthParametersAreCumulativeDistances) {
    // Given a 3-4-5 step then a unit step, when parameterized, then the hand sums 0, 5, 6.
    const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(3, 4, 0), Vec3(3, 5, 0)};
    const auto t = chord_length_parameters(p);
    ASSERT_EQ(t.size(), 3u);
    EXPECT_DOUBLE_EQ(t[0], 0.0);
    EXPECT_DOUBLE_EQ(t[1], 5.0);
    EXPECT_DOUBLE_EQ(t[2], 6.0);
}

TEST(Interpolate, PassesThroughEveryPoint) {
    // Given uneven random points in 2-D and 3-D, when interpolated, then C(t_i) = Q_i
    // to 1e-12 relative to the coordinate scale, and n points give n + 2 control points.
    for (bool planar : {true, false}) {
        const auto p = random_points(500, planar ? 1u : 2u, planar);
        const BSpline s = interpolate_cubic(p, planar ? 2 : 3);
        EXPECT_EQ(s.degree(), 3);
        EXPECT_EQ(s.size(), p.size() + 2);
        const auto t = chord_length_parameters(p);
        const double tol = 1e-12 * scale_of(p);
        for (std::size_t i = 0; i < p.size(); ++i)
            ASSERT_LE((s.eval(t[i]) - p[i]).norm(), tol) << "point " << i;
        EXPECT_EQ(s.front(), p.front());
        EXPECT_EQ(s.back(), p.back());
    }
}

TEST(Interpolate, MillionPointsPassThrough) {
    // Given 10^6 uneven points, when interpolated, then every 997th point is hit to 1e-12 relative.
    const auto p = random_points(1'000'000, 3u, true);
    const BSpline s = interpolate_cubic(p, 2);
    const auto t = chord_length_parameters(p);
    const double tol = 1e-12 * scale_of(p);
    for (std::size_t i = 0; i < p.size(); i += 997) ASSERT_LE((s.eval(t[i]) - p[i]).norm(), tol) << "point " << i;
}

TEST(Interpolate, CollinearPointsGiveAStraightLine) {
    // Given unevenly spaced points on one line, when interpolated, then every control point
    // lies on that line (the solve is affine-invariant) and the curve never leaves it.
    const Vec3 a(1, 2, 3);
    const Vec3 dir = Vec3(2, -1, 0.5).normalized();
    std::vector<Vec3> p;
    for (double s : {0.0, 0.1, 0.15, 2.0, 2.01, 7.0, 9.5}) p.push_back(a + s * dir);
    const BSpline c = interpolate_cubic(p, 3);
    for (const Vec3& q : c.control_points()) EXPECT_LE((q - a).cross(dir).norm(), 1e-13);
    for (int i = 0; i <= 100; ++i) {
        const Vec3 q = c.eval(c.t_min() + (c.t_max() - c.t_min()) * i / 100.0);
        EXPECT_LE((q - a).cross(dir).norm(), 1e-13);
    }
}

TEST(Interpolate, TwoPointsGiveEquallySpacedLine) {
    // Given two points, when interpolated (natural ends), then 4 control points at thirds.
    const Vec3 a(0, 0, 0);
    const Vec3 b(3, 6, 0);
    const std::vector<Vec3> p{a, b};
    const BSpline c = interpolate_cubic(p);
    ASSERT_EQ(c.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
        EXPECT_LE((c.control_points()[i] - (a + (b - a) * static_cast<double>(i) / 3.0)).norm(), 1e-14);
}

TEST(Interpolate, NaturalEndsHaveZeroSecondDerivative) {
    // Given random points and no end tangents, then r'' = 0 at both ends (relative to the
    // second-derivative scale, which is the largest |r''| at an interior knot).
    const auto p = random_points(50, 4u, false);
    const BSpline s = interpolate_cubic(p, 3);
    double scale = 0.0;
    for (double u : s.breakpoints()) scale = std::max(scale, s.derivative_at(u, 2).norm());
    EXPECT_LE(s.derivative_at(s.t_min(), 2).norm(), 1e-10 * scale);
    EXPECT_LE(s.derivative_at(s.t_max(), 2).norm(), 1e-10 * scale);
    EXPECT_GT(scale, 0.0);
}

TEST(Interpolate, GivenTangentsAreRespected) {
    // Given tangents (not unit length), then r' at each end is the unit direction.
    const auto p = random_points(20, 5u, true);
    InterpolationEnds ends;
    ends.start_tangent = Vec3(3, 4, 0);    // unit (0.6, 0.8)
    ends.end_tangent = Vec3(0, -2, 0);     // unit (0, -1)
    const BSpline s = interpolate_cubic(p, 2, ends);
    EXPECT_LE((s.derivative_at(s.t_min(), 1) - Vec3(0.6, 0.8, 0)).norm(), 1e-12);
    EXPECT_LE((s.derivative_at(s.t_max(), 1) - Vec3(0, -1, 0)).norm(), 1e-12);
    // Only the start given: the end stays natural.
    InterpolationEnds start_only;
    start_only.start_tangent = Vec3(1, 0, 0);
    const BSpline s2 = interpolate_cubic(p, 2, start_only);
    EXPECT_LE((s2.derivative_at(s2.t_min(), 1) - Vec3(1, 0, 0)).norm(), 1e-12);
    EXPECT_LE(s2.derivative_at(s2.t_max(), 2).norm(), 1e-9);
    const auto t = chord_length_parameters(p);
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_LE((s.eval(t[i]) - p[i]).norm(), 1e-10);
}

TEST(Interpolate, ZeroTangentIsRejected) {
    const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0)};
    InterpolationEnds ends;
    ends.start_tangent = Vec3::Zero();
    EXPECT_THROW(interpolate_cubic(p, 2, ends), InvalidArgument);
}

TEST(Interpolate, RepeatedPointsAreDropped) {
    // Given a list with repeats (exact and within tol::same_point), then they are dropped
    // and the spline equals the one through the distinct points.
    const double e = tpsmooth::tol::same_point / 10.0;
    const std::vector<Vec3> with{Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1 + e, 0, 0),
                                 Vec3(2, 1, 0), Vec3(3, 1, 0), Vec3(3, 1, 0)};
    const std::vector<Vec3> distinct{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(3, 1, 0)};
    const auto w = without_repeated_points(with);
    ASSERT_EQ(w.size(), 4u);
    const BSpline a = interpolate_cubic(with);
    const BSpline b = interpolate_cubic(distinct);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LE((a.control_points()[i] - b.control_points()[i]).norm(), 1e-15);
}

TEST(Interpolate, PolylineSharesTheCubicsBreakpoints) {
    // Given random points, then the polyline is degree 1 through the points with exactly
    // the cubic's distinct knot values.
    const auto p = random_points(30, 6u, false);
    const BSpline c = interpolate_cubic(p, 3);
    const BSpline l = polyline(p, 3);
    EXPECT_EQ(l.degree(), 1);
    EXPECT_EQ(l.size(), p.size());
    EXPECT_EQ(l.breakpoints(), c.breakpoints());
    const auto t = chord_length_parameters(p);
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_LE((l.eval(t[i]) - p[i]).norm(), 1e-12 * scale_of(p));
}

TEST(Interpolate, ReversedPointsGiveTheReversedCurve) {
    // Given points and their reverse, then interpolating the reverse equals reversing the
    // interpolant (chord lengths are symmetric), sampled at 200 parameters.
    const auto p = random_points(40, 7u, true);
    std::vector<Vec3> r(p.rbegin(), p.rend());
    const BSpline a = interpolate_cubic(p).reversed();
    const BSpline b = interpolate_cubic(r);
    ASSERT_NEAR(a.t_max() - a.t_min(), b.t_max() - b.t_min(), 1e-12);
    for (int i = 0; i <= 200; ++i) {
        const double f = i / 200.0;
        const Vec3 pa = a.eval(a.t_min() + f * (a.t_max() - a.t_min()));
        const Vec3 pb = b.eval(b.t_min() + f * (b.t_max() - b.t_min()));
        EXPECT_LE((pa - pb).norm(), 1e-10) << f;
    }
}

TEST(Interpolate, TooFewPointsThrow) {
    const std::vector<Vec3> none;
    const std::vector<Vec3> one{Vec3(1, 1, 0)};
    const std::vector<Vec3> same{Vec3(1, 1, 0), Vec3(1, 1, 0)};
    EXPECT_THROW(interpolate_cubic(none), InvalidArgument);
    EXPECT_THROW(interpolate_cubic(one), InvalidArgument);
    EXPECT_THROW(polyline(one), InvalidArgument);
    try {
        interpolate_cubic(same);
        FAIL() << "expected InvalidArgument";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("expected at least 2"), std::string::npos) << e.what();
    }
}

TEST(Interpolate, PlanarRequiresZeroZ) {
    const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(1, 0, 1)};
    EXPECT_THROW(interpolate_cubic(p, 2), InvalidArgument);
    EXPECT_NO_THROW(interpolate_cubic(p, 3));
}
