// The planner on curved paths: cruise on arcs, bounds on random paths,
// the acceleration-only lower bound, continuity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "tpsmooth/bspline/arc.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/planner.hpp"

using namespace tpsmooth;
using namespace tpsmooth::feed;

namespace {

const FeedLimits paper{};

// A seeded random wiggly path: `n` points 2 mm apart in x, y in [-amp, amp],
// interpolated by a cubic (many curvature peaks of different heights).
BSpline random_path(unsigned seed, int n = 40, double amp = 1.0) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> y(-amp, amp);
    std::vector<Vec3> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(2.0 * i, y(rng), 0.0);
    return interpolate_cubic(pts);
}

// The biggest ratio of planned speed to vlim at the planner's samples, and
// of |a|/A, |j|/J on a fine time grid.
struct Excess {
    double vlim = 0, accel = 0, jerk = 0;
};
Excess excess(const PlanResult& r, const FeedLimits& lim) {
    Excess e;
    for (std::size_t k = 0; k < r.vlim.s.size(); ++k)
        e.vlim = std::max(e.vlim, r.plan.speed_at(r.vlim.s[k]) / r.vlim.vlim[k]);
    for (const ProfileSample& p : r.plan.sample(1e-4)) {
        e.accel = std::max(e.accel, std::abs(p.state.a) / lim.accel);
        e.jerk = std::max(e.jerk, std::abs(p.state.j) / lim.jerk);
    }
    return e;
}

}  // namespace

// Slowest and fastest planned speed over the middle half of the path.
std::pair<double, double> middle_speed_range(const PlanResult& r) {
    double lo = INFINITY, hi = 0.0;
    for (const ProfileSample& p : r.plan.sample(1e-4))
        if (p.state.s > 0.25 * r.length && p.state.s < 0.75 * r.length) {
            lo = std::min(lo, p.state.v);
            hi = std::max(hi, p.state.v);
        }
    return {lo, hi};
}

TEST(FeedPlanner, ArcCruiseEqualsVlim) {
    // Given a long circular arc, radius 10 mm: kappa = 0.1 /mm, vlim = min(400, sqrt(4000/0.1) = 200,
    // cbrt(20000/0.01) = 125.99) = 125.99 mm/s (the jerk term binds for radii below A^3/J^2 = 160 mm).
    const Arc arc{Vec3(0, 0, 0), 10.0, 0.0, 6.0 * std::numbers::pi};
    const BSpline s = arc_to_cubic(arc, 1e-7);
    const PlanResult r = plan(s, paper);
    const double expect = std::cbrt(20000.0 / 0.01);
    // Then the middle of the arc is a cruise at vlim: the cubic approximation of the circle wobbles
    // kappa by ~1e-4 relative (vlim by 2/3 of that), the speed follows within that.
    const auto [lo, hi] = middle_speed_range(r);
    EXPECT_NEAR(lo, expect, 1e-4 * expect);
    EXPECT_NEAR(hi, expect, 1e-4 * expect);
    EXPECT_NEAR(r.vlim_min, expect, 1e-4 * expect);
    EXPECT_LE(excess(r, paper).vlim, 1.0 + 1e-9);
}

TEST(FeedPlanner, ArcWhereAccelerationBindsCruisesAtSqrtAOverKappa) {
    // Radius 10 mm with J = 1e7: sqrt(A kappa^-1) = 200 < cbrt(J/kappa^2) = 1000, so vlim = 200 mm/s.
    // With this jerk the ramp out of each wobble minimum of the cubic arc (a = 0 there) rises faster
    // than the wobble, so those nodes sit a little lower: 0.5 % allowed.
    const FeedLimits lim{.feed = 400, .accel = 4000, .jerk = 1e7};
    const BSpline s = arc_to_cubic({Vec3(0, 0, 0), 10.0, 0.0, 4.0 * std::numbers::pi}, 1e-7);
    const PlanResult r = plan(s, lim);
    const auto [lo, hi] = middle_speed_range(r);
    EXPECT_NEAR(lo, 200.0, 5e-3 * 200.0);
    EXPECT_NEAR(hi, 200.0, 1e-4 * 200.0);
}

TEST(FeedPlanner, RandomPathsStayUnderVlimAccelJerk) {
    for (unsigned seed = 1; seed <= 12; ++seed) {
        const BSpline s = random_path(seed, 30, seed % 3 == 0 ? 3.0 : 0.7);
        for (const FeedLimits& lim : {paper, FeedLimits{.feed = 200, .accel = 1000, .jerk = 1e6}}) {
            const PlanResult r = plan(s, lim);
            const Excess e = excess(r, lim);
            EXPECT_LE(e.vlim, 1.0 + 1e-9) << "seed " << seed;
            EXPECT_LE(e.accel, 1.0 + 1e-9) << "seed " << seed;
            EXPECT_LE(e.jerk, 1.0 + 1e-9) << "seed " << seed;
            // And never faster than the acceleration-only bound (no jerk limit).
            EXPECT_GE(r.time, acceleration_only_time(r.vlim, lim)) << "seed " << seed;
        }
    }
}

