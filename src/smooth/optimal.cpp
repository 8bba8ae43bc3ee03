// smooth_optimal: the driver. Why this formulation:
// - Energy integral |Q''|^2 dt is convex and an exact banded quadratic form
//   in the control points (bandwidth p), so each solve is O(n).
// - The feedrate is set by curvature peaks (v ~ kappa^(-2/3) where the jerk
//   limit binds, DESIGN.md), which the plain energy does not target. Later
//   rounds reweight the energy per span by (kappa_s / kappa_mean)^exponent
//   (iteratively reweighted least squares toward an L^q norm, q > 2) and the
//   round with the lowest estimated machining time is kept. Measured on the
//   noisy line (39 points 1 mm apart, two adjacent 0.3 mm bumps): at R =
//   0.025/0.125/0.25 the reweighted rounds lowered the largest curvature by
//   0.2-3 % (the peak is forced by the band at the bump) while the mean rose
//   2-9 % and the time estimate rose; so the default is 0 rounds (plain
//   energy) and `peak_rounds` is an option.
// - A negative exponent reweights toward the L1 norm of the curvature, the
//   average the paper's Table 1 reports (IRLS for L1: w_s ~ kappa_mean /
//   kappa_s, so straight spans stay straight instead of taking the curvature
//   that L2 spreads onto them). Measured with 6 rounds, exponent -1, on the
//   five bench cases: case 1 (S-curve with straight run-ins) goes from +0.4
//   .. +1.6 % average curvature (plain energy) to -0.7 .. -5.0 %, below the
//   paper's method; case 4 improves (-0.1 .. -6.9 % vs +2.5 .. +17 %) but
//   stays above the paper's; 6x the Newton steps, so not the default.
// - Constraint on the curve D, not on its B-spline control points: Bezier
//   points of D, each span cut into M_s pieces, converge to the curve as
//   M_s^-2, so the optimizer may use nearly all of the band (DESIGN.md,
//   "Certifying the band"). M_s doubles where the constraint is active and
//   its hull still leaves a gap to the sampled curve.
// - The final certificate is max_norm_bound(D), an independent hull bound
//   (its own subdivision, not the rows'): the barrier's iterates are strictly
//   feasible for the rows, ADMM leaves a small residual, and either may
//   exceed it by a hair. Then Delta is scaled by < 1: D is linear in Delta,
//   so the scaled D is exactly the scaled bound, and by convexity the energy
//   stays below the input's (the noisy benchmark path: backed off by 5e-5
//   .. 5e-4).
// - Cost (bench/optimal_bench.cpp): the barrier's Newton steps are all of
//   it; each is a few sweeps over the rows (gradient and Hessian in one,
//   the step bound, the barrier per line-search trial) and one banded
//   factorization, with the degree and dimension fixed at compile time and
//   every buffer kept across steps and solves (optimal_barrier.cpp).
#include "tpsmooth/smooth/optimal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/planner.hpp"
#include "tpsmooth/smooth/detail/optimal_parts.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::smooth {
namespace {

using detail::AdmmSettings;
using detail::AdmmState;
using detail::BandMatrix;
using detail::ConstraintRows;

constexpr std::size_t max_p1 = static_cast<std::size_t>(max_degree) + 1;
constexpr int max_pieces = 64;
// A span is active when its hull reaches this fraction of R; its pieces are
// doubled while hull - sampled max of D exceeds refine_gap * R.
constexpr double active_fraction = 0.95;
constexpr double refine_gap = 0.005;
constexpr double max_weight = 1e4;  // reweighting: largest weight ratio between spans

void check_options(const BSpline& in, const OptimalOptions& o) {
    if (!std::isfinite(o.tolerance) || o.tolerance <= 0.0)
        throw InvalidSpline(fmt::format("tolerance {}, expected a finite value > 0 (mm)", o.tolerance));
    if (o.refine < 0 || o.refine > 64) throw InvalidSpline(fmt::format("refine {}, expected 0..64", o.refine));
    if (o.max_iterations < 1)
        throw InvalidSpline(fmt::format("max-iterations {}, expected >= 1", o.max_iterations));
    if (!(o.accuracy > 0.0 && o.accuracy < 1.0))
        throw InvalidSpline(fmt::format("accuracy {}, expected 0 < accuracy < 1", o.accuracy));
    if (o.precision < 1) throw InvalidSpline(fmt::format("precision {}, expected >= 1", o.precision));
    if (o.peak_rounds < 0 || o.peak_rounds > 20)
        throw InvalidSpline(fmt::format("peak rounds {}, expected 0..20", o.peak_rounds));
    if (!(o.peak_exponent >= -2.0 && o.peak_exponent <= 4.0))
        throw InvalidSpline(fmt::format("peak exponent {}, expected -2..4", o.peak_exponent));
    if (o.curvature_rounds < 0 || o.curvature_rounds > 100)
        throw InvalidSpline(fmt::format("curvature rounds {}, expected 0..100", o.curvature_rounds));
    if (!(o.curvature_floor > 0.0) || !(o.curvature_proximal > 0.0) || !(o.curvature_warm_gap > 0.0) ||
        !(o.curvature_time_keep >= 0.0 && o.curvature_time_keep <= 1.0) ||
        !(o.curvature_estimate_keep >= 0.0 && o.curvature_estimate_keep <= 1.0) || o.curvature_max_iterations < 1)
        throw InvalidSpline("curvature stage options out of range (floor, proximal, warm gap > 0, "
                            "time keep in [0, 1], max iterations >= 1)");
    if (!(o.feed > 0.0) || !(o.accel > 0.0) || !(o.jerk > 0.0))
        throw InvalidSpline(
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
    std::vector<double> v(s.size() * dim);
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t c = 0; c < dim; ++c) v[i * dim + c] = s.control_points()[i][static_cast<long>(c)];
    return v;
}

// Point, first and second derivative of a Bezier (local u) by de Casteljau.
std::array<Vec3, 3> bezier_d2(const double* b, std::size_t p, std::size_t dim, double u) {
    std::array<Vec3, max_p1> d;
    for (std::size_t i = 0; i <= p; ++i) {
        d[i] = Vec3::Zero();
        for (std::size_t c = 0; c < dim; ++c) d[i][static_cast<long>(c)] = b[i * dim + c];
    }
    Vec3 d1 = Vec3::Zero(), d2 = Vec3::Zero();
    for (std::size_t r = 1; r <= p; ++r) {
        if (r == p - 1 && p >= 2) d2 = static_cast<double>(p * (p - 1)) * (d[2] - 2.0 * d[1] + d[0]);
        if (r == p) d1 = static_cast<double>(p) * (d[1] - d[0]);
        for (std::size_t i = 0; i + r <= p; ++i) d[i] = (1.0 - u) * d[i] + u * d[i + 1];
    }
    return {d[0], d1, d2};
}

double kappa(const Vec3& d1, const Vec3& d2) {
    const double sp = d1.norm();
    return sp < tol::tiny_speed ? 0.0 : d1.cross(d2).norm() / (sp * sp * sp);
}

struct PathMeasure {
    std::vector<double> span_kappa;  // max kappa over each span's samples
    double time = 0.0;               // sum ds / min(F, cbrt(J / kappa^2)) (s)
    double kappa_mean = 0.0;
};

// Curvature per span and the steady-state time estimate, from Bezier points
// of the spline with control points x: O(spans * precision).
PathMeasure measure(const ConstraintRows& rows, const std::vector<double>& x, std::size_t p, std::size_t dim,
                    const OptimalOptions& o) {
    PathMeasure m;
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
                const double v = std::min(o.feed, std::cbrt(o.jerk / std::max(km * km, 1e-300)));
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
// the new piece counts (equal to the old ones when nothing changes).
std::vector<int> adapt_pieces(const ConstraintRows& rows, const std::vector<double>& delta, std::size_t p,
                              std::size_t dim, double radius) {
    std::vector<int> pieces = rows.all_pieces();
    std::array<double, max_p1 * 3> b{};
    std::array<double, (max_pieces * max_degree + 1) * 3> ax{};  // one span's rows
    for (std::size_t s = 0; s < rows.spans(); ++s) {
        if (pieces[s] >= max_pieces) continue;
        rows.span_rows(s, delta, dim, ax.data());
        double hull = 0.0;
        for (std::size_t r = 0; r < rows.span_end(s) - rows.span_begin(s); ++r) {
            double nn = 0.0;
            for (std::size_t c = 0; c < dim; ++c) nn += ax[r * dim + c] * ax[r * dim + c];
            hull = std::max(hull, std::sqrt(nn));
        }
        // The shared first point of the next span is not in this span's rows.
        if (hull < active_fraction * radius) continue;
        rows.bezier_points(s, delta, dim, b.data());
        const int q = 8 * pieces[s];
        double curve = 0.0;
        for (int j = 0; j <= q; ++j) curve = std::max(curve, bezier_d2(b.data(), p, dim, static_cast<double>(j) / q)[0].norm());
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

}  // namespace

OptimalResult smooth_optimal(const BSpline& input, const OptimalOptions& o) {
    check_options(input, o);
    const BSpline basis = refined(input, o.refine);
    const auto p = static_cast<std::size_t>(basis.degree());
    const auto dim = static_cast<std::size_t>(basis.dimension());
    const std::size_t n = basis.size();
    const double radius = o.tolerance;

    OptimalResult res{{input, 0, 0.0, 0.0, 0.0, 0.0, false, ""}, 0.0, 0.0, 1.0, 0, -1};
    res.curvature_avg_before = curvature_stats(input, o.precision).average;
    res.curvature_avg_after = res.curvature_avg_before;
    res.energy_before = detail::bending_energy(basis);
    res.energy_after = res.energy_before;

    std::vector<char> fixed(n, 0);
    if (o.fix_ends) fixed.front() = fixed.back() = 1;
    if (o.fix_tangents && n >= 2) fixed[1] = fixed[n - 2] = 1;
    if (std::all_of(fixed.begin(), fixed.end(), [](char f) { return f != 0; })) {
        res.note = "every control point is fixed: nothing to optimize";
        return res;
    }

    const std::vector<double> pv = flatten(basis, dim);
    ConstraintRows rows(basis, std::vector<int>(detail::nonempty_spans(basis).size(), 4));
    std::vector<double> weights(rows.spans(), 1.0);
    AdmmState state;
    AdmmSettings settings;
    settings.radius = radius;
    settings.max_iterations = o.max_iterations;
    settings.eps_primal = 0.1 * o.accuracy;
    settings.eps_dual = 0.1 * o.accuracy;
    settings.eps_energy = 0.1 * o.accuracy;

    std::vector<double> best_delta(n * dim, 0.0);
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

    double barrier_t = 0.0;
    detail::BarrierWorkspace work;
    // One centring at a time, refining the pieces between centrings: finer
    // pieces' points are convex combinations of the coarser ones, so x stays
    // strictly feasible and the path goes on at the same t (no restart).
    auto run_barrier = [&](const BandMatrix& h, const std::vector<double>& g, int max_iterations) {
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
            if (adapts < 6) {
                const auto pieces = adapt_pieces(rows, state.x, p, dim, radius);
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
        std::vector<double> g;
        h.multiply(pv, g, dim);
        settings.energy_offset = 0.0;
        for (std::size_t i = 0; i < pv.size(); ++i) settings.energy_offset += pv[i] * g[i];
        if (o.solver == OptimalSolver::admm) {
            for (int adapt = 0; adapt < 6; ++adapt) {
                const auto out = detail::admm_solve(h, g, fixed, rows, dim, settings, state);
                res.iterations += out.iterations;
                all_converged = all_converged && out.converged;
                const auto pieces = adapt_pieces(rows, state.x, p, dim, radius);
                if (pieces == rows.all_pieces()) break;
                ConstraintRows next(rows, pieces);
                transfer(rows, next, state, dim, radius);
                rows = std::move(next);
            }
        } else {
            run_barrier(h, g, o.max_iterations);
        }
        ++res.rounds;
        std::vector<double> q(pv);
        for (std::size_t i = 0; i < q.size(); ++i) q[i] += state.x[i];
        const PathMeasure after = measure(rows, q, p, dim, o);
        // The plain energy (round 0) is the objective; a reweighted round
        // replaces it only when its machining time estimate is lower.
        // Toward the mean: a round is kept only if its time estimate stays
        // within 1 % of the plain energy's (measured on case 1 at R = 0.25:
        // 10 rounds lowered the mean 7 % and raised the planned time 22 %).
        if (round == 0 ? (plain_time = after.time, true)
                       : toward_mean ? after.kappa_mean < best_kappa && after.time <= 1.01 * plain_time
                                     : after.time < best_time) {
            best_time = after.time;
            best_kappa = after.kappa_mean;
            best_delta = state.x;
            best_round = round;
        }
        if (round == o.peak_rounds || o.peak_exponent == 0.0) break;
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
    // with a proximal term and a share of the bending energy. Measured on the
    // bench cases (12 rounds): case 4 (zig-zag) goes from +2.5 .. +17 %
    // average curvature (energy alone) to -12.7 .. -13.8 %, case 1 at R =
    // 0.125 / 0.25 from +1.4 / +1.6 % to -3.2 / -4.1 %, every row still faster
    // to machine than the paper's method. Much of case 4's gain is in the
    // parametrization: the rounds move control points along the path so that
    // fewer of the parameter-uniform samples fall on the fillets (the paper's
    // average is per parameter, not per length). Selecting by the time
    // estimate alone let slower rounds through on cases 3 and 4 (it ignores
    // acceleration), so the planner has the last word.
    if (o.curvature_rounds > 0 && p >= 2 && o.solver == OptimalSolver::barrier) {
        const auto cs = detail::curvature_samples(basis, o.precision);
        const BandMatrix h_energy = energy_matrix(basis, rows, std::vector<double>(rows.spans(), 1.0));
        std::vector<double> q(pv);
        for (std::size_t i = 0; i < q.size(); ++i) q[i] += best_delta[i];
        const double energy_mean = detail::metric_mean(cs, detail::sample_curvature(cs, q, dim));
        struct Candidate {
            double mean;
            int round;
            std::vector<double> delta;
        };
        std::vector<Candidate> candidates;
        // A candidate round has a mean below the energy solution's and the
        // input's, and keeps curvature_estimate_keep of the energy solution's
        // saving in the time estimate.
        const double input_time = measure(rows, pv, p, dim, o).time;
        const double time_cap =
            plain_time + (1.0 - o.curvature_estimate_keep) * std::max(input_time - plain_time, 0.0);
        const double input_mean = detail::metric_mean(cs, detail::sample_curvature(cs, pv, dim));
        state.x = best_delta;
        settings.h_interleaved = true;
        const bool energy_converged = all_converged;  // a round's iteration cap is not a failure
        std::vector<double> round_start;
        double mean = energy_mean;  // of q, the start of each round (the last round's m_new)
        for (int round = 0; round < o.curvature_rounds; ++round) {
            auto model = detail::curvature_model(cs, q, n, dim, o.curvature_floor * std::max(mean, 1e-12));
            BandMatrix& h = model.h;
            // Proximal term mu |x - x_k|^2: the linearization holds near q
            // only, so each round stays near it (a trust region).
            double trace = 0.0;
            for (std::size_t i = 0; i < h.n; ++i) trace += h.at(i, 0);
            const double mu = o.curvature_proximal * trace / static_cast<double>(h.n);
            for (std::size_t i = 0; i < h.n; ++i) h.at(i, 0) += mu;
            // In x = x_k + d: f = x^T h x / 2 + (b - h x_k)^T x, and
            // model = 2 f + value + x_k^T h x_k - 2 b^T x_k.
            std::vector<double> hx;
            h.multiply(state.x, hx, 1);
            std::vector<double> g(model.b);
            settings.energy_offset = model.value;
            for (std::size_t i = 0; i < g.size(); ++i) {
                g[i] -= hx[i];
                settings.energy_offset += state.x[i] * hx[i] - 2.0 * model.b[i] * state.x[i];
            }
            // Plus eps (P + x)^T H_E (P + x), eps * E(q) = curvature_energy_share * model value:
            // the bending energy is what keeps the energy solution fast.
            if (o.curvature_energy_share > 0.0) {
                std::vector<double> eq, ep;
                h_energy.multiply(q, eq, dim);
                h_energy.multiply(pv, ep, dim);
                double eq_v = 0.0, ep_v = 0.0;
                for (std::size_t i = 0; i < q.size(); ++i) eq_v += q[i] * eq[i], ep_v += pv[i] * ep[i];
                const double eps = eq_v > 0.0 ? o.curvature_energy_share * model.value / eq_v : 0.0;
                for (std::size_t i = 0; i < n; ++i)
                    for (std::size_t b = 0; b <= h_energy.bw && b <= i; ++b)
                        for (std::size_t c = 0; c < dim; ++c) h.at(i * dim + c, b * dim) += eps * h_energy.at(i, b);
                for (std::size_t i = 0; i < g.size(); ++i) g[i] += eps * ep[i];
                settings.energy_offset += eps * ep_v;
            }
            const double model_value = model.value;
            if (!(model_value > 0.0)) break;  // straight already: nothing to lower
            // Warm start: the barrier path joins at a gap of a few % of the
            // model's value instead of starting from the analytic centre.
            barrier_t = 2.0 * static_cast<double>(rows.rows()) / (o.curvature_warm_gap * model_value);
            round_start = state.x;
            const std::size_t rows_before = rows.rows();
            run_barrier(h, g, std::min(o.max_iterations, o.curvature_max_iterations));
            ++res.rounds;
            // A round that moved nothing (and refined no piece) leaves every
            // input of the next round as it was: the rest would repeat it
            // bit for bit (the same candidate again), so stop here.
            if (state.x == round_start && rows.rows() == rows_before) break;
            for (std::size_t i = 0; i < q.size(); ++i) q[i] = pv[i] + state.x[i];
            const double m_new = detail::metric_mean(cs, detail::sample_curvature(cs, q, dim));
            const PathMeasure after = measure(rows, q, p, dim, o);
            if (m_new < energy_mean && m_new <= input_mean && after.time <= time_cap)
                candidates.push_back({m_new, res.rounds - 1, state.x});
            mean = m_new;
        }
        settings.h_interleaved = false;
        all_converged = energy_converged;
        // The planner decides: the lowest mean whose planned time keeps
        // curvature_time_keep of the energy solution's planned saving (the
        // estimate above ignores acceleration and misjudged cases 3 and 4).
        std::sort(candidates.begin(), candidates.end(),
                  [](const Candidate& a, const Candidate& b) { return a.mean < b.mean || (a.mean == b.mean && a.round < b.round); });
        if (!candidates.empty()) {
            const feed::FeedLimits limits{o.feed, o.accel, o.jerk};
            auto planned = [&](const std::vector<double>& delta) {
                std::vector<Vec3> pts(n);
                for (std::size_t i = 0; i < n; ++i) {
                    Vec3 v = basis.control_points()[i];
                    for (std::size_t c = 0; c < dim; ++c) v[static_cast<long>(c)] += delta[i * dim + c];
                    pts[i] = v;
                }
                return feed::plan(basis.with_control_points(pts), limits).plan.time();
            };
            const double t_energy = planned(best_delta);
            const double t_input = feed::plan(basis, limits).plan.time();
            const double cap = t_energy + (1.0 - o.curvature_time_keep) * std::max(t_input - t_energy, 0.0);
            for (const Candidate& c : candidates)
                if (planned(c.delta) <= cap) {
                    best_delta = c.delta;
                    best_round = c.round;
                    res.curvature_stage = true;
                    break;
                }
        }
    }

    // Certificate and back-off: D(lambda Delta) = lambda D(Delta).
    std::vector<Vec3> qpts(n);
    auto build = [&](double lambda) {
        for (std::size_t i = 0; i < n; ++i) {
            Vec3 v = basis.control_points()[i];
            for (std::size_t c = 0; c < dim; ++c) v[static_cast<long>(c)] += lambda * best_delta[i * dim + c];
            qpts[i] = v;
        }
        return basis.with_control_points(qpts);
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
    if (res.curvature_stage ? curvature_stats(q, o.precision).average > res.curvature_avg_before
                            : e_after > res.energy_before) {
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
    res.curvature_avg_after = curvature_stats(res.path, o.precision).average;
    res.note = fmt::format("{} after {} rounds (best {}), {} {}{}",
                           all_converged ? "converged" : "iteration limit reached", res.rounds, best_round,
                           res.iterations, o.solver == OptimalSolver::admm ? "ADMM iterations" : "Newton steps", lambda < 1.0 ? fmt::format(", backed off by {:.3g}", 1.0 - lambda) : "");
    return res;
}

}  // namespace tpsmooth::smooth
