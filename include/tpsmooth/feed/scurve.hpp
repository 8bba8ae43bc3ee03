#pragma once
// Jerk-limited (7-phase, trapezoidal acceleration) velocity transitions with
// zero acceleration at both ends, and the segment that joins two speeds over
// a given distance (accelerate, cruise, decelerate). Closed forms; mm, s.

#include "tpsmooth/feed/limits.hpp"

namespace tpsmooth::feed {

// Kinematic state along a profile.
struct MotionState {
    double s = 0.0;  // distance travelled, mm
    double v = 0.0;  // mm/s
    double a = 0.0;  // mm/s^2
    double j = 0.0;  // mm/s^3
};

// The time-optimal monotone change of speed v0 -> v1 with a = 0 at both ends,
// |a| <= A, |j| <= J: jerk +-J for tj, constant acceleration for ta, jerk -+J
// for tj. The acceleration peaks at A only when |v1 - v0| >= A^2/J.
struct Ramp {
    double v0 = 0.0, v1 = 0.0;
    double tj = 0.0;  // duration of each jerk phase, s
    double ta = 0.0;  // duration of the constant-acceleration phase, s
    double peak_accel = 0.0;  // >= 0, the |a| of the middle phase
    double jerk = 0.0;        // J

    static Ramp make(double v0, double v1, double accel, double jerk);
    double duration() const { return 2.0 * tj + ta; }
    // The velocity is point-symmetric about the middle of the ramp, so the
    // mean speed is (v0 + v1) / 2.
    double distance() const { return 0.5 * (v0 + v1) * duration(); }
    // State at time tau in [0, duration()] (clamped), s from the ramp start.
    MotionState at(double tau) const;
    // Time at which the ramp has covered distance x in [0, distance()].
    double time_at_distance(double x) const;
    // That time and the speed there, solved phase by phase: closed form in
    // the constant-acceleration phase, a few bracketed Newton steps on the
    // cubic of a jerk phase.
    struct Position {
        double tau = 0.0;
        double v = 0.0;
    };
    Position position_at_distance(double x) const;
    // The distance at which the ramp's speed is v (clamped to [v0, v1] or
    // [v1, v0]): closed form, since the speed is monotone in time and each
    // phase's speed is a square or a line in its local time.
    double distance_at_speed(double v) const;
};

// Distance the ramp v0 -> v1 needs.
double ramp_distance(double v0, double v1, const FeedLimits& limits);
// The highest speed v >= v0 reachable from v0 (a = 0 at both ends) within
// distance d >= 0 (closed form: a cubic or a quadratic in the speed change);
// not capped by the feed.
double reach(double v0, double d, const FeedLimits& limits);

// One planner segment: from speed v0 to v1 over distance D with a = 0 at both
// ends and peak speed vp: ramp v0 -> vp, cruise at vp, ramp vp -> v1.
struct Segment {
    double length = 0.0;  // D, mm
    double v0 = 0.0, vp = 0.0, v1 = 0.0;
    Ramp up, down;
    double cruise = 0.0;  // cruise distance, mm

    // The fastest segment with vp <= cap (cap >= max(v0, v1)); needs
    // ramp_distance(v0, v1) <= D up to rounding.
    static Segment make(double v0, double v1, double length, double cap, const FeedLimits& limits);
    double duration() const;
    MotionState at(double tau) const;        // tau in [0, duration()], s from the segment start
    double speed_at_distance(double x) const;  // x in [0, length]
    // Whether the speed at distance x exceeds v: speed_at_distance(x) > v up
    // to rounding, without solving for the time (the planner's vlim check
    // asks this at every sample; distance_at_speed is a closed form).
    bool faster_than(double x, double v) const;
};

}  // namespace tpsmooth::feed
