#pragma once
// The optimizing smoother: moves the control points to minimize a
// curvature energy while the difference spline D = Q - P stays within R,
// and proves the band with the convex hull bound. Works in 2-D and 3-D.
//
// Formulation (see src/smooth/optimal.cpp for the why):
//   variables   Delta_i = Q_i - P_i on P's knots (after `refine` extra knots
//               per span, inserted into P first, eq. 2.5 needs one basis);
//   constraint  every control point of D's Bezier segments, each split into
//               M_s uniform pieces (M_s = 4, doubled up to 64 where the
//               constraint is active and the hull is loose), lies in the
//               ball |c| <= R (linear in Delta). Feasible => |D(t)| <= R by
//               the convex hull property;
//   stage 1     energy: sum_s w_s * integral over span s of |Q''(t)|^2 dt,
//               an exact banded quadratic form (Gauss quadrature per span);
//               w = 1 (peak_rounds = 0, the default; later peak rounds
//               reweight toward the curvature peaks, IRLS);
//   stage 2     curvature (curvature_rounds, default 40; 0 = energy only):
//               Gauss-Newton IRLS rounds on the mean of kappa at samples,
//               warm-started from stage 1, each judged by the feed planner
//               (a round that gives back too much of the time saving is
//               undone); they stop at a small gain or after
//               curvature_patience rounds without a new best; each round
//               centred to `accuracy` (default), or inexact
//               (curvature_round_steps = 4 Newton steps, the barrier
//               parameter carried from round to round: 1.8-1.9x less CPU
//               on the bench, averages up to 5-9 % higher, see optimal.cpp);
//   solver      primal-dual barrier Newton on the block-banded Hessian
//               (default; banded LDL^T, O(n) time and memory per step,
//               23-42 steps for stage 1 on 10^3..10^6 noisy points, stopped
//               by a certified duality gap), the primal log-barrier (the
//               same steps with lambda = mu / s: stalls on long noisy paths)
//               or ADMM (one banded LDL^T, ~10^3 cheap steps; stage 1 only);
//   certificate max_norm_bound(D) <= R, else Delta is scaled toward 0
//               (D is linear in Delta) until it holds.

#include <string>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/smooth/result.hpp"

namespace tpsmooth::smooth {

enum class OptimalSolver {
    primal_dual,  // primal-dual barrier on the block-banded Hessian (default: 20-45 O(n) steps)
    barrier,      // primal log-barrier, the same steps with lambda = mu / s (stalls on long noisy paths)
    admm,         // ADMM with one banded factorization (cheap steps, ~10^3 of them)
};

struct OptimalOptions {
    double tolerance = 0.0;       // R (mm), > 0
    int refine = 0;               // extra knots per span (uniform in the span)
    bool fix_tangents = false;    // keep the first and last legs (end tangents)
    bool fix_joints = false;      // keep each C0 joint (interior knot of multiplicity >= degree) and both its legs
    bool fix_ends = true;         // keep the first and last control points
    int max_iterations = 1000;    // solver iterations (Newton steps or ADMM iterations) per solve, at most
    double accuracy = 0.01;       // stopping rule, relative (see optimal.cpp)
    int precision = 5;            // curvature samples per span for reweighting and reports
    int peak_rounds = 0;          // reweighting rounds after the plain energy (0 = plain; see optimal.cpp)
    double peak_exponent = 1.0;   // w_s = (kappa_s / kappa_mean)^exponent, clamped; < 0: toward the mean
                                  // curvature (L1; 6 rounds at -1 lowers Table 1's average, see optimal.cpp)
    // Curvature stage (see optimal.cpp): Gauss-Newton IRLS rounds toward the
    // mean of kappa at the samples, warm-started from the energy's solution.
    // A round whose planned time (feed::plan) keeps less than
    // curvature_time_keep of the energy solution's planned saving is undone
    // and the energy share multiplied by curvature_share_grow; a round within
    // it is the next round's start and the share is multiplied by
    // curvature_share_shrink. The result is the lowest mean of those rounds
    // (below the energy solution's and the input's), else the energy
    // solution. 0 rounds: energy only.
    int curvature_rounds = 40;
    double curvature_floor = 0.05;         // IRLS weights 1 / max(kappa, floor * mean kappa)
    double curvature_proximal = 3e-4;      // mu |x - x_k|^2, mu = this * mean diagonal of the model
    double curvature_energy_share = 0.1;   // first round's bending energy, share of the model's value
    double curvature_share_grow = 3.0;     // energy share after a round over the time rule (>= 1)
    double curvature_share_shrink = 0.7;   // ... after a round within it (0 < shrink <= 1)
    double curvature_stop = 3e-4;          // stop when a kept round lowers the mean by less (relative)
    int curvature_patience = 10;           // ... or after this many rounds without a new lowest mean
    double curvature_warm_gap = 0.2;       // the barrier joins at a gap of this * the model's value
                                           // (0.05 before the primal-dual solver: 2x the steps at 10^4-10^5)
    double curvature_time_keep = 0.55;     // share of the energy's planned time saving kept
    int curvature_max_iterations = 60;     // Newton steps per centred round, at most
    int curvature_round_steps = 0;         // 0: every round centred to `accuracy` (the default); N > 0:
                                           // inexact rounds of N Newton steps (1.8-1.9x less CPU, see optimal.cpp)
    // Limits (mm/s, mm/s^2, mm/s^3; the paper's) of the time estimate
    // sum of ds / min(F, cbrt(J / kappa^2)) and of the planner that pick the
    // best round.
    double feed = 400.0;
    double accel = 4000.0;
    double jerk = 20000.0;
    OptimalSolver solver = OptimalSolver::primal_dual;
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
