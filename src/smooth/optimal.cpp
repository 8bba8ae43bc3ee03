// smooth_optimal: the driver. Why this formulation:
// - Energy integral |Q''|^2 dt is convex and an exact banded quadratic form
//   in the control points (bandwidth p), so each solve is O(n).
// - The feedrate is set by curvature peaks (vlim = cbrt(J / kappa^2) where
//   the jerk limit binds, docs/commands.md "The feed planner"), which the
//   plain energy does not target. `peak_rounds` reweights the energy per span
//   by (kappa_s / kappa_mean)^exponent (iteratively reweighted least squares
//   toward an L^q norm, q > 2) and keeps the round with the lowest estimated
//   machining time. The default is 0 rounds (the plain energy): on the noisy
//   line the reweighted rounds barely lowered the peak, which the band forces
//   at the bumps, and raised the mean curvature and the time estimate.
// - A negative exponent reweights toward the L1 norm of the curvature, the
//   average the paper's Table 1 reports (w_s ~ kappa_mean / kappa_s, so
//   straight spans stay straight instead of taking the curvature that L2
//   spreads onto them). Not the default: 6x the Newton steps.
// - Constraint on the curve D, not on its B-spline control points: Bezier
//   points of D, each span cut into M_s pieces, converge to the curve as
//   M_s^-2, so the optimizer may use nearly all of the band. M_s doubles
//   where the constraint is active and its hull still leaves a gap to the
//   sampled curve.
// - The final certificate is max_norm_bound(D), an independent hull bound
//   (its own subdivision, not the rows'): the barrier's iterates are strictly
//   feasible for the rows, ADMM leaves a small residual, and either may
//   exceed it by a hair. Then Delta is scaled by < 1: D is linear in Delta,
//   so the scaled D is exactly the scaled bound, and by convexity the energy
//   stays below the input's. The noisy benchmark paths back off by ~1e-9.
// - Cost (bench/optimal_bench.cpp): the interior point's Newton steps are
//   nearly all of it; each is a few sweeps over the rows (gradient and
//   Hessian in one, the step bound, the multipliers' update) and one banded
//   factorization, with the degree and dimension fixed at compile time and
//   every buffer kept across steps and solves (optimal_barrier.cpp). The
//   primal-dual barrier is the default solver: the primal barrier (kept as
//   OptimalSolver::barrier) stalls on long noisy paths, where rows driven
//   to within 1e-14 R^2 of their sphere freeze.
// The measurements behind these choices: docs/benchmarks.md, "Optimal
// method: what was tried".
#include "tpsmooth/smooth/optimal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "detail/large_buffer.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/planner.hpp"
#include "tpsmooth/feed/velocity_limit.hpp"
#include "smooth/optimal_parts.hpp"
#include "smooth/optimal_tuning.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::smooth {
namespace {

using detail::AdmmSettings;
using detail::OptimalSolver;
using detail::AdmmState;
using detail::BandMatrix;
using detail::ConstraintRows;

constexpr std::size_t max_p1 = static_cast<std::size_t>(max_degree) + 1;
constexpr int max_pieces = 64;
// Pieces per span to start from (doubled where needed, adapt_pieces): 2,
// not 4, halves the rows of the spans that never become active at about the
// same Newton steps and energy; 1 piece takes more steps.
constexpr int initial_pieces = 2;
// A span is active when its hull reaches this fraction of R; its pieces are
// doubled while hull - sampled max of D exceeds refine_gap * R.
constexpr double active_fraction = 0.95;
constexpr double refine_gap = 0.005;
constexpr double max_weight = 1e4;  // reweighting: largest weight ratio between spans

// The options and the tuning, read through one name.
struct Settings : OptimalOptions, detail::OptimalTuning {};

void check_options(const BSpline& in, const Settings& o) {
    if (!std::isfinite(o.tolerance) || o.tolerance <= 0.0)
        throw InvalidArgument(fmt::format("tolerance {}, expected a finite value > 0 (mm)", o.tolerance));
    if (o.refine < 0 || o.refine > 64) throw InvalidArgument(fmt::format("refine {}, expected 0..64", o.refine));
    if (o.max_iterations < 1)
        throw InvalidArgument(fmt::format("max-iterations {}, expected >= 1", o.max_iterations));
    if (!(o.accuracy > 0.0 && o.accuracy < 1.0))
        throw InvalidArgument(fmt::format("accuracy {}, expected 0 < accuracy < 1", o.accuracy));
    if (o.precision < 1) throw InvalidArgument(fmt::format("precision {}, expected >= 1", o.precision));
    if (o.peak_rounds < 0 || o.peak_rounds > 20)
        throw InvalidArgument(fmt::format("peak rounds {}, expected 0..20", o.peak_rounds));
    if (!(o.peak_exponent >= -2.0 && o.peak_exponent <= 4.0))
        throw InvalidArgument(fmt::format("peak exponent {}, expected -2..4", o.peak_exponent));
    if (o.curvature_rounds < 0 || o.curvature_rounds > 100)
        throw InvalidArgument(fmt::format("curvature rounds {}, expected 0..100", o.curvature_rounds));
    if (!(o.curvature_floor > 0.0) || !(o.curvature_proximal > 0.0) || !(o.curvature_warm_gap > 0.0) ||
        !(o.curvature_time_keep >= 0.0 && o.curvature_time_keep <= 1.0) ||
        !(o.curvature_share_grow >= 1.0 && std::isfinite(o.curvature_share_grow)) ||
        !(o.curvature_share_shrink > 0.0 && o.curvature_share_shrink <= 1.0) || !(o.curvature_stop >= 0.0) || o.curvature_patience < 1 ||
        !(o.curvature_energy_share >= 0.0 && std::isfinite(o.curvature_energy_share)) || o.curvature_max_iterations < 1 ||
        o.curvature_round_steps < 0)
        throw InvalidArgument("curvature stage options out of range (floor, proximal, warm gap > 0, energy share >= 0, "
                              "time keep in [0, 1], share grow >= 1, share shrink in (0, 1], stop >= 0, "
                              "patience and max iterations >= 1, round steps >= 0)");
    if (!(o.feed > 0.0) || !(o.accel > 0.0) || !(o.jerk > 0.0))
        throw InvalidArgument(
            fmt::format("feed {}, accel {} and jerk {}, expected all > 0", o.feed, o.accel, o.jerk));
    (void)in;
}

BSpline refined(const BSpline& s, int k) {
    if (k == 0) return s;
    std::vector<double> extra;
    const auto b = s.breakpoints();
    for (std::size_t i = 0; i + 1 < b.size(); ++i)
        for (int j = 1; j <= k; ++j) extra.push_back(b[i] + (b[i + 1] - b[i]) * j / (k + 1));
    return s.refine(extra);
}

std::vector<double> flatten(const BSpline& s, std::size_t dim) {
    std::vector<double> v;
    tpsmooth::detail::assign_large(v, s.size() * dim, 0.0);
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t c = 0; c < dim; ++c) v[i * dim + c] = s.control_points()[i][static_cast<long>(c)];
    return v;
}

