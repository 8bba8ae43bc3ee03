#pragma once
// The paper's smoother (Naseath & Red 2008, section 3): flatten the control
// polygon by perturbing control points along per-category direction vectors,
// inside the tolerance band, without computing curvature. Planar paths only.
//
// Interpretation of section 3 (the paper leaves these open; thesis [11] is
// not available):
//
// Categories (3.3), recomputed every iteration on the current polygon Q:
//  - turn at interior point i: sign of z of (Q_i - Q_{i-1}) x (Q_{i+1} - Q_i);
//    0 ("straight", null direction) when |cross| <= tol::straight_turn *
//    |Q_i - Q_{i-1}| |Q_{i+1} - Q_i| (coincident points are straight too).
//  - smooth points: maximal runs of >= 2 consecutive interior points with the
//    same turn. In each group the median point(s) are apexes (odd count: one,
//    even: two), the first point is the beginning, the last the ending, the
//    rest middle (Fig. 10: group 4..9 -> begin 4, middle 5, apexes 6 and 7,
//    middle 8, end 9). A group of 2 is two apexes, of 3 begin, apex, end.
//  - ripple point: a turning point in no such run, i.e. it turns the other way
//    than each turning interior neighbour (saw-tooth). A turning point with no
//    turning neighbour at all (between straight points/endpoints) is a group
//    of one: a single apex, whose direction is the ripple rule anyway.
//
// Directions (all unit vectors in XY, or null = zero vector):
//  - eq. 3.4 endpoints: DV_0 = (dY, -dX)/|d| with d the first leg of the
//    tube's end (see `EndLegs`; by default the current leg Q_1 - Q_0),
//    reversed when it points away from the line through Q_1, Q_2 (negative
//    signed distance), null when Q_0 is on that line; the last point alike
//    with Q_{n-2}, Q_{n-3}. Null with fix_ends, and for a 2-point polygon.
//  - eq. 3.5 ripple: normalize(unit(Q_{i-1} - Q_i) + unit(Q_{i+1} - Q_i)),
//    the bisector towards the neighbours' line; null if the sum vanishes.
//  - smooth group: a single apex by eq. 3.5; a double apex by eq. 3.6,
//    (-dY, dX)/|d| with d = Q_{a2} - Q_{a1}, reversed when the point after the
//    second apex lies on its negative side (so both apexes move towards that
//    point's side: inwards, flattening). Non-apex points: B = -(eq. 3.5
//    vector) (outwards), C = alpha * A_apex (eq. 3.7), DV = normalize(B + C)
//    (eq. 3.8).
//
// Iteration (3.2), everything measured at the `precision` samples per knot
// span of precision_samples(); D = Q - P on the input's knots (eq. 2.5):
//  1. re-categorize Q, new directions;
//  2. sensitivity s_i = (largest spline move over the samples in point i's
//     support [u_i, u_{i+p+1}]) / (point i's move): at the first iteration
//     every point is perturbed by rho along its direction; later the previous
//     iteration's applied moves are used (a point that did not move keeps its
//     value); s_i is clamped to [detail::min_sensitivity, 1];
//  3. remaining distance r_i = rho - max |D| over point i's samples; allowed
//     move m_i = r_i / s_i (the paper's rescaling); a point is done when
//     r_i <= accuracy * rho or its direction is null;
//  4. apply every move; while a sample of |D| exceeds rho, halve the step
//     (all moves), at most detail::max_halvings times.
//  Stop when every point is done, when the step stalls, or at max_iterations.
//  Cost per iteration: O(n p precision).
//
// Departures from the paper, each stated:
//  - every move is capped at half the distance, along its direction, to the
//    line through the point's two neighbours (endpoints: the next two
//    points), the line the paper says each point heads for ("the direction
//    that the control point will move to form a straight line with its
//    neighboring control points", 3.3). Half, because the neighbours move in
//    the same iteration: a full move flips a saw-tooth over instead of
//    flattening it. Without the cap, nearly straight stretches (smooth
//    groups of tiny turns) are driven all the way to the band and gain
//    waves: on the noisy line (tests/smooth) the reduction at rho = 0.025,
//    0.125, 0.25 mm is 8.9, 21, 58 % after 1000 iterations without the cap,
//    27, 72, 99 % in 96..211 iterations with it (Table 1: 10, 50, 94 %);
//  - the step also stalls when no sample of the spline moved by more than
//    detail::stall_move * rho in an iteration;
//  - the endpoint direction is perpendicular to the *input* polygon's end
//    leg (the tube's end, "always forced to be perpendicular to the tolerance
//    tube", 3.3.1), so the end point stays on the band's end normal;
//  - after the sampled loop the result is certified with the convex-hull
//    bound of D (max_norm_bound); if it exceeds rho the last step is scaled
//    back (bisection), and if that is not enough the whole displacement is
//    scaled by rho / bound (exact: the bound is linear in D). The tolerance
//    is never exceeded, not even between samples;
//  - never worse: if curvature_stats(...).average went up, the input is
//    returned with reverted = true.

