#pragma once
// The optimizing smoother: moves the control points to minimize a
// curvature energy while the difference spline D = Q - P stays within R,
// and proves the band with the convex hull bound. Works in 2-D and 3-D.
//
// Formulation (see src/smooth/optimal.cpp for the why):
//   variables   Delta_i = Q_i - P_i on P's knots (after `refine` extra knots
//               per span, inserted into P first, eq. 2.5 needs one basis);
//   constraint  every control point of D's Bezier segments, each split into
//               M_s uniform pieces (M_s = 2, doubled up to 64 where the
//               constraint is active and the hull is loose), lies in the
//               ball |c| <= R (linear in Delta). Feasible => |D(t)| <= R by
//               the convex hull property;
//   stage 1     energy: sum_s w_s * integral over span s of |Q''(t)|^2 dt,
//               an exact banded quadratic form (Gauss quadrature per span);
//               w = 1;
//   stage 2     curvature (curvature_rounds, default 40; 0 = energy only):
//               Gauss-Newton IRLS rounds on the mean of kappa at samples,
//               warm-started from stage 1, each judged by the feed planner
//               (a round that gives back too much of the time saving is
//               undone); they stop at a small gain or after some
//               rounds without a new best; each round
//               centred to `accuracy` (default), or inexact
//               (curvature_round_steps = 4 Newton steps, the barrier
//               parameter carried from round to round: 1.8-1.9x less CPU
//               on the bench, averages up to 5-9 % higher, docs/benchmarks.md);
//   solver      primal-dual barrier Newton on the block-banded Hessian
//               (default; banded LDL^T, O(n) time and memory per step,
//               23-42 steps for stage 1 on 10^3..10^6 noisy points, stopped
//               by a certified duality gap; the primal log-barrier and ADMM,
//               peak reweighting and the stage's constants are internal:
//               src/smooth/optimal_tuning.hpp);
//   certificate max_norm_bound(D) <= R, else Delta is scaled toward 0
//               (D is linear in Delta) until it holds.

#include <string>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/smooth/result.hpp"

namespace tpsmooth::smooth {

struct OptimalOptions {
    double tolerance = 0.0;       // R (mm), > 0
    int refine = 0;               // extra knots per span (uniform in the span)
    bool fix_tangents = false;    // keep the first and last legs (end tangents)
    bool fix_joints = false;      // keep each C0 joint (interior knot of multiplicity >= degree) and both its legs
    bool fix_ends = true;         // keep the first and last control points
    int max_iterations = 1000;    // solver iterations (Newton steps or ADMM iterations) per solve, at most
    double accuracy = 0.01;       // stopping rule, relative (see optimal.cpp)
    int precision = 5;            // curvature samples per span for reweighting and reports
    // Curvature stage (see optimal.cpp): Gauss-Newton IRLS rounds toward the
    // mean of kappa at the samples, warm-started from the energy's solution,
    // each judged by its planned time. The result is the lowest mean of the
    // rounds kept (below the energy solution's and the input's), else the
    // energy solution. 0 rounds: energy only.
    int curvature_rounds = 40;
    int curvature_round_steps = 0;         // 0: every round centred to `accuracy` (the default); N > 0:
                                           // inexact rounds of N Newton steps (1.8-1.9x less CPU, docs/benchmarks.md)
};

// SmoothResult (path, iterations = Newton steps, or ADMM iterations, over
// every round, deviations, curvature averages at `precision`, reverted,
// note) plus the optimizer's own figures.
struct OptimalResult : SmoothResult {
    double energy_before = 0.0;  // integral |P''|^2 dt on the refined input
    double energy_after = 0.0;   // integral |Q''|^2 dt
    double scale = 1.0;          // back-off factor applied to Delta (1 = none)
    int rounds = 0;              // objective rounds run (1 + peak reweightings + curvature rounds run)
    int best_round = -1;         // the round kept (-1: none, reverted)
    bool curvature_stage = false;  // the kept round is a curvature round (objective: mean kappa)
};

// Throws InvalidArgument when tolerance <= 0 or not finite, or when an option
// is out of range ("refine -1, expected >= 0"). Degree 1 paths minimize
// integral |Q'|^2 instead (Q'' is 0 on every span).
OptimalResult smooth_optimal(const BSpline& input, const OptimalOptions& options);

}  // namespace tpsmooth::smooth