// The p + 1 points of a Bezier stored dim-interleaved, as 3-vectors.
std::array<Vec3, max_p1> bezier_vectors(const double* b, std::size_t p, std::size_t dim) {
    std::array<Vec3, max_p1> d;
    for (std::size_t i = 0; i <= p; ++i) {
        d[i] = Vec3::Zero();
        for (std::size_t c = 0; c < dim; ++c) d[i][static_cast<long>(c)] = b[i * dim + c];
    }
    return d;
}

// Point, first and second derivative of a Bezier (local u) by de Casteljau.
std::array<Vec3, 3> bezier_d2(const double* b, std::size_t p, std::size_t dim, double u) {
    std::array<Vec3, max_p1> d = bezier_vectors(b, p, dim);
    Vec3 d1 = Vec3::Zero(), d2 = Vec3::Zero();
    for (std::size_t r = 1; r <= p; ++r) {
        if (r == p - 1 && p >= 2) d2 = static_cast<double>(p * (p - 1)) * (d[2] - 2.0 * d[1] + d[0]);
        if (r == p) d1 = static_cast<double>(p) * (d[1] - d[0]);
        for (std::size_t i = 0; i + r <= p; ++i) d[i] = (1.0 - u) * d[i] + u * d[i + 1];
    }
    return {d[0], d1, d2};
}

