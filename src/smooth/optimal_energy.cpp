// The bending energy of a B-spline as an exact banded quadratic form in its
// control points, and the banded LDL^T that solves with it.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "bspline/basis.hpp"
#include "smooth/optimal_parts.hpp"

namespace tpsmooth::smooth::detail {
namespace {

constexpr std::size_t max_p1 = static_cast<std::size_t>(max_degree) + 1;

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_q; q <= 8).
struct Gauss {
    std::array<double, 8> x{};
    std::array<double, 8> w{};
    int q = 0;
};

// P_q(x) and P_{q-1}(x) by the three-term recurrence.
std::pair<double, double> legendre(int q, double x) {
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= q; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    return {p1, p0};
}

Gauss gauss_legendre(int q) {
    Gauss g;
    g.q = q;
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < q; ++i) {
        double x = std::cos(pi * (i + 0.75) / (q + 0.5));
        for (int it = 0; it < 100; ++it) {
            const auto [p1, p0] = legendre(q, x);
            const double dp = q * (x * p1 - p0) / (x * x - 1.0);
            const double dx = p1 / dp;
            x -= dx;
            if (std::abs(dx) < 1e-16) break;
        }
        // Final derivative at the converged node for the weight.
        const auto [p1, p0] = legendre(q, x);
        const double dp = q * (x * p1 - p0) / (x * x - 1.0);
        g.x[static_cast<std::size_t>(i)] = x;
        g.w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    return g;
}

// Computed once per order (Newton on P_q per node is not free, and every
// span asks for the same nodes).
const Gauss& gauss_nodes(int q) {
    static const std::array<Gauss, 9> table = [] {
        std::array<Gauss, 9> t{};
        for (int i = 1; i <= 8; ++i) t[static_cast<std::size_t>(i)] = gauss_legendre(i);
        return t;
    }();
    return table[static_cast<std::size_t>(q)];
}

}  // namespace

std::vector<std::size_t> nonempty_spans(const BSpline& s) {
    const auto& u = s.knots();
    const auto p = static_cast<std::size_t>(s.degree());
    std::vector<std::size_t> out;
    tpsmooth::detail::reserve_large(out, s.size(), true);
    for (std::size_t k = p; k < s.size(); ++k)
        if (u[k + 1] > u[k]) out.push_back(k);
    return out;
}

void span_energy(const BSpline& s, std::size_t k, double* h) {
    const auto p = static_cast<std::size_t>(s.degree());
    const std::size_t r = std::min<std::size_t>(2, p);
    const auto& u = s.knots();
    const double a = u[k], b = u[k + 1];
    // Q^(r) has degree p - r on the span; its square 2(p - r): exact with
    // p - r + 1 Gauss nodes.
    const Gauss& g = gauss_nodes(static_cast<int>(p - r + 1));
    std::fill_n(h, (p + 1) * (p + 1), 0.0);
    for (int q = 0; q < g.q; ++q) {
        const auto uq = static_cast<std::size_t>(q);
        const double t = 0.5 * (a + b) + 0.5 * (b - a) * g.x[uq];
        const double w = 0.5 * (b - a) * g.w[uq];
        const auto d = basis_derivatives(u, k, p, t, r);
        for (std::size_t i = 0; i <= p; ++i)
            for (std::size_t j = 0; j <= p; ++j) h[i * (p + 1) + j] += w * d[i] * d[j];
    }
}

std::vector<double> span_energy(const BSpline& s, std::size_t k) {
    const auto p = static_cast<std::size_t>(s.degree());
    std::vector<double> h((p + 1) * (p + 1));
    span_energy(s, k, h.data());
    return h;
}

double bending_energy(const BSpline& s) { return bending_energy(s, {}); }

double bending_energy(const BSpline& s, const std::vector<double>& span_weights) {
    const auto p = static_cast<std::size_t>(s.degree());
    const auto& pts = s.control_points();
    double e = 0.0;
    std::array<double, max_p1 * max_p1> h{};
    // The form annihilates constants (each row of h sums to 0), so the
    // span's points are taken relative to its first one: the same value in
    // exact arithmetic, without the cancellation of |P|^2-sized terms far
    // from the origin (a 10^5 mm path lost 1.8 % of its energy to it).
    std::array<Vec3, max_p1> local;
    const auto spans = nonempty_spans(s);
    for (std::size_t q = 0; q < spans.size(); ++q) {
        const std::size_t k = spans[q];
        const double w = span_weights.empty() ? 1.0 : span_weights[q];
        span_energy(s, k, h.data());
        for (std::size_t i = 0; i <= p; ++i) local[i] = pts[k - p + i] - pts[k - p];
        for (std::size_t i = 0; i <= p; ++i)
            for (std::size_t j = 0; j <= p; ++j) e += w * h[i * (p + 1) + j] * local[i].dot(local[j]);
    }
    return e;
}

void bezier_extraction(const BSpline& s, std::size_t k, double* out) {
    const auto p = static_cast<std::size_t>(s.degree());
    const auto& u = s.knots();
    const double a = u[k], b = u[k + 1];
    // De Boor on coefficient vectors: the blossom f(a^{p-i} b^i) as weights.
    for (std::size_t i = 0; i <= p; ++i) {
        std::array<std::array<double, max_p1>, max_p1> d{};
        for (std::size_t j = 0; j <= p; ++j) d[j][j] = 1.0;
        for (std::size_t r = 1; r <= p; ++r) {
            const double x = r <= p - i ? a : b;
            for (std::size_t j = p; j >= r; --j) {
                const double lo = u[j + k - p];
                const double alpha = (x - lo) / (u[j + 1 + k - r] - lo);
                for (std::size_t c = 0; c <= p; ++c) d[j][c] = (1.0 - alpha) * d[j - 1][c] + alpha * d[j][c];
            }
        }
        for (std::size_t c = 0; c <= p; ++c) out[i * (p + 1) + c] = d[p][c];
    }
}

std::vector<double> bezier_extraction(const BSpline& s, std::size_t k) {
    const auto p = static_cast<std::size_t>(s.degree());
    std::vector<double> out((p + 1) * (p + 1));
    bezier_extraction(s, k, out.data());
    return out;
}

std::vector<double> subdivision_table(int degree, int pieces) {
    const auto p = static_cast<std::size_t>(degree);
    const auto m = static_cast<std::size_t>(pieces);
    std::vector<double> out(m * (p + 1) * (p + 1), 0.0);
    for (std::size_t j = 0; j < m; ++j) {
        const double a = static_cast<double>(j) / static_cast<double>(m);
        const double b = static_cast<double>(j + 1) / static_cast<double>(m);
        for (std::size_t i = 0; i <= p; ++i) {
            // Bezier blossom f(a^{p-i} b^i) by de Casteljau with varying arguments.
            std::array<std::array<double, max_p1>, max_p1> d{};
            for (std::size_t l = 0; l <= p; ++l) d[l][l] = 1.0;
            for (std::size_t r = 1; r <= p; ++r) {
                const double x = r <= p - i ? a : b;
                for (std::size_t l = 0; l + r <= p; ++l)
                    for (std::size_t c = 0; c <= p; ++c) d[l][c] = (1.0 - x) * d[l][c] + x * d[l + 1][c];
            }
            for (std::size_t c = 0; c <= p; ++c) out[(j * (p + 1) + i) * (p + 1) + c] = d[0][c];
        }
    }
    return out;
}

}  // namespace tpsmooth::smooth::detail
