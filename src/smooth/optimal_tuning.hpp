#pragma once
// The optimizer's research knobs, private to the library and its tests: the
// alternative solvers, peak reweighting, the curvature stage's constants and
// the limits that judge its rounds. Every caller of smooth_optimal runs them
// at these values.

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/smooth/optimal.hpp"

namespace tpsmooth::smooth::detail {

enum class OptimalSolver {
    primal_dual,  // primal-dual barrier on the block-banded Hessian (default: 20-45 O(n) steps)
    barrier,      // primal log-barrier, the same steps with lambda = mu / s (stalls on long noisy paths)
    admm,         // ADMM with one banded factorization (cheap steps, ~10^3 of them); energy stage only
};

struct OptimalTuning {
    int peak_rounds = 0;          // reweighting rounds after the plain energy (0 = plain; see optimal.cpp)
    double peak_exponent = 1.0;   // w_s = (kappa_s / kappa_mean)^exponent, clamped; < 0: toward the mean
                                  // curvature (L1; 6 rounds at -1 lowers Table 1's average, see optimal.cpp)
    // Curvature stage (OptimalOptions::curvature_rounds): a round whose
    // planned time (feed::plan) keeps less than curvature_time_keep of the
    // energy solution's planned saving is undone and the energy share
    // multiplied by curvature_share_grow; a round within it is the next
    // round's start and the share is multiplied by curvature_share_shrink.
    double curvature_floor = 0.05;         // IRLS weights 1 / max(kappa, floor * mean kappa)
    double curvature_proximal = 3e-4;      // mu |x - x_k|^2, mu = this * mean diagonal of the model
    double curvature_energy_share = 0.1;   // first round's bending energy, share of the model's value
    double curvature_share_grow = 3.0;     // energy share after a round over the time rule (>= 1)
    double curvature_share_shrink = 0.7;   // ... after a round within it (0 < shrink <= 1)
    double curvature_stop = 3e-4;          // stop when a kept round lowers the mean by less (relative)
    int curvature_patience = 10;           // ... or after this many rounds without a new lowest mean
    double curvature_warm_gap = 0.2;       // the barrier joins at a gap of this * the model's value
    double curvature_time_keep = 0.55;     // share of the energy's planned time saving kept
    int curvature_max_iterations = 60;     // Newton steps per centred round, at most
    // Limits (mm/s, mm/s^2, mm/s^3; the paper's) of the time estimate
    // sum of ds / vlim(kappa) and of the planner that pick the best round.
    double feed = 400.0;
    double accel = 4000.0;
    double jerk = 20000.0;
    OptimalSolver solver = OptimalSolver::primal_dual;
};

// smooth_optimal with these knobs; smooth_optimal(input, options) runs the defaults.
OptimalResult smooth_optimal_tuned(const BSpline& input, const OptimalOptions& options, const OptimalTuning& tuning);

}  // namespace tpsmooth::smooth::detail