// The point alone (bezier_d2's first value, the same operations).
Vec3 bezier_point(const double* b, std::size_t p, std::size_t dim, double u) {
    std::array<Vec3, max_p1> d = bezier_vectors(b, p, dim);
    for (std::size_t r = 1; r <= p; ++r)
        for (std::size_t i = 0; i + r <= p; ++i) d[i] = (1.0 - u) * d[i] + u * d[i + 1];
    return d[0];
}

double kappa(const Vec3& d1, const Vec3& d2) {
    const double sp = d1.norm();
    return sp < tol::tiny_speed ? 0.0 : d1.cross(d2).norm() / (sp * sp * sp);
}

struct PathMeasure {
    std::vector<double> span_kappa;  // max kappa over each span's samples
    double time = 0.0;               // sum ds / vlim(kappa) (s)
    double kappa_mean = 0.0;
};

// Curvature per span and the steady-state time estimate, from Bezier points
// of the spline with control points x: O(spans * precision).
PathMeasure measure(const ConstraintRows& rows, const std::vector<double>& x, std::size_t p, std::size_t dim,
                    const Settings& o) {
    PathMeasure m;
    const feed::FeedLimits limits{o.feed, o.accel, o.jerk};
    m.span_kappa.resize(rows.spans());
    std::array<double, max_p1 * 3> b{};
    const int q = std::max(o.precision, 4);
    double ksum = 0.0;
    for (std::size_t s = 0; s < rows.spans(); ++s) {
        rows.bezier_points(s, x, dim, b.data());
        double kmax = 0.0;
        for (int j = 0; j <= q; ++j) {
            const double u = static_cast<double>(j) / q;
            const auto d = bezier_d2(b.data(), p, dim, u);
            const double k = p >= 2 ? kappa(d[1], d[2]) : 0.0;
            kmax = std::max(kmax, k);
            if (j < q) {
                // Midpoint rule on [u, u + 1/q] for the time estimate.
                const auto dm = bezier_d2(b.data(), p, dim, u + 0.5 / q);
                const double km = p >= 2 ? kappa(dm[1], dm[2]) : 0.0;
                const double v = feed::velocity_limit(km, limits);
                m.time += dm[1].norm() / q / v;
                ksum += k;
            }
        }
        m.span_kappa[s] = kmax;
    }
    m.kappa_mean = rows.spans() > 0 ? ksum / (static_cast<double>(rows.spans()) * q) : 0.0;
    return m;
}

// The energy matrix sum_s w_s H_s (band p).
BandMatrix energy_matrix(const BSpline& basis, const ConstraintRows& rows, const std::vector<double>& w) {
    const auto p = static_cast<std::size_t>(basis.degree());
    BandMatrix h(basis.size(), p);
    std::array<double, max_p1 * max_p1> hs{};
    for (std::size_t s = 0; s < rows.spans(); ++s) {
        const std::size_t k = rows.knot_index(s);
        detail::span_energy(basis, k, hs.data());
        for (std::size_t a = 0; a <= p; ++a)
            for (std::size_t c = 0; c <= a; ++c) h.at(k - p + a, a - c) += w[s] * hs[a * (p + 1) + c];
    }
    return h;
}