#include <optional>
#include <span>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/geometry.hpp"
#include "tpsmooth/smooth/result.hpp"

namespace tpsmooth::smooth {

struct PaperOptions {
    double tolerance = 0.125;  // rho, mm (> 0)
    double alpha = 9.5;        // eq. 3.7 apex weight (the paper: 9..10 best)
    double accuracy = 0.01;    // done within accuracy * rho of the band (section 4.1: 1 %)
    int max_iterations = 1000;
    int precision = 5;         // samples per knot span (section 4.1)
    bool fix_ends = false;     // keep the first and last control points in place
};

enum class Category {
    endpoint,
    ripple,
    smooth_begin,
    smooth_middle,
    apex,
    smooth_end,
    straight,  // no turn (collinear or coincident neighbours): null direction
};

// A run of smooth points [first, last]; apex2 == apex1 for a single apex.
struct SmoothGroup {
    std::size_t first = 0;
    std::size_t last = 0;
    std::size_t apex1 = 0;
    std::size_t apex2 = 0;
    int turn = 0;  // +1 left (counter-clockwise), -1 right
};

struct Categorization {
    std::vector<Category> category;  // one per point
    std::vector<int> turn;           // -1, 0, +1 per point (0 at the endpoints)
    std::vector<SmoothGroup> groups; // in polygon order
    std::vector<int> group_of;       // index into groups, -1 outside any group
};

// Categories of section 3.3 for the polygon `points` (XY used). Any size.
Categorization categorize(std::span<const Vec3> points);

// The legs that fix the endpoint directions (eq. 3.4): first = P_1 - P_0,
// last = P_{n-2} - P_{n-1} of the tube's polygon.
struct EndLegs {
    Vec3 first;
    Vec3 last;
};

// Direction vectors of section 3.3 (eqs. 3.4-3.8), unit or zero, z = 0.
// `end_legs` defaults to the legs of `points` itself.
std::vector<Vec3> direction_vectors(std::span<const Vec3> points, const Categorization& categories,
                                    double alpha, bool fix_ends,
                                    const std::optional<EndLegs>& end_legs = std::nullopt);

// The paper's smoother. The result's certified deviation from `input` is
// <= options.tolerance. Throws Unsupported for a 3-D path whose z varies, and
// Error for a tolerance that is not positive and finite, alpha or accuracy
// that is negative or not finite, max_iterations < 0 or precision < 1.
SmoothResult smooth_paper(const BSpline& input, const PaperOptions& options);

namespace detail {

// Sensitivities below this are raised to it: a point whose spline barely
// moved would otherwise be sent arbitrarily far (the step halving would then
// have to undo it).
inline constexpr double min_sensitivity = 0.05;
// Step halvings per iteration before the step counts as stalled.
inline constexpr int max_halvings = 30;
// The loop stops when no sample of the spline moved by more than this
// fraction of rho in an iteration (100x below the default accuracy).
inline constexpr double stall_move = 1e-4;

}  // namespace detail

}  // namespace tpsmooth::smooth
