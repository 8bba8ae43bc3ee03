// The optimizer's QP by a primal log-barrier method (Boyd & Vandenberghe,
// Convex Optimization, sec. 11.3): Newton steps on a block-banded Hessian,
// so the work per step is O(n) and the number of steps barely depends on n
// (ADMM needed about 1500 iterations on the noisy benchmark path).
#include <algorithm>
#include <array>
#include <cmath>

#include "tpsmooth/smooth/detail/optimal_parts.hpp"

namespace tpsmooth::smooth::detail {
namespace {

constexpr std::size_t max_p1 = static_cast<std::size_t>(max_degree) + 1;
// t <- 20 t per centring (B&V 11.3.3: 10..20 typical). Measured on the
// noisy 10^3/10^4 benchmark paths: 10 -> 81/113 Newton steps, 20 with the
// inexact centring below -> 63/52, 50 -> a centring that stalls.
constexpr double barrier_growth = 20.0;
// Centred when lambda^2 / 2 <= 1e-3 m: the suboptimality of an inexact centre
// is about lambda^2 / t, a tenth of a percent of the gap bound m / t, so a
// tighter centre buys nothing (B&V 11.3.3); an absolute 1e-4 cost 2x steps.
double centring_tol(std::size_t m) { return std::max(1e-4, 1e-3 * static_cast<double>(m)); }
constexpr double armijo = 0.25;
constexpr int max_backtracks = 60;

}  // namespace

AdmmOutcome barrier_solve(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                          const ConstraintRows& a, std::size_t dim, const AdmmSettings& st,
                          std::vector<double>& x, double& t) {
    // h: one n x n block per coordinate, or (h_interleaved) the whole
    // (n dim) x (n dim) matrix on interleaved coordinates.
    const std::size_t hd_dim = st.h_interleaved ? 1 : dim;
    const std::size_t n = st.h_interleaved ? h.n / dim : h.n, m = a.rows(), p = a.degree();
    const std::size_t nd = n * dim;
    const double r2 = st.radius * st.radius;
    AdmmOutcome out;
    if (x.size() != nd) x.assign(nd, 0.0);
    const double e0 = st.energy_offset;
    if (!(e0 > 0.0)) {
        out.converged = true;
        return out;
    }
    std::vector<double> y, hx, grad(nd), dx, ad, hd, w(m * dim);
    a.apply(x, y, dim);
    h.multiply(x, hx, hd_dim);
    double f = 0.0;
    for (std::size_t i = 0; i < nd; ++i) f += x[i] * (0.5 * hx[i] + g[i]);
    // Initial t: the gap bound m / t starts at E(0) / 2, the energy scale.
    if (t <= 0.0) t = static_cast<double>(m) / (0.5 * e0);
    const std::size_t bw = dim * (p + 1) - 1;
    std::array<double, max_p1> wt{};
    std::array<double, max_p1 * max_p1> iso{};           // per span: sum 2/s w w^T, lower
    std::array<double, max_p1 * max_p1 * 9> rank{};      // per span: sum v v^T, lower
    std::array<double, max_p1 * 3> v{};
    const double newton_done = centring_tol(m);
    const double growth = barrier_growth;
    int centrings = 0;
    auto barrier = [&](const std::vector<double>& yy, const std::vector<double>* dd, double alpha, bool& ok) {
        double phi = 0.0;
        ok = true;
        for (std::size_t r = 0; r < m; ++r) {
            double nn = 0.0;
            for (std::size_t c = 0; c < dim; ++c) {
                const double v = yy[r * dim + c] + (dd ? alpha * (*dd)[r * dim + c] : 0.0);
                nn += v * v;
            }
            const double s = r2 - nn;
            if (!(s > 0.0)) {
                ok = false;
                return 0.0;
            }
            phi -= std::log(s);
        }
        return phi;
    };
    bool ok = true;
    double phi = barrier(y, nullptr, 0.0, ok);
    if (!ok) return out;  // not strictly feasible: the caller starts from x = 0
    int steps = 0;
    while (true) {
        for (int inner = 0; inner < 100 && steps < st.max_iterations; ++inner) {
            // Gradient t (H x + g) + A^T (2 y / s) and the Hessian.
            for (std::size_t r = 0; r < m; ++r) {
                double nn = 0.0;
                for (std::size_t c = 0; c < dim; ++c) nn += y[r * dim + c] * y[r * dim + c];
                const double s = r2 - nn;
                for (std::size_t c = 0; c < dim; ++c) w[r * dim + c] = 2.0 * y[r * dim + c] / s;
            }
            a.apply_transpose(w, grad, dim);
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t c = 0; c < dim; ++c) {
                    const std::size_t q = i * dim + c;
                    grad[q] = fixed[i] ? 0.0 : grad[q] + t * (hx[q] + g[q]);
                }
            BandMatrix k(nd, bw);
            if (st.h_interleaved) {
                for (std::size_t i = 0; i < nd; ++i)
                    for (std::size_t b = 0; b <= h.bw && b <= i; ++b) k.at(i, b) += t * h.at(i, b);
            } else {
                for (std::size_t i = 0; i < n; ++i)
                    for (std::size_t b = 0; b <= h.bw && b <= i; ++b)
                        for (std::size_t c = 0; c < dim; ++c) k.at(i * dim + c, b * dim) += t * h.at(i, b);
            }
            // Per span: the local (p+1) dim block of sum_r w_r w_r^T (x) M_r,
            // M_r = 2 I / s + 4 y y^T / s^2 (Hessian of -log(R^2 - |y|^2)),
            // then one scatter into the band.
            for (std::size_t sp = 0; sp < a.spans(); ++sp) {
                const std::size_t k0 = a.knot_index(sp) - p;
                const std::size_t ld = (p + 1) * dim;
                std::fill_n(iso.begin(), max_p1 * (p + 1), 0.0);
                std::fill_n(rank.begin(), ld * ld, 0.0);
                for (std::size_t r = a.span_begin(sp); r < a.span_end(sp); ++r) {
                    a.row_weights(sp, r - a.span_begin(sp), wt.data());
                    const double* yr = &y[r * dim];
                    double nn = 0.0;
                    for (std::size_t c = 0; c < dim; ++c) nn += yr[c] * yr[c];
                    const double inv = 1.0 / (r2 - nn);
                    const double two = 2.0 * inv;  // v = (2/s) w (x) y, so v v^T carries 4/s^2
                    for (std::size_t aa = 0; aa <= p; ++aa) {
                        for (std::size_t c = 0; c < dim; ++c) v[aa * dim + c] = two * wt[aa] * yr[c];
                        for (std::size_t bb = 0; bb <= aa; ++bb) iso[aa * max_p1 + bb] += two * wt[aa] * wt[bb];
                    }
                    for (std::size_t i = 0; i < ld; ++i)
                        for (std::size_t j = 0; j <= i; ++j) rank[i * ld + j] += v[i] * v[j];
                }
                for (std::size_t i = 0; i < ld; ++i)
                    for (std::size_t j = 0; j <= i; ++j) {
                        const std::size_t aa = i / dim, bb = j / dim;
                        double v = rank[i * ld + j];
                        if (i % dim == j % dim) v += iso[aa * max_p1 + bb];
                        k.at(k0 * dim + i, i - j) += v;
                    }
            }
            for (std::size_t i = 0; i < n; ++i) {
                if (!fixed[i]) continue;
                for (std::size_t c = 0; c < dim; ++c) {
                    const std::size_t q = i * dim + c;
                    for (std::size_t b = 1; b <= bw; ++b) {
                        if (b <= q) k.at(q, b) = 0.0;
                        if (q + b < nd) k.at(q + b, b) = 0.0;
                    }
                    k.at(q, 0) = 1.0;
                }
            }
            dx = grad;
            BandLdlt(std::move(k), true).solve(dx, 1);
            double lambda2 = 0.0;
            for (std::size_t i = 0; i < nd; ++i) lambda2 += grad[i] * dx[i], dx[i] = -dx[i];
            ++steps;
            if (0.5 * lambda2 <= newton_done) break;
            // Line search on F = t f + phi along dx, feasibility first.
            a.apply(dx, ad, dim);
            h.multiply(dx, hd, hd_dim);
            double fd = 0.0, dhd = 0.0;
            for (std::size_t i = 0; i < nd; ++i) fd += (hx[i] + g[i]) * dx[i], dhd += dx[i] * hd[i];
            // Largest step keeping every row inside the ball (a quadratic in
            // alpha per row), then 0.99 of it: one log sweep per step, usually.
            double alpha = 1.0;
            for (std::size_t r = 0; r < m; ++r) {
                double yy = 0.0, yd = 0.0, dd = 0.0;
                for (std::size_t c = 0; c < dim; ++c) {
                    yy += y[r * dim + c] * y[r * dim + c];
                    yd += y[r * dim + c] * ad[r * dim + c];
                    dd += ad[r * dim + c] * ad[r * dim + c];
                }
                if (dd <= 0.0) continue;
                const double root = (-yd + std::sqrt(std::max(yd * yd + dd * (r2 - yy), 0.0))) / dd;
                alpha = std::min(alpha, 0.99 * root);
            }
            double phi_new = 0.0;
            int bt = 0;
            for (; bt < max_backtracks; ++bt, alpha *= 0.5) {
                phi_new = barrier(y, &ad, alpha, ok);
                if (!ok) continue;
                const double f_new = f + alpha * fd + 0.5 * alpha * alpha * dhd;
                if (t * f_new + phi_new <= t * f + phi - armijo * alpha * lambda2) break;
            }
            if (bt == max_backtracks) break;  // no progress possible at this t
            for (std::size_t i = 0; i < nd; ++i) x[i] += alpha * dx[i], hx[i] += alpha * hd[i];
            for (std::size_t i = 0; i < m * dim; ++i) y[i] += alpha * ad[i];
            f += alpha * fd + 0.5 * alpha * alpha * dhd;
            phi = phi_new;
        }
        out.iterations = steps;
        const double energy = e0 + 2.0 * f;
        out.energy = energy;
        out.dual = 2.0 * static_cast<double>(m) / t / std::max(energy, 1e-8 * e0);
        if (out.dual <= st.eps_energy) {
            out.converged = true;
            break;
        }
        if (steps >= st.max_iterations) break;
        t *= growth;
        phi = barrier(y, nullptr, 0.0, ok);
        if (st.max_centrings > 0 && ++centrings >= st.max_centrings) break;
    }
    // Every iterate is strictly feasible: no primal residual.
    out.primal = 0.0;
    return out;
}

}  // namespace tpsmooth::smooth::detail