// More pieces where the constraint is active and the hull is loose; returns
// the new piece counts (equal to the old ones when nothing changes). y: the
// rows A delta when the caller has them (the barrier keeps them; recomputing
// them here would be most of this sweep), else null.
std::vector<int> adapt_pieces(const ConstraintRows& rows, const std::vector<double>& delta, const double* y,
                              std::size_t p, std::size_t dim, double radius) {
    std::vector<int> pieces = tpsmooth::detail::copy_large(rows.all_pieces());
    std::array<double, max_p1 * 3> b{};
    std::array<double, (max_pieces * max_degree + 1) * 3> ax{};  // one span's rows
    for (std::size_t s = 0; s < rows.spans(); ++s) {
        if (pieces[s] >= max_pieces) continue;
        const double* span_y = y != nullptr ? y + rows.span_begin(s) * dim : ax.data();
        if (y == nullptr) rows.span_rows(s, delta, dim, ax.data());
        double hull = 0.0;
        for (std::size_t r = 0; r < rows.span_end(s) - rows.span_begin(s); ++r) {
            double nn = 0.0;
            for (std::size_t c = 0; c < dim; ++c) nn += span_y[r * dim + c] * span_y[r * dim + c];
            hull = std::max(hull, std::sqrt(nn));
        }
        // The shared first point of the next span is not in this span's rows.
        if (hull < active_fraction * radius) continue;
        rows.bezier_points(s, delta, dim, b.data());
        const int q = 8 * pieces[s];
        double curve = 0.0;
        for (int j = 0; j <= q; ++j) curve = std::max(curve, bezier_point(b.data(), p, dim, static_cast<double>(j) / q).norm());
        if (hull - curve > refine_gap * radius) pieces[s] *= 2;
    }
    return pieces;
}

// z and u of the spans whose pieces did not change carry over; the others
// restart from the projection of A x.
void transfer(const ConstraintRows& from, const ConstraintRows& to, AdmmState& st, std::size_t dim, double radius) {
    std::vector<double> z, u(to.rows() * dim, 0.0);
    to.apply(st.x, z, dim);
    for (std::size_t r = 0; r < to.rows(); ++r) {
        double nn = 0.0;
        for (std::size_t c = 0; c < dim; ++c) nn += z[r * dim + c] * z[r * dim + c];
        if (nn > radius * radius)
            for (std::size_t c = 0; c < dim; ++c) z[r * dim + c] *= radius / std::sqrt(nn);
    }
    for (std::size_t s = 0; s < to.spans(); ++s) {
        if (from.pieces(s) != to.pieces(s)) continue;
        const std::size_t a = from.span_begin(s) * dim, b = to.span_begin(s) * dim;
        const std::size_t len = (to.span_end(s) - to.span_begin(s)) * dim;
        std::copy_n(st.z.begin() + static_cast<long>(a), len, z.begin() + static_cast<long>(b));
        std::copy_n(st.u.begin() + static_cast<long>(a), len, u.begin() + static_cast<long>(b));
    }
    st.z = std::move(z);
    st.u = std::move(u);
}

