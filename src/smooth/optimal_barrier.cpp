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

constexpr double barrier_growth = 10.0;  // t <- 10 t per centering (B&V 11.3.3: 10..20 typical)
constexpr double newton_done = 1e-4;     // lambda^2 / 2 below this: centred (inexact centring is enough, B&V 11.3.3)
constexpr double armijo = 0.25;
constexpr int max_backtracks = 60;

}  // namespace

AdmmOutcome barrier_solve(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                          const ConstraintRows& a, std::size_t dim, const AdmmSettings& st,
                          std::vector<double>& x, double& t) {
    const std::size_t n = h.n, m = a.rows(), p = a.degree();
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
    h.multiply(x, hx, dim);
    double f = 0.0;
    for (std::size_t i = 0; i < nd; ++i) f += x[i] * (0.5 * hx[i] + g[i]);
    // Initial t: the gap bound m / t starts at E(0) / 2, the energy scale.
    if (t <= 0.0) t = static_cast<double>(m) / (0.5 * e0);
    const std::size_t bw = dim * (p + 1) - 1;
    std::array<double, (max_degree + 1)> wt{};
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
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t b = 0; b <= h.bw && b <= i; ++b)
                    for (std::size_t c = 0; c < dim; ++c) k.at(i * dim + c, b * dim) += t * h.at(i, b);
            for (std::size_t sp = 0; sp < a.spans(); ++sp) {
                const std::size_t k0 = a.knot_index(sp) - p;
                for (std::size_t r = a.span_begin(sp); r < a.span_end(sp); ++r) {
                    a.row_weights(sp, r - a.span_begin(sp), wt.data());
                    double nn = 0.0;
                    for (std::size_t c = 0; c < dim; ++c) nn += y[r * dim + c] * y[r * dim + c];
                    const double s = r2 - nn;
                    // Hessian of -log(R^2 - |y|^2): 2 I / s + 4 y y^T / s^2.
                    double mm[3][3];
                    for (std::size_t c = 0; c < dim; ++c)
                        for (std::size_t d = 0; d < dim; ++d)
                            mm[c][d] = (c == d ? 2.0 / s : 0.0) + 4.0 * y[r * dim + c] * y[r * dim + d] / (s * s);
                    for (std::size_t aa = 0; aa <= p; ++aa)
                        for (std::size_t bb = 0; bb <= aa; ++bb) {
                            const double ww = wt[aa] * wt[bb];
                            for (std::size_t c = 0; c < dim; ++c)
                                for (std::size_t d = 0; d < dim; ++d) {
                                    const std::size_t ii = (k0 + aa) * dim + c, jj = (k0 + bb) * dim + d;
                                    if (ii < jj) continue;  // aa == bb: the lower triangle once
                                    k.at(ii, ii - jj) += ww * mm[c][d];
                                }
                        }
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
            h.multiply(dx, hd, dim);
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
        t *= barrier_growth;
        phi = barrier(y, nullptr, 0.0, ok);
    }
    // Every iterate is strictly feasible: no primal residual.
    out.primal = 0.0;
    return out;
}

}  // namespace tpsmooth::smooth::detail
