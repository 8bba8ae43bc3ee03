#pragma once
// The jerk-limited feed planner (paper section 4, after Red 2000): S-curves
// between the extremes of the velocity limit curve, rest to rest, checked
// against vlim at every sample. Units mm, s.
//
// Algorithm. Nodes have a = 0 (as the paper's extremes). Start with the two
// ends at rest and one segment capped by the largest vlim. Each round:
//  1. node speeds <= the caps of their segments; forward and backward passes
//     lower a node until its neighbour is reachable within the distance
//     (closed-form `reach`, symmetric, so two passes suffice);
//  2. each changed segment becomes the fastest accelerate-cruise-decelerate
//     S-curve under its cap (the paper's "lower the maxima until each S-curve
//     fits"), and is checked against vlim at every vlim sample inside it;
//  3. at the worst crossing, walk downhill in vlim to the local minimum that
//     causes it: an interior minimum becomes a node at vlim (the paper's
//     minima, added only where they bind); a rise straight out of (into) a
//     node lowers that node just enough (bisection) for the rise; a crossing
//     in a cruise lowers the cap.
// Rounds split every offending segment at once, so their number grows with
// the log of the number of binding minima; each round re-checks only the
// segments that changed. After `max_iterations` rounds a still-offending
// segment gets the smallest vlim inside it as its cap, which no speed of the
// segment can exceed (never needed in the tests).
//
// Limits and how they combine. Along the path |a_t| <= A and |j_t| <= J by
// construction (7-phase ramps). Across it, vlim keeps the steady centripetal
// acceleration kappa v^2 <= A and normal jerk kappa^2 v^3 <= J. The two
// acceleration components are limited separately, not as a vector sum (the
// paper's remark in section 3): where the tool accelerates at A on a curve
// taken at sqrt(A/kappa) the total is up to sqrt(2) A. The jerk terms that
// mix them (3 kappa v a_t, kappa' v^3) are not limited. The guarantee on
// vlim holds at the vlim samples; between them vlim is linear to within the
// sampling's relative change (Resolution::rel_change).

#include <cstddef>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/feed/limits.hpp"
#include "tpsmooth/feed/scurve.hpp"
#include "tpsmooth/feed/velocity_limit.hpp"

namespace tpsmooth::feed {

struct PlanOptions {
    Resolution sampling;       // how finely vlim is sampled
    int max_iterations = 64;   // check-and-repair rounds before the fallback
};

// The most samples Plan::sample returns (~2.4 GB of them; 14 h of motion at
// a 1 kHz servo cycle): a finer period over a long plan is an error naming
// it, not a count that overflows (1e-300 s) or an allocation that fails.
inline constexpr double max_profile_samples = 5e7;

// A sample of the planned motion at time t.
struct ProfileSample {
    double t = 0.0;
    MotionState state;  // s, v, a, j along the path
};

// The planned motion: consecutive segments with a = 0 at every node.
class Plan {
public:
    Plan() = default;
    Plan(std::vector<Segment> segments, std::vector<double> node_s);

    double time() const { return start_time_.empty() ? 0.0 : start_time_.back(); }
    double length() const { return node_s_.empty() ? 0.0 : node_s_.back(); }
    const std::vector<Segment>& segments() const { return segments_; }
    const std::vector<double>& node_s() const { return node_s_; }  // segments.size() + 1 values

    // State at time t (clamped to [0, time()]).
    MotionState at(double t) const;
    // Speed where the path position is s (clamped to [0, length()]).
    double speed_at(double s) const;
    // Samples at t = 0, dt, 2 dt, ... and a last one at time() exactly.
    // Throws InvalidArgument when dt is not positive and finite, or when the samples
    // would be more than max_profile_samples.
    std::vector<ProfileSample> sample(double dt) const;

private:
    std::vector<Segment> segments_;
    std::vector<double> node_s_;
    std::vector<double> start_time_;  // segments.size() + 1 values
};

struct PlanResult {
    Plan plan;
    VelocityLimitCurve vlim;  // the samples the plan was checked against
    double length = 0.0;      // mm
    double time = 0.0;        // s
    double feedrate_avg = 0.0;  // length / time, mm/s
    double vlim_min = 0.0;      // smallest vlim sample, mm/s
    double vlim_min_s = 0.0;    // its arc length, mm
    double vlim_min_t = 0.0;    // its spline parameter
    int iterations = 0;         // repair rounds used
    std::size_t nodes = 0;      // segment end points in the final plan
};

// Plans `path` rest to rest. Throws InvalidArgument on invalid limits.
PlanResult plan(const BSpline& path, const FeedLimits& limits, const PlanOptions& options = {});
// Plans against a given vlim curve (for tests and for callers that sample once).
Plan plan_velocity_limit(const VelocityLimitCurve& curve, const FeedLimits& limits,
                         const PlanOptions& options = {}, int* iterations = nullptr);

// The acceleration-only lower bound on the time (no jerk limit): forward and
// backward passes with |a| <= A under vlim at the samples, v = 0 at both ends;
// between samples full acceleration then full braking (v^2 piecewise linear
// in s, the largest speed the constraints allow). Any valid planner takes at
// least this long.
double acceleration_only_time(const VelocityLimitCurve& curve, const FeedLimits& limits);

}  // namespace tpsmooth::feed