// smooth_optimal with every knob given.
OptimalResult optimize(const BSpline& input, const Settings& o) {
    check_options(input, o);
    const BSpline basis = refined(input, o.refine);
    const auto p = static_cast<std::size_t>(basis.degree());
    const auto dim = static_cast<std::size_t>(basis.dimension());
    const std::size_t n = basis.size();
    const double radius = o.tolerance;

    OptimalResult res{{input, 0, 0.0, 0.0, 0.0, 0.0, false, ""}, 0.0, 0.0, 1.0, 0, -1};
    res.curvature_avg_before = curvature_average(input, o.precision);
    res.curvature_avg_after = res.curvature_avg_before;
    res.energy_before = detail::bending_energy(basis);
    res.energy_after = res.energy_before;

    std::vector<char> fixed(n, 0);
    if (o.fix_ends) fixed.front() = fixed.back() = 1;
    if (o.fix_tangents && n >= 2) fixed[1] = fixed[n - 2] = 1;
    if (o.fix_joints) {
        // A knot of multiplicity p at positions j..j+p-1 puts control point
        // j-1 on the curve; j-2 and j set the tangents on either side.
        const auto& t = basis.knots();
        for (std::size_t j = p + 1; j < n;) {
            std::size_t m = 1;
            while (j + m < n && t[j + m] == t[j]) ++m;
            if (m >= p && j >= 2) {
                for (std::size_t k = j - 2; k <= j && k < n; ++k) fixed[k] = 1;
            }
            j += m;
        }
    }
    if (std::all_of(fixed.begin(), fixed.end(), [](char f) { return f != 0; })) {
        res.note = "every control point is fixed: nothing to optimize";
        return res;
    }

    const std::vector<double> pv = flatten(basis, dim);
    ConstraintRows rows(basis, std::vector<int>(detail::nonempty_spans(basis).size(), initial_pieces));
    std::vector<double> weights(rows.spans(), 1.0);
    AdmmState state;
    AdmmSettings settings;
    settings.radius = radius;
    settings.max_iterations = o.max_iterations;
    settings.eps_primal = 0.1 * o.accuracy;
    settings.eps_dual = 0.1 * o.accuracy;
    settings.eps_energy = 0.1 * o.accuracy;
    settings.primal_dual = o.solver == OptimalSolver::primal_dual;

    std::vector<double> best_delta;
    tpsmooth::detail::assign_large(best_delta, n * dim, 0.0);
    double best_time = std::numeric_limits<double>::infinity();
    double best_kappa = std::numeric_limits<double>::infinity();
    // A negative exponent reweights toward the L1 norm of the curvature (the
    // average the paper reports) instead of the peaks: straight spans get
    // large weights and stay straight, and the round with the lowest mean
    // curvature is kept.
    const bool toward_mean = o.peak_exponent < 0.0;
    double plain_time = 0.0;
    int best_round = -1;
    bool all_converged = true;

    const bool curvature_stage = o.curvature_rounds > 0 && p >= 2 && o.solver != OptimalSolver::admm;
    double barrier_t = 0.0;
    detail::BarrierWorkspace work;
    // One centring at a time, refining the pieces between centrings: finer
    // pieces' points are convex combinations of the coarser ones, so x stays
    // strictly feasible and the path goes on at the same t (no restart).
    // With refine_at_end, rows refined after the last centring are solved
    // again: before curvature rounds, which start from this point and lower
    // the average curvature less without it. An energy stage alone (G-code
    // programs, the scale benchmark) skips it: on long noisy paths it costs
    // up to a quarter of the Newton steps for 0.03 % less energy.
    auto run_barrier = [&](const BandMatrix& h, const std::vector<double>& g, int max_iterations, bool refine_at_end) {
        int adapts = 0, used = 0;
        while (true) {
            settings.max_centrings = 1;
            settings.max_iterations = max_iterations - used;
            const auto out = detail::barrier_solve(h, g, fixed, rows, dim, settings, state.x, barrier_t, work);
            used += out.iterations;
            res.iterations += out.iterations;
            // Not strictly feasible (rounding at the boundary after a
            // refinement): x stays as it is, a feasible point of the rows.
            if (out.iterations == 0 && !out.converged) {
                all_converged = false;
                break;
            }
            if (adapts < 6 && (refine_at_end || !out.converged)) {
                // barrier_solve leaves y = A x of these rows (empty when it had none).
                const double* y = work.y.size() == rows.rows() * dim ? work.y.data() : nullptr;
                const auto pieces = adapt_pieces(rows, state.x, y, p, dim, radius);
                if (pieces != rows.all_pieces()) {
                    rows = ConstraintRows(rows, pieces);
                    ++adapts;
                    if (used < max_iterations) continue;
                }
            }
            if (out.converged) break;
            // No Newton step taken (start not strictly feasible, or no descent at
            // this t): another call would do the same forever.
            if (used >= max_iterations || out.iterations == 0) {
                all_converged = false;
                break;
            }
        }
    };
    for (int round = 0; round <= o.peak_rounds; ++round) {
        const BandMatrix h = energy_matrix(basis, rows, weights);
        barrier_t = 0.0;  // a new objective: start the barrier path again
        work.lambda.clear();
        std::vector<double> g;
        tpsmooth::detail::reserve_large(g, pv.size(), true);
        h.multiply(pv, g, dim);
        // P^T H P without the cancellation of P^T (H P) far from the origin;
        // with every weight 1 (round 0) it is the input's energy, taken above.
        settings.energy_offset = round == 0 ? res.energy_before : detail::bending_energy(basis, weights);
        if (o.solver == OptimalSolver::admm) {
            for (int adapt = 0; adapt < 6; ++adapt) {
                const auto out = detail::admm_solve(h, g, fixed, rows, dim, settings, state);
                res.iterations += out.iterations;
                all_converged = all_converged && out.converged;
                const auto pieces = adapt_pieces(rows, state.x, nullptr, p, dim, radius);
                if (pieces == rows.all_pieces()) break;
                ConstraintRows next(rows, pieces);
                transfer(rows, next, state, dim, radius);
                rows = std::move(next);
            }
        } else {
            run_barrier(h, g, o.max_iterations, curvature_stage);
        }
        ++res.rounds;
        const bool last_round = round == o.peak_rounds || o.peak_exponent == 0.0;
        if (round == 0 && last_round) {
            // The plain energy alone: nothing to compare it with, so no
            // measure of it (0.8 s of the 10^6 benchmark path's ~10).
            best_delta = state.x;
            best_round = 0;
            break;
        }
        std::vector<double> q(pv);
        for (std::size_t i = 0; i < q.size(); ++i) q[i] += state.x[i];
        const PathMeasure after = measure(rows, q, p, dim, o);
        // The plain energy (round 0) is the objective; a reweighted round
        // replaces it only when its machining time estimate is lower.
        // Toward the mean: a round is kept only if its time estimate stays
        // within 1 % of the plain energy's; unchecked, the rounds trade time
        // for mean curvature (case 1 at R = 0.25, 10 rounds: mean -7 %,
        // planned time +22 %).
        if (round == 0 ? (plain_time = after.time, true)
                       : toward_mean ? after.kappa_mean < best_kappa && after.time <= 1.01 * plain_time
                                     : after.time < best_time) {
            best_time = after.time;
            best_kappa = after.kappa_mean;
            best_delta = state.x;
            best_round = round;
        }
        if (last_round) break;
        // IRLS toward the curvature peaks: the weight of a span follows the
        // largest curvature of it and its neighbours, relative to the mean.
        const double kref = std::max(after.kappa_mean, 1e-12);
        for (std::size_t s = 0; s < rows.spans() && toward_mean; ++s)
            weights[s] = std::clamp(std::pow(std::max(after.span_kappa[s], 1e-3 * kref) / kref, o.peak_exponent),
                                    1.0 / max_weight, max_weight);
        for (std::size_t s = 0; s < rows.spans() && !toward_mean; ++s) {
            double k = after.span_kappa[s];
            if (s > 0) k = std::max(k, after.span_kappa[s - 1]);
            if (s + 1 < rows.spans()) k = std::max(k, after.span_kappa[s + 1]);
            weights[s] = std::clamp(std::pow(k / kref, o.peak_exponent), 1.0, max_weight);
        }
    }

    // The curvature stage: Gauss-Newton IRLS toward the L1 norm of kappa at
    // the samples (the mean that Table 1 reports), warm-started from the
    // energy's solution, each round a barrier QP on the same certified rows
    // with a proximal term and a share of the bending energy
    // (detail::curvature_round). Much of case 4's gain is in the
    // parametrization: the rounds move control points along the path so that
    // fewer of the parameter-uniform samples fall on the fillets (the paper's
    // average is per parameter, not per length).
    //
    // The planner judges every round: a round whose planned time gives up
    // more than 1 - curvature_time_keep of the energy solution's planned
    // saving is undone and the next round starts from the same point with 3x
    // the energy share (the bending energy is what keeps the energy solution
    // fast); a round within it is the next start, and the share shrinks by
    // 0.7, so the rounds go as far toward L1 as the machining time allows.
    // The result is the lowest mean among those rounds (below the energy
    // solution's and the input's), else the energy solution. The planner,
    // not the steady-state estimate sum ds / vlim, judges: the estimate let
    // rounds past the cap on case 4 and rejected faster ones on case 1.
    //
    // The stage ends at a round that lowers the best mean by less than
    // curvature_stop, or after curvature_patience rounds without a new best.
    // Each round is centred to `accuracy`; curvature_round_steps > 0 takes
    // that many Newton steps per round instead and carries t over (less CPU,
    // but higher averages and slower plans on some bench rows, so an option).
    // The constants and the alternatives tried: docs/benchmarks.md.
    if (curvature_stage) {
        const auto cs = detail::curvature_samples(basis, o.precision);
        const BandMatrix h_energy = energy_matrix(basis, rows, std::vector<double>(rows.spans(), 1.0));
        std::vector<double> q(pv.size());
        auto mean_of = [&](const std::vector<double>& delta) {
            for (std::size_t i = 0; i < q.size(); ++i) q[i] = pv[i] + delta[i];
            return detail::metric_mean(cs, detail::sample_curvature(cs, q, dim));
        };
        const feed::FeedLimits limits{o.feed, o.accel, o.jerk};
        std::vector<Vec3> moved(n);
        auto planned = [&](const std::vector<double>& delta) {
            for (std::size_t i = 0; i < n; ++i) {
                Vec3 v = basis.control_points()[i];
                for (std::size_t c = 0; c < dim; ++c) v[static_cast<long>(c)] += delta[i * dim + c];
                moved[i] = v;
            }
            return feed::plan(basis.with_control_points(moved), limits).plan.time();
        };
        const double t_energy = planned(best_delta);
        const double t_input = feed::plan(basis, limits).plan.time();
        const double cap = t_energy + (1.0 - o.curvature_time_keep) * std::max(t_input - t_energy, 0.0);
        const double input_mean = mean_of(std::vector<double>(pv.size(), 0.0));
        double best_mean = mean_of(best_delta);
        std::vector<double> start = best_delta;
        double start_mean = best_mean;
        double start_time = t_energy;  // planned(start)
        double share = o.curvature_energy_share;
        settings.h_interleaved = true;
        const bool energy_converged = all_converged;  // a round's iteration cap is not a failure
        for (int round = 0, since_best = 0; round < o.curvature_rounds && since_best < o.curvature_patience;
             ++round, ++since_best) {
            const auto qp = detail::curvature_round(cs, pv, start, start_mean, h_energy, dim, o.curvature_floor,
                                                    o.curvature_proximal, share);
            if (!(qp.model_value > 0.0)) break;  // straight already: nothing to lower
            settings.energy_offset = qp.offset;
            state.x = start;
            // Centred rounds start from the last solve's multipliers (the
            // rows are the same, the model moved a little): 15 % fewer
            // Newton steps over the bench. Inexact rounds start on the
            // central path of their t: carried multipliers cost them time
            // on case 3 at R = 0.025.
            if (o.curvature_round_steps > 0) work.lambda.clear();
            // Warm start: the barrier path joins at a gap of
            // curvature_warm_gap (20 %) of the model's value instead of
            // starting from the analytic centre; 5 % takes twice the Newton
            // steps on long noisy paths for the same result.
            const double t_start = 2.0 * static_cast<double>(rows.rows()) / (o.curvature_warm_gap * qp.model_value);
            if (o.curvature_round_steps == 0 || round == 0) {
                barrier_t = t_start;
            } else {
                // Inexact rounds: successive models differ a little, so the
                // last round's point is nearly centred for this one, and t
                // goes on from where the last round left it (barrier_solve
                // grows it 20x at each centring it completes), between the
                // warm start's and the final accuracy's.
                const double t_final =
                    2.0 * static_cast<double>(rows.rows()) / (settings.eps_energy * qp.model_value);
                barrier_t = std::clamp(barrier_t, t_start, std::max(t_start, t_final));
            }
            run_barrier(qp.h, qp.g,
                        std::min(o.max_iterations, o.curvature_round_steps > 0 ? o.curvature_round_steps
                                                                                 : o.curvature_max_iterations),
                        true);
            ++res.rounds;
            // A round that moved nothing has its start's plan and mean: no
            // second plan of the same path (a plan costs more than such a
            // round).
            const bool moved = state.x != start;
            const double t_round = moved ? planned(state.x) : start_time;
            if (t_round > cap) {
                share = std::max(share * o.curvature_share_grow, 1e-3);
                continue;
            }
            start = state.x;
            start_time = t_round;
            share *= o.curvature_share_shrink;
            const double m_new = moved ? mean_of(state.x) : start_mean;
            start_mean = m_new;
            if (m_new < best_mean && m_new <= input_mean) {
                const double gain = (best_mean - m_new) / best_mean;
                best_delta = state.x;
                best_mean = m_new;
                best_round = res.rounds - 1;
                res.curvature_stage = true;
                since_best = -1;
                if (gain < o.curvature_stop) break;
            }
        }
        settings.h_interleaved = false;
        all_converged = energy_converged;
    }

    // Certificate and back-off: D(lambda Delta) = lambda D(Delta).
    auto build = [&](double lambda) {
        std::vector<Vec3> qpts;
        tpsmooth::detail::reserve_large(qpts, n, true);
        for (std::size_t i = 0; i < n; ++i) {
            Vec3 v = basis.control_points()[i];
            for (std::size_t c = 0; c < dim; ++c) v[static_cast<long>(c)] += lambda * best_delta[i * dim + c];
            qpts.push_back(v);
        }
        return basis.with_control_points(std::move(qpts));
    };
    double lambda = 1.0;
    BSpline q = build(lambda);
    DeviationBound bound = max_norm_bound(difference(q, basis));
    for (int k = 0; k < 8 && bound.certified > radius; ++k) {
        lambda *= radius / bound.certified * (1.0 - 1e-9);
        q = build(lambda);
        bound = max_norm_bound(difference(q, basis));
    }
    if (bound.certified > radius) {
        res.reverted = true;
        res.note = "the certificate did not reach the tolerance after back-off: input returned unchanged";
        return res;
    }
    const double e_after = detail::bending_energy(q);
    const double avg_after = curvature_average(q, o.precision);  // once: the check and the report
    if (res.curvature_stage ? avg_after > res.curvature_avg_before : e_after > res.energy_before) {
        res.reverted = true;
        res.note = "the objective rose above the input's: input returned unchanged";
        return res;
    }
    res.path = std::move(q);
    res.energy_after = e_after;
    res.deviation_certified = bound.certified;
    res.deviation_sampled = bound.sampled;
    res.scale = lambda;
    res.best_round = best_round;
    res.curvature_avg_after = avg_after;
    res.note = fmt::format("{} after {} rounds (best {}), {} {}{}",
                           all_converged ? "converged" : "iteration limit reached", res.rounds, best_round,
                           res.iterations, o.solver == OptimalSolver::admm ? "ADMM iterations" : "Newton steps", lambda < 1.0 ? fmt::format(", backed off by {:.3g}", 1.0 - lambda) : "");
    return res;
}

}  // namespace

OptimalResult smooth_optimal(const BSpline& input, const OptimalOptions& options) {
    return optimize(input, Settings{options, {}});
}

OptimalResult detail::smooth_optimal_tuned(const BSpline& input, const OptimalOptions& options,
                                           const OptimalTuning& tuning) {
    return optimize(input, Settings{options, tuning});
}

}  // namespace tpsmooth::smooth
