// Straight lines rest to rest: the closed-form time-optimal 7-segment time
// (docs/commands.md, "The feed planner").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tpsmooth/feed/planner.hpp"

using namespace tpsmooth;
using namespace tpsmooth::feed;

namespace {

// Independent closed form of the rest-to-rest time of a distance L:
// T = 4 tj + 2 ta + cruise/vp with the textbook case split (peak speed vp,
// jerk time tj, constant-acceleration time ta).
double closed_form_time(double L, const FeedLimits& lim) {
    const double F = lim.feed, A = lim.accel, J = lim.jerk;
    // Distance to reach speed v from rest and stop again: 2 * v * (ramp time) / 2 * 2.
    auto rest_to_rest = [&](double v) {
        const double T = v * J >= A * A ? v / A + A / J : 2.0 * std::sqrt(v / J);
        return v * T;  // two ramps, each of mean speed v/2
    };
    double vp = F;
    if (rest_to_rest(F) > L) {
        // Peak below F: A not reached when L <= 2 A^3/J^2 (vp = (L^2 J / 4)^(1/3)),
        // else vp solves vp (vp/A + A/J) = L.
        const double vA = A * A / J;
        if (rest_to_rest(vA) >= L)
            vp = std::cbrt(L * L * J / 4.0);
        else
            vp = 0.5 * (-A * A / J + std::sqrt(A * A * A * A / (J * J) + 4.0 * A * L));
    }
    const double ramp = vp * J >= A * A ? vp / A + A / J : 2.0 * std::sqrt(vp / J);
    return 2.0 * ramp + (L - rest_to_rest(vp)) / vp;
}

double plan_line(double L, const FeedLimits& lim) {
    const BSpline line = BSpline::line(Vec3(0, 0, 0), Vec3(L * 0.6, L * 0.8, 0));
    return plan(line, lim).time;
}

}  // namespace

TEST(FeedLine, ReferenceTimesAtThePapersLimits) {
    // Closed-form times at the paper's limits (F = 400, A = 4000, J = 20000).
    const FeedLimits lim{};
    EXPECT_NEAR(plan_line(1.0, lim), 0.116960709528515, 1e-9 * 0.117);
    EXPECT_NEAR(plan_line(100.0, lim), 0.542883523318981, 1e-9 * 0.543);
    // "113.137" is 80 sqrt(2) = 2 * 400 * sqrt(400/20000), where F is just reached: 4 sqrt(0.02) s.
    EXPECT_NEAR(plan_line(80.0 * std::sqrt(2.0), lim), 0.565685424949238, 1e-9 * 0.566);
    EXPECT_NEAR(plan_line(1000.0, lim), 2.78284271247462, 1e-9 * 2.78);
}

TEST(FeedLine, ReferenceTimesAtAHighJerk) {
    // J = 1e6, L = 100 mm -> 0.354 s (A reached: vp/A + A/J per ramp);
    // L = 0.128 mm -> 0.016 s (neither A nor F: 4 cbrt(L/(2J)) = 4 * 0.004).
    const FeedLimits lim{.feed = 400, .accel = 4000, .jerk = 1e6};
    EXPECT_NEAR(plan_line(100.0, lim), 0.354, 1e-9 * 0.354);
    EXPECT_NEAR(plan_line(0.128, lim), 0.016, 1e-9 * 0.016);
}

TEST(FeedLine, ManyLengthsMatchTheClosedForm) {
    // Short moves (neither A nor F), medium (A but not F with high A^2/J), long (cruise).
    for (const FeedLimits& lim : {FeedLimits{}, FeedLimits{.feed = 400, .accel = 4000, .jerk = 1e6},
                                  FeedLimits{.feed = 50, .accel = 100, .jerk = 1e5}})
        for (double L : {1e-4, 0.01, 0.128, 0.5, 1.0, 3.3, 10.0, 56.0, 100.0, 113.137, 200.0, 1000.0, 5e4}) {
            const double expect = closed_form_time(L, lim);
            EXPECT_NEAR(plan_line(L, lim), expect, 1e-9 * expect) << "L = " << L << " J = " << lim.jerk;
        }
}

TEST(FeedLine, ClosedFormAgreesWithTheReferenceTimes) {
    // The test's own closed form reproduces the reference times above (guards the guard).
    EXPECT_NEAR(closed_form_time(100.0, {}), 0.542883523318981, 1e-13);
    EXPECT_NEAR(closed_form_time(1000.0, {}), 2.78284271247462, 1e-12);
}

TEST(FeedLine, CubicWithUnevenParameterStillExact) {
    // A line as a cubic with clustered control points (speed varies along t):
    // arc length and time are still those of length 10 (closed form).
    const BSpline s(3, {0, 0, 0, 0, 1, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(1, 0, 0), Vec3(10, 0, 0)});
    const PlanResult r = plan(s, {});
    EXPECT_NEAR(r.length, 10.0, 1e-12);
    EXPECT_NEAR(r.time, closed_form_time(10.0, {}), 1e-9 * r.time);
}
