// The tolerance band of eq. 3.2: offsets +-rho along the unit normal.
#include <gtest/gtest.h>

#include <random>

#include "tpsmooth/band/tolerance_band.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;

namespace {

constexpr unsigned kSeed = 32;

BSpline random_planar(std::mt19937& rng, int degree, double z, int dim) {
    std::uniform_real_distribution<double> coord(-10.0, 10.0), len(0.2, 1.0);
    const int n = degree + 1 + std::uniform_int_distribution<int>(0, 6)(rng);
    std::vector<double> interior;
    double t = 0.0;
    for (int i = 0; i < n - degree - 1; ++i) interior.push_back(t += len(rng));
    std::vector<Vec3> pts(static_cast<std::size_t>(n));
    for (auto& p : pts) p = Vec3(coord(rng), coord(rng), z);
    return BSpline(degree, tpsmooth::clamped_knots(degree, 0.0, t + len(rng), interior), pts, dim);
}

}  // namespace

TEST(ToleranceBand, LineOffsetsByHand) {
    // Given the line (0,0) -> (2,0): r' = (2, 0), so n = (y', -x')/|r'| = (0, -1)
    const BSpline s = BSpline::line(Vec3(0, 0, 0), Vec3(2, 0, 0));
    // When rho = 0.25 at t = 0.5 (point (1, 0))
    const auto b = tpsmooth::band_points(s, 0.5, 0.25);
    // Then plus is on the right of travel, minus on the left
    EXPECT_DOUBLE_EQ(b.plus.x(), 1.0);
    EXPECT_DOUBLE_EQ(b.plus.y(), -0.25);
    EXPECT_DOUBLE_EQ(b.minus.x(), 1.0);
    EXPECT_DOUBLE_EQ(b.minus.y(), 0.25);
}

TEST(ToleranceBand, OffsetsAreAtDistanceRhoAndPerpendicular) {
    std::mt19937 rng(kSeed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int degree = 1; degree <= 7; ++degree) {
        for (int c = 0; c < 20; ++c) {
            // Given planar splines: 2-D, and 3-D at constant z = 5 (planar, allowed)
            const bool three = c % 2 == 1;
            const BSpline s = random_planar(rng, degree, three ? 5.0 : 0.0, three ? 3 : 2);
            for (int i = 0; i < 10; ++i) {
                const double t = s.t_min() + unit(rng) * (s.t_max() - s.t_min());
                const double rho = 0.01 + unit(rng);
                const auto d = s.derivatives(t, 1);
                const auto b = tpsmooth::band_points(s, t, rho);
                // Then both offsets are rho from the curve point (closed form of eq. 3.2)
                EXPECT_NEAR((b.plus - d[0]).norm(), rho, 1e-12);
                EXPECT_NEAR((b.minus - d[0]).norm(), rho, 1e-12);
                // perpendicular to the tangent, in the plane of the path
                const Vec3 tangent = d[1].normalized();
                EXPECT_NEAR((b.plus - d[0]).dot(tangent), 0.0, 1e-12);
                EXPECT_NEAR((b.minus - d[0]).dot(tangent), 0.0, 1e-12);
                EXPECT_NEAR(b.plus.z(), s.front().z(), 1e-12);  // de Boor rounds 5 to 5 + ulp
                // and symmetric about the curve point
                EXPECT_NEAR(((b.plus + b.minus) / 2 - d[0]).norm(), 0.0, 1e-12);
                // plus on the right of travel: (x', y') x (plus - P) has z < 0
                const Vec3 off = b.plus - d[0];
                EXPECT_LT(d[1].x() * off.y() - d[1].y() * off.x(), 0.0);
            }
        }
    }
}

TEST(ToleranceBand, StationaryPointUsesTheNextDerivative) {
    // Given a quadratic with P0 = P1: r'(0) = 0, r''(0) = 2(P2 - 2P1 + P0) = (2, 0)
    const BSpline s(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0)});
    const auto b = tpsmooth::band_points(s, 0.0, 0.5);
    // Then the tangent is the limit direction (1, 0) and the normal (0, -1)
    EXPECT_NEAR(b.plus.y(), -0.5, 1e-15);
    EXPECT_NEAR(b.minus.y(), 0.5, 1e-15);
}

TEST(ToleranceBand, NonPlanarSplineIsUnsupported) {
    // Given a 3-D line rising from z = 0 to z = 1
    const BSpline s = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 1), 3);
    try {
        (void)tpsmooth::band_points(s, 0.5, 0.1);
        FAIL() << "no throw";
    } catch (const tpsmooth::Unsupported& e) {
        EXPECT_STREQ(e.what(),
                     "tolerance band of a non-planar 3-D spline (z from 0 to 1), expected a planar path (eq. 3.2 "
                     "needs the plane's normal)");
    }
}

TEST(ToleranceBand, PointSplineHasNoNormal) {
    // Given a degenerate spline: every control point the same
    const BSpline s(2, {0, 0, 0, 1, 1, 1}, {Vec3(1, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 0)});
    EXPECT_THROW((void)tpsmooth::band_points(s, 0.5, 0.1), tpsmooth::Unsupported);
}
