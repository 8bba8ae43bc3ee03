// Tangent discontinuities (corners at knots): the speed a controller can keep
// while blending the corner within a tolerance (feed::corner_velocity_limit).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tpsmooth/feed/planner.hpp"

using namespace tpsmooth;
using namespace tpsmooth::feed;

namespace {

// The degree-1 path (0,0) -> (50,0) -> the point 50 mm on at `turn` radians.
BSpline corner_path(double turn) {
    const Vec3 corner(50, 0, 0), end = corner + 50.0 * Vec3(std::cos(turn), std::sin(turn), 0);
    return BSpline(1, {0, 0, 50, 100, 100}, {Vec3(0, 0, 0), corner, end}, 2);
}

PlanOptions with_tolerance(double delta) {
    PlanOptions o;
    o.sampling.corner_tolerance = delta;
    return o;
}

}  // namespace

// Hand computation: a 90-degree corner within 0.01 mm takes the arc of radius
// r = 0.01 cos 45 / (1 - cos 45) = 0.0241421 mm (it touches both legs and
// passes 0.01 mm from the corner point); on it sqrt(A r) = 9.827 mm/s and
// cbrt(J r^2) = cbrt(11.657) = 2.267395 mm/s, so jerk sets the speed.
TEST(FeedCorner, SpeedIsThatOfTheLargestArcWithinTheTolerance) {
    const FeedLimits lim{};
    const double r = 0.01 * std::cos(std::numbers::pi / 4) / (1 - std::cos(std::numbers::pi / 4));
    EXPECT_NEAR(r, 0.0241421356, 1e-9);
    EXPECT_NEAR(corner_velocity_limit(std::numbers::pi / 2, 0.01, lim), std::cbrt(20000.0 * r * r), 1e-12);
    EXPECT_NEAR(corner_velocity_limit(std::numbers::pi / 2, 0.01, lim), 2.267395, 1e-6);
    // A slight corner does not slow: 0.1 degree within 0.01 mm is an arc of
    // r = 0.08 / theta^2 = 2626 mm, vlim min(400, 3241, 5172) = F.
    EXPECT_EQ(corner_velocity_limit(0.1 * std::numbers::pi / 180, 0.01, lim), 400.0);
    // No turn, no tolerance, a reversal.
    EXPECT_EQ(corner_velocity_limit(0.0, 0.01, lim), 400.0);
    EXPECT_EQ(corner_velocity_limit(std::numbers::pi / 2, 0.0, lim), 0.0);
    EXPECT_NEAR(corner_velocity_limit(std::numbers::pi, 0.01, lim), 0.0, 1e-9);  // cos(pi/2) is 6e-17, not 0
}

// The plan slows to the corner's limit there; with no tolerance it stops, so
// the two legs are each a rest-to-rest move of 50 mm (closed form below).
TEST(FeedCorner, PlanStopsAtACornerWithoutToleranceAndSlowsWithOne) {
    const FeedLimits lim{};
    // F J = 8e6 < A^2 = 1.6e7: A is not reached; each ramp to F takes
    // 2 sqrt(F/J) = 0.2828 s at mean speed F/2, so both cover F * ramp =
    // 113.1 mm > 50 mm: F is not reached either, and the peak is
    // vp = (L^2 J / 4)^(1/3), the time 4 sqrt(vp / J) (line_test.cpp).
    ASSERT_LT(400.0 * 20000.0, 4000.0 * 4000.0);
    const double vp = std::cbrt(50.0 * 50.0 * 20000.0 / 4.0);
    const double leg = 4.0 * std::sqrt(vp / 20000.0);
    const PlanResult stop = plan(corner_path(std::numbers::pi / 2), lim, with_tolerance(0.0));
    EXPECT_NEAR(stop.time, 2.0 * leg, 1e-9 * 2.0 * leg);
    EXPECT_NEAR(stop.plan.speed_at(50.0), 0.0, 1e-6);

    const PlanResult blend = plan(corner_path(std::numbers::pi / 2), lim, with_tolerance(0.01));
    EXPECT_LE(blend.plan.speed_at(50.0), 2.267395 + 1e-6);
    EXPECT_NEAR(blend.vlim_min, 2.267395, 1e-6);
    EXPECT_NEAR(blend.vlim_min_s, 50.0, 1e-9);
    EXPECT_LT(blend.time, stop.time);
    // A straight joint (the same path without the turn) keeps full speed:
    // the 100 mm line, 0.542883523318981 s (the closed form, line_test.cpp).
    EXPECT_NEAR(plan(corner_path(0.0), lim, with_tolerance(0.0)).time, 0.542883523318981, 1e-9);
}
