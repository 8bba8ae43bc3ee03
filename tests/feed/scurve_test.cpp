// Jerk-limited ramps and segments against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <utility>

#include "tpsmooth/feed/scurve.hpp"

using namespace tpsmooth::feed;

namespace {
const FeedLimits paper{};  // 400 mm/s, 4000 mm/s^2, 20000 mm/s^3 (paper section 4)
}

TEST(FeedScurve, RampBelowA2OverJNeverReachesA) {
    // Given 0 -> 400 mm/s with A^2/J = 800 mm/s > 400 (a ramp reaches A only above A^2/J): tj = sqrt(400/20000),
    // peak a = J tj = 2828.43 mm/s^2, duration 2 tj = 0.28284 s, distance 200 * 0.28284 = 56.57 mm.
    const Ramp r = Ramp::make(0.0, 400.0, paper.accel, paper.jerk);
    EXPECT_NEAR(r.peak_accel, 20000.0 * std::sqrt(0.02), 1e-9);
    EXPECT_NEAR(r.duration(), 2.0 * std::sqrt(0.02), 1e-15);
    EXPECT_NEAR(r.distance(), 400.0 * std::sqrt(0.02), 1e-12);
    EXPECT_EQ(r.ta, 0.0);
}

TEST(FeedScurve, RampAboveA2OverJHoldsA) {
    // Given 100 -> 1100 mm/s (change 1000 > 800): tj = A/J = 0.2 s, ta = 1000/4000 - 0.2 = 0.05 s,
    // distance = mean speed 600 * 0.45 s = 270 mm (hand computation).
    const Ramp r = Ramp::make(100.0, 1100.0, paper.accel, paper.jerk);
    EXPECT_DOUBLE_EQ(r.tj, 0.2);
    EXPECT_NEAR(r.ta, 0.05, 1e-15);
    EXPECT_NEAR(r.distance(), 270.0, 1e-12);
    // The state at the end is the target, at rest in acceleration; the midpoint speed is the mean.
    const MotionState end = r.at(r.duration());
    EXPECT_NEAR(end.v, 1100.0, 1e-12);
    EXPECT_NEAR(end.a, 0.0, 1e-12);
    EXPECT_NEAR(end.s, 270.0, 1e-12);
    EXPECT_NEAR(r.at(0.5 * r.duration()).v, 600.0, 1e-12);
}

TEST(FeedScurve, RampStateIsContinuousAcrossPhases) {
    // Position, speed and acceleration agree on both sides of each phase joint.
    const Ramp r = Ramp::make(300.0, 20.0, paper.accel, paper.jerk);
    for (double tj : {r.tj, r.tj + r.ta}) {
        const MotionState a = r.at(tj - 1e-9), b = r.at(tj + 1e-9);
        EXPECT_NEAR(a.s, b.s, 1e-6);
        EXPECT_NEAR(a.v, b.v, 1e-4);
        EXPECT_NEAR(a.a, b.a, 1e-4);
    }
}

TEST(FeedScurve, ReachInvertsRampDistance) {
    // reach(v0, ramp_distance(v0, v1)) = v1 in both regimes (below and above A^2/J).
    for (double v0 : {0.0, 5.0, 120.0, 390.0})
        for (double dv : {1e-6, 0.3, 50.0, 799.0, 801.0, 3000.0}) {
            const double d = ramp_distance(v0, v0 + dv, paper);
            EXPECT_NEAR(reach(v0, d, paper), v0 + dv, 1e-9 * (v0 + dv)) << v0 << " " << dv;
        }
}

TEST(FeedScurve, TimeAtDistanceInvertsTheRamp) {
    const Ramp r = Ramp::make(0.0, 400.0, paper.accel, paper.jerk);
    for (double tau : {0.0, 1e-4, 0.05, 0.1414, 0.2, 0.28}) {
        const double x = r.at(tau).s;
        EXPECT_NEAR(r.time_at_distance(x), tau, 1e-9) << tau;
    }
}

TEST(FeedScurve, SegmentLowersThePeakUntilItFits) {
    // Given 0 -> 0 over 1 mm: the peak vp satisfies 2 vp sqrt(vp/J) = 1 (two ramps below A^2/J),
    // vp = (J/4)^(1/3) = 17.0998 mm/s, no cruise.
    const Segment g = Segment::make(0.0, 0.0, 1.0, 400.0, paper);
    EXPECT_NEAR(g.vp, std::cbrt(20000.0 / 4.0), 1e-10);
    EXPECT_NEAR(g.cruise, 0.0, 1e-12);
    EXPECT_NEAR(g.at(g.duration()).s, 1.0, 1e-12);
}

// distance_at_speed against the ramp's own state at(tau): rising and falling,
// with and without reaching A, in every phase.
TEST(FeedScurve, DistanceAtSpeedInvertsTheRampsSpeed) {
    for (const auto& [v0, v1] : {std::pair{0.0, 400.0}, {400.0, 0.0}, {50.0, 60.0}, {60.0, 50.0}, {10.0, 10.0}}) {
        const Ramp r = Ramp::make(v0, v1, paper.accel, paper.jerk);
        for (int k = 0; k <= 40; ++k) {
            const MotionState m = r.at(r.duration() * k / 40.0);
            if (v0 != v1) {
                EXPECT_NEAR(r.distance_at_speed(m.v), m.s, 1e-9 * (1.0 + r.distance())) << v0 << ' ' << v1 << ' ' << k;
            }
        }
        // Speeds beyond the ramp's clamp to its ends.
        EXPECT_NEAR(r.distance_at_speed(std::min(v0, v1) - 1.0), v1 >= v0 ? 0.0 : r.distance(), 1e-12);
        EXPECT_NEAR(r.distance_at_speed(std::max(v0, v1) + 1.0), v1 >= v0 ? r.distance() : 0.0, 1e-12);
    }
}

// faster_than against the exact speed on dense samples of segments with and
// without cruise: the same answer wherever the speed is not within 1e-9 of v.
TEST(FeedScurve, FasterThanAgreesWithTheExactSpeed) {
    int checked = 0;
    for (const auto& [v0, v1, length, cap] : {std::tuple{0.0, 0.0, 1.0, 400.0}, {0.0, 0.0, 50.0, 400.0},
                                               {30.0, 5.0, 2.0, 400.0}, {120.0, 300.0, 40.0, 350.0},
                                               {200.0, 200.0, 3.0, 200.0}}) {
        const Segment g = Segment::make(v0, v1, length, cap, paper);
        for (int i = 0; i <= 200; ++i) {
            const double x = length * i / 200.0;
            const double v = g.speed_at_distance(x);
            for (double limit : {0.0, 4.0, 17.0, 31.0, 100.0, 199.0, 250.0, 301.0, 349.9, 500.0}) {
                if (std::abs(v - limit) <= 1e-9 * (1.0 + limit)) continue;
                EXPECT_EQ(g.faster_than(x, limit), v > limit) << v0 << ' ' << v1 << ' ' << x << ' ' << limit;
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 9000);
}
