// ADMM for the optimizer's QP with ball constraints: the x-step is one
// banded solve with a factorization that only changes with rho, the z-step a
// projection per row, so each iteration costs O(n).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "smooth/optimal_parts.hpp"

namespace tpsmooth::smooth::detail {
namespace {

constexpr double over_relaxation = 1.6;  // Boyd et al. 2011, sec. 3.4.3: 1.5..1.8 speeds ADMM up

BandLdlt factor(const BandMatrix& h, const ConstraintRows& a, const std::vector<char>& fixed, double rho) {
    BandMatrix k = h;
    a.add_gram(k, rho);
    // Fixed variables: identity rows and columns, their value is pinned to 0.
    for (std::size_t i = 0; i < k.n; ++i) {
        if (!fixed[i]) continue;
        for (std::size_t b = 1; b <= k.bw; ++b) {
            if (b <= i) k.at(i, b) = 0.0;
            if (i + b < k.n) k.at(i + b, b) = 0.0;
        }
        k.at(i, 0) = 1.0;
    }
    return BandLdlt(std::move(k));
}

double inf_norm(const std::vector<double>& v) {
    double m = 0.0;
    for (const double x : v) m = std::max(m, std::abs(x));
    return m;
}

}  // namespace

AdmmOutcome admm_solve(const BandMatrix& h, const std::vector<double>& g, const std::vector<char>& fixed,
                       const ConstraintRows& a, std::size_t dim, const AdmmSettings& st, AdmmState& s) {
    const std::size_t n = h.n, m = a.rows();
    if (s.x.size() != n * dim) s.x.assign(n * dim, 0.0);
    if (s.z.size() != m * dim) a.apply(s.x, s.z, dim);
    if (s.u.size() != m * dim) s.u.assign(m * dim, 0.0);
    if (s.rho <= 0.0) {
        // Balance the two quadratic parts: rho A^T A about as large as H.
        BandMatrix ata(n, h.bw);
        a.add_gram(ata, 1.0);
        double th = 0.0, ta = 0.0;
        for (std::size_t i = 0; i < n; ++i)
            if (!fixed[i]) th += h.at(i, 0), ta += ata.at(i, 0);
        s.rho = ta > 0.0 && th > 0.0 ? th / ta : 1.0;
    }
    std::optional<BandLdlt> kk(factor(h, a, fixed, s.rho));
    const double r2 = st.radius * st.radius;
    std::vector<double> rhs, ax, w(m * dim), z_prev, tmp, hx;
    AdmmOutcome out;
    double last_energy = std::numeric_limits<double>::infinity();
    for (int it = 1; it <= st.max_iterations; ++it) {
        const bool check = it % st.check_every == 0 || it == st.max_iterations;
        for (std::size_t r = 0; r < m * dim; ++r) w[r] = s.z[r] - s.u[r];
        a.apply_transpose(w, rhs, dim);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t c = 0; c < dim; ++c)
                rhs[i * dim + c] = fixed[i] ? 0.0 : s.rho * rhs[i * dim + c] - g[i * dim + c];
        kk->solve(rhs, dim);
        s.x.swap(rhs);
        a.apply(s.x, ax, dim);
        if (check) z_prev = s.z;
        double primal = 0.0;
        for (std::size_t r = 0; r < m; ++r) {
            double v[3], nn = 0.0;
            for (std::size_t c = 0; c < dim; ++c) {
                const std::size_t q = r * dim + c;
                v[c] = over_relaxation * ax[q] + (1.0 - over_relaxation) * s.z[q] + s.u[q];
                nn += v[c] * v[c];
            }
            const double f = nn > r2 ? st.radius / std::sqrt(nn) : 1.0;  // projection on the ball
            double res = 0.0;
            for (std::size_t c = 0; c < dim; ++c) {
                const std::size_t q = r * dim + c;
                const double zn = f * v[c];
                s.u[q] = v[c] - zn;
                s.z[q] = zn;
                res += (ax[q] - zn) * (ax[q] - zn);
            }
            primal = std::max(primal, res);
        }
        out.iterations = it;
        if (!check) continue;
        out.primal = std::sqrt(primal);
        // Dual residual rho A^T (z - z_prev) against the size of the two
        // gradient terms it balances (OSQP's relative criterion).
        for (std::size_t r = 0; r < m * dim; ++r) z_prev[r] = s.z[r] - z_prev[r];
        a.apply_transpose(z_prev, tmp, dim);
        for (std::size_t i = 0; i < n; ++i)
            if (fixed[i])
                for (std::size_t c = 0; c < dim; ++c) tmp[i * dim + c] = 0.0;
        const double dual_abs = s.rho * inf_norm(tmp);
        h.multiply(s.x, hx, dim);
        for (std::size_t i = 0; i < n * dim; ++i) hx[i] += g[i];
        a.apply_transpose(s.u, tmp, dim);
        const double scale = std::max({inf_norm(hx), s.rho * inf_norm(tmp), 1e-300});
        out.dual = dual_abs / scale;
        // Energy of Q = P + x up to the constant P^T H P: 2 g^T x + x^T H x.
        double e = 0.0;
        for (std::size_t i = 0; i < n * dim; ++i) e += s.x[i] * (hx[i] + g[i]);
        e += st.energy_offset;
        const double change = std::abs(e - last_energy) / std::max(std::abs(e), 1e-300);
        last_energy = e;
        out.energy = e;
        if (out.primal <= st.eps_primal * st.radius && (out.dual <= st.eps_dual || change <= st.eps_energy)) {
            out.converged = true;
            break;
        }
        // Residual balancing (Boyd et al. 2011, sec. 3.4.1), on relative residuals.
        const double rp = out.primal / st.radius, rd = out.dual;
        double factor_rho = 1.0;
        if (rp > 10.0 * rd) factor_rho = 4.0;
        else if (rd > 10.0 * rp) factor_rho = 0.25;
        if (factor_rho != 1.0 && it + st.check_every <= st.max_iterations) {
            s.rho *= factor_rho;
            for (double& v : s.u) v /= factor_rho;
            kk.reset();
            kk.emplace(factor(h, a, fixed, s.rho));
        }
    }
    return out;
}

}  // namespace tpsmooth::smooth::detail