TEST(FeedPlanner, VlimHoldsBetweenSamplesToTheSamplingResolution) {
    // Second method: the true vlim (kernel curvature through the arc-length map) at every servo
    // sample; between vlim samples the guarantee is the sampling's 1 % chord tolerance.
    const BSpline s = random_path(7, 25, 1.5);
    const PlanResult r = plan(s, paper);
    const ArcLengthMap map(s);
    double worst = 0.0;
    for (const ProfileSample& p : r.plan.sample(1e-3))
        worst = std::max(worst, p.state.v / velocity_limit(curvature(s, map.t_at(p.state.s)), paper));
    EXPECT_LE(worst, 1.0 + 0.01);
}

TEST(FeedPlanner, ProfileOfTooManySamplesIsAnError) {
    // Given a plan of ~0.4 s; when sampled at a period that would give more
    // than max_profile_samples (5e7) samples, down to 1e-300 s, whose count
    // does not fit an integer; then an Error names the period, and nothing
    // is sampled (1e-300 s used to give 2 samples: the cast of 4e299 to an
    // integer is undefined, and was 0 here).
    const PlanResult r = plan(BSpline::line(Vec3(0, 0, 0), Vec3(40, 0, 0)), paper);
    const double total = r.plan.time();
    ASSERT_GT(total, 0.1);
    for (double dt : {total / 6e7, 1e-12, 1e-300, 5e-324}) {
        try {
            (void)r.plan.sample(dt);
            ADD_FAILURE() << "dt " << dt << " was sampled";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("sampling period"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("at most 5e+07"), std::string::npos) << e.what();
        }
    }
    // 1000.5 periods: samples at 0 .. 1000 dt and the end.
    EXPECT_EQ(r.plan.sample(total / 1000.5).size(), 1002U);
}

TEST(FeedPlanner, ProfileIsContinuousMonotoneAndEndsAtRest) {
    const BSpline s = random_path(3, 30, 2.0);
    const PlanResult r = plan(s, paper);
    const double dt = 1e-5;
    const auto samples = r.plan.sample(dt);
    ASSERT_GT(samples.size(), 10u);
    EXPECT_EQ(samples.front().state.v, 0.0);
    EXPECT_EQ(samples.front().state.s, 0.0);
    for (std::size_t i = 1; i < samples.size(); ++i) {
        const MotionState &a = samples[i - 1].state, &b = samples[i].state;
        EXPECT_GE(b.s, a.s);
        // |dv| <= A dt and |da| <= J dt: speed and acceleration have no jumps.
        EXPECT_LE(std::abs(b.v - a.v), paper.accel * dt * (1 + 1e-9) + 1e-12);
        EXPECT_LE(std::abs(b.a - a.a), paper.jerk * dt * (1 + 1e-9) + 1e-9);
    }
    EXPECT_DOUBLE_EQ(samples.back().t, r.time);
    EXPECT_EQ(samples.back().state.v, 0.0);
    EXPECT_NEAR(samples.back().state.s, arc_length(s), 1e-9);
    // The state just before the end is nearly at rest too (a continuous approach).
    EXPECT_LT(r.plan.at(r.time - 1e-4).v, 1e-3);
}

TEST(FeedPlanner, ReversedPathTakesTheSameTime) {
    // vlim(s) of the reversed path is vlim(L - s); rest to rest the plan mirrors it.
    const BSpline s = random_path(5, 20, 1.0);
    const double t1 = plan(s, paper).time, t2 = plan(s.reversed(), paper).time;
    EXPECT_NEAR(t1, t2, 1e-6 * t1);
}

TEST(FeedPlanner, SmallerCurvatureIsNeverSlower) {
    // Same points, wiggle halved: vlim is higher everywhere near the peaks; the time drops.
    const PlanResult a = plan(random_path(11, 30, 1.0), paper);
    const PlanResult b = plan(random_path(11, 30, 0.5), paper);
    EXPECT_LT(b.time, a.time);
}

TEST(FeedPlanner, InvalidLimitsThrow) {
    const BSpline s = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
    EXPECT_THROW(plan(s, FeedLimits{.feed = 0}), Error);
    EXPECT_THROW(plan(s, FeedLimits{.feed = 400, .accel = -1}), Error);
    EXPECT_THROW(plan(s, FeedLimits{.feed = 400, .accel = 4000, .jerk = INFINITY}), Error);
    try {
        plan(s, FeedLimits{.feed = 0});
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("feed limit 0 mm/s, expected a positive finite number"), std::string::npos)
            << e.what();
    }
}

TEST(FeedPlanner, ResultReportsVlimMinimumAndFeedrate) {
    // A line then a tight arc: vlim min is the arc's, at an s inside the arc.
    const BSpline s = arc_to_cubic({Vec3(0, 0, 0), 2.0, 0.0, std::numbers::pi}, 1e-7);
    const PlanResult r = plan(s, paper);
    // kappa = 0.5: vlim = cbrt(20000/0.25) = 43.09 mm/s (jerk binds; sqrt(8000) = 89.4).
    EXPECT_NEAR(r.vlim_min, std::cbrt(80000.0), 1e-3 * 43.09);
    EXPECT_GE(r.vlim_min_s, 0.0);
    EXPECT_LE(r.vlim_min_s, r.length);
    EXPECT_NEAR(r.feedrate_avg, r.length / r.time, 1e-12);
    EXPECT_NEAR(r.length, 2.0 * std::numbers::pi, 1e-6);
}
