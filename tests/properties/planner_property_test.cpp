// Property: on random paths under random limits, the feed planner never
// exceeds F, A or J (checked on every segment's closed form and again on a
// sampled profile), stays under vlim at its samples, and never takes less
// time than the acceleration-only bound or than length / F.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "properties/property_cases.hpp"
#include "support/random_spline.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/feed/planner.hpp"

namespace {

using namespace tpsmooth;
using namespace tpsmooth::feed;
using tpsmooth::test::CaseCounter;

double log_uniform(std::mt19937& rng, double lo, double hi) {
    return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

// Half the cases a random clamped spline of the test helper (repeated knots,
// corners), half a cubic through 3..30 noisy points (a CAM-like path).
BSpline random_path(std::mt19937& rng, int k) {
    if (k % 2 == 0) return tpsmooth::test::random_spline(rng, std::uniform_int_distribution<int>(1, 5)(rng), 2 + k % 4 / 2);
    const int n = std::uniform_int_distribution<int>(3, 30)(rng);
    const double step = log_uniform(rng, 0.1, 5.0), noise = log_uniform(rng, 1e-3, 2.0);
    std::uniform_real_distribution<double> y(-noise, noise);
    std::vector<Vec3> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(step * i, y(rng), k % 3 == 0 ? y(rng) : 0.0);
    return interpolate_cubic(pts, k % 3 == 0 ? 3 : 2);
}

}  // namespace

TEST(PropertyPlanner, NeverExceedsFeedAccelJerkNorBeatsTheAccelerationOnlyBound) {
    CaseCounter cases("planner limits and lower bound");
    std::mt19937 rng(4000);
    const int n = tpsmooth::test::cases_for(tpsmooth::test::planned::planner);
    constexpr double slack = 1.0 + 1e-9;  // rounding of the closed forms
    for (int k = 0; k < n; ++k) {
        const BSpline path = random_path(rng, k);
        const FeedLimits lim{log_uniform(rng, 10.0, 1000.0), log_uniform(rng, 100.0, 1e5), log_uniform(rng, 1e3, 1e7)};
        SCOPED_TRACE(::testing::Message() << "case " << k << " F " << lim.feed << " A " << lim.accel << " J "
                                          << lim.jerk << " degree " << path.degree() << " n " << path.size());
        const PlanResult r = plan(path, lim);
        // Closed forms of every segment.
        for (const Segment& seg : r.plan.segments()) {
            ASSERT_LE(seg.vp, lim.feed * slack);
            ASSERT_LE(std::max(seg.v0, seg.v1), seg.vp * slack);
            ASSERT_LE(seg.up.peak_accel, lim.accel * slack);
            ASSERT_LE(seg.down.peak_accel, lim.accel * slack);
            ASSERT_LE(seg.up.jerk, lim.jerk * slack);
            ASSERT_LE(seg.down.jerk, lim.jerk * slack);
        }
        // The motion itself, sampled at about 2000 instants.
        double vmax = 0, amax = 0, jmax = 0;
        for (const ProfileSample& p : r.plan.sample(r.time / 2000.0)) {
            vmax = std::max(vmax, p.state.v);
            amax = std::max(amax, std::abs(p.state.a));
            jmax = std::max(jmax, std::abs(p.state.j));
            ASSERT_GE(p.state.v, -1e-9 * lim.feed);
        }
        ASSERT_LE(vmax, lim.feed * slack);
        ASSERT_LE(amax, lim.accel * slack);
        ASSERT_LE(jmax, lim.jerk * slack);
        for (std::size_t i = 0; i < r.vlim.s.size(); ++i) ASSERT_LE(r.plan.speed_at(r.vlim.s[i]), r.vlim.vlim[i] * slack);
        // Lower bounds: no jerk limit, and the feed alone.
        ASSERT_GE(r.time, acceleration_only_time(r.vlim, lim) * (1.0 - 1e-12));
        ASSERT_GE(r.time, r.length / lim.feed * (1.0 - 1e-12));
        ASSERT_NEAR(r.plan.length(), r.length, 1e-9 * std::max(1.0, r.length));
        ++cases;
    }
    EXPECT_EQ(cases.count(), n);
}
