// The curvature stage of the optimizer: the paper's Table 1 reports the mean
// of kappa at samples, an L1 norm that integral |Q''|^2 (an L2 norm, which
// spreads curvature into straight stretches and adds inflections) does not
// target. Iteratively reweighted least squares on the normal part of Q''
// with the Gauss-Newton linearization of the curvature vector
// r = (I - T T^T) Q'' / |Q'|^2 (|r| = kappa) keeps every step a banded convex QP.
#include <algorithm>
#include <array>
#include <cmath>

#include "smooth/optimal_parts.hpp"

namespace tpsmooth::smooth::detail {
namespace {

struct Derivs {
    std::array<double, 3> d1{}, d2{};
};

Derivs at_sample(const CurvatureSamples& cs, std::size_t j, const std::vector<double>& q, std::size_t dim) {
    Derivs d;
    const double* w1 = &cs.d1[j * (cs.p + 1)];
    const double* w2 = &cs.d2[j * (cs.p + 1)];
    for (std::size_t a = 0; a <= cs.p; ++a)
        for (std::size_t c = 0; c < dim; ++c) {
            const double v = q[(cs.first[j] + a) * dim + c];
            d.d1[c] += w1[a] * v;
            d.d2[c] += w2[a] * v;
        }
    return d;
}

double kappa_of(const Derivs& d) {
    const auto& a = d.d1;
    const auto& b = d.d2;
    const double sp2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    if (!(sp2 > 1e-24)) return 0.0;
    const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
    return std::sqrt(cx * cx + cy * cy + cz * cz) / (sp2 * std::sqrt(sp2));
}

}  // namespace

CurvatureSamples curvature_samples(const BSpline& basis, int precision) {
    CurvatureSamples cs;
    cs.p = static_cast<std::size_t>(basis.degree());
    const std::size_t p = cs.p;
    const auto& u = basis.knots();
    const std::size_t per = 2 * static_cast<std::size_t>(precision);
    const auto spans = nonempty_spans(basis);
    const std::size_t count = spans.size() * per + 1;
    cs.first.reserve(count);
    cs.d1.reserve(count * (p + 1));
    cs.d2.reserve(count * (p + 1));
    cs.metric.reserve(count);
    auto add = [&](std::size_t k, double t, bool metric) {
        const auto [a, b] = basis_derivatives_12(u, k, p, t);
        cs.first.push_back(k - p);
        cs.d1.insert(cs.d1.end(), a.begin(), a.begin() + static_cast<long>(p + 1));
        cs.d2.insert(cs.d2.end(), b.begin(), b.begin() + static_cast<long>(p + 1));
        cs.metric.push_back(metric ? 1 : 0);
    };
    for (const std::size_t k : spans)
        for (std::size_t j = 0; j < per; ++j)
            add(k, u[k] + (u[k + 1] - u[k]) * static_cast<double>(j) / static_cast<double>(per), j % 2 == 0);
    if (!spans.empty()) add(spans.back(), u[spans.back() + 1], true);
    return cs;
}

std::vector<double> sample_curvature(const CurvatureSamples& cs, const std::vector<double>& q, std::size_t dim) {
    std::vector<double> k(cs.first.size());
    for (std::size_t j = 0; j < k.size(); ++j) k[j] = kappa_of(at_sample(cs, j, q, dim));
    return k;
}

double metric_mean(const CurvatureSamples& cs, const std::vector<double>& kappa) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t j = 0; j < kappa.size(); ++j)
        if (cs.metric[j]) sum += kappa[j], ++count;
    return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

namespace {

// The model with the degree P and the dimension D fixed at compile time (the
// loops unroll; the stage builds one model per round, ~10 % of its time
// with runtime bounds). The same floating operations in the same order as
// at_sample's and the loops' generic form, so the same bits.
template <std::size_t P, std::size_t D>
void model_impl(const CurvatureSamples& cs, const std::vector<double>& q, double floor, CurvatureModel& m) {
    constexpr std::size_t P1 = P + 1, LD = P1 * D;
    std::array<double, D * LD> gj{};  // G_j: D rows x LD columns
    for (std::size_t j = 0; j < cs.first.size(); ++j) {
        const double* w1 = &cs.d1[j * P1];
        const double* w2 = &cs.d2[j * P1];
        Derivs d;
        for (std::size_t a = 0; a < P1; ++a)
            for (std::size_t c = 0; c < D; ++c) {
                const double v = q[(cs.first[j] + a) * D + c];
                d.d1[c] += w1[a] * v;
                d.d2[c] += w2[a] * v;
            }
        double s2 = 0.0, dot = 0.0;
        for (std::size_t c = 0; c < 3; ++c) s2 += d.d1[c] * d.d1[c], dot += d.d1[c] * d.d2[c];
        if (!(s2 > 1e-24)) continue;
        const double s4 = s2 * s2, s6 = s4 * s2;
        // r = d2 / s^2 - d1 (d1.d2) / s^4 (|r| = kappa), and its derivatives.
        std::array<double, 3> r{};
        std::array<double, 9> a{}, b{};  // dr/dd1, dr/dd2
        for (std::size_t x = 0; x < D; ++x) {
            r[x] = d.d2[x] / s2 - d.d1[x] * dot / s4;
            for (std::size_t y = 0; y < D; ++y) {
                const double id = x == y ? 1.0 : 0.0;
                b[x * 3 + y] = id / s2 - d.d1[x] * d.d1[y] / s4;
                a[x * 3 + y] = -2.0 * d.d2[x] * d.d1[y] / s4 - (dot * id + d.d1[x] * d.d2[y]) / s4 +
                               4.0 * d.d1[x] * dot * d.d1[y] / s6;
            }
        }
        double k2 = 0.0;
        for (std::size_t x = 0; x < D; ++x) k2 += r[x] * r[x];
        const double c_j = 1.0 / std::max(std::sqrt(k2), floor);
        m.value += c_j * k2;
        for (std::size_t x = 0; x < D; ++x)
            for (std::size_t l = 0; l < P1; ++l)
                for (std::size_t y = 0; y < D; ++y)
                    gj[x * LD + l * D + y] = w1[l] * a[x * 3 + y] + w2[l] * b[x * 3 + y];
        const std::size_t base = cs.first[j] * D;
        double* hb = &m.h.at(base, 0);  // row base + u, diagonal k: hb[u * LD + k] (bandwidth LD - 1)
        for (std::size_t u = 0; u < LD; ++u) {
            double gr = 0.0;
            for (std::size_t x = 0; x < D; ++x) gr += gj[x * LD + u] * r[x];
            m.b[base + u] += c_j * gr;
            for (std::size_t v = 0; v <= u; ++v) {
                double gg = 0.0;
                for (std::size_t x = 0; x < D; ++x) gg += gj[x * LD + u] * gj[x * LD + v];
                hb[u * LD + (u - v)] += c_j * gg;
            }
        }
    }
}

template <std::size_t D>
void model_for_degree(std::size_t p, const CurvatureSamples& cs, const std::vector<double>& q, double floor,
                      CurvatureModel& m) {
    switch (p) {
        case 1: return model_impl<1, D>(cs, q, floor, m);
        case 2: return model_impl<2, D>(cs, q, floor, m);
        case 3: return model_impl<3, D>(cs, q, floor, m);
        case 4: return model_impl<4, D>(cs, q, floor, m);
        case 5: return model_impl<5, D>(cs, q, floor, m);
        case 6: return model_impl<6, D>(cs, q, floor, m);
        default: return model_impl<7, D>(cs, q, floor, m);
    }
}

}  // namespace

CurvatureModel curvature_model(const CurvatureSamples& cs, const std::vector<double>& q, std::size_t n,
                               std::size_t dim, double floor) {
    const std::size_t ld = (cs.p + 1) * dim;
    CurvatureModel m{BandMatrix(n * dim, ld - 1), std::vector<double>(n * dim, 0.0), 0.0};
    if (dim == 3)
        model_for_degree<3>(cs.p, cs, q, floor, m);
    else
        model_for_degree<2>(cs.p, cs, q, floor, m);
    return m;
}

CurvatureRound curvature_round(const CurvatureSamples& cs, const std::vector<double>& pv,
                               const std::vector<double>& xk, double mean, const BandMatrix& h_energy,
                               std::size_t dim, double floor_share, double proximal, double energy_share) {
    const std::size_t n = h_energy.n;
    std::vector<double> q(pv);
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += xk[i];
    CurvatureModel model = curvature_model(cs, q, n, dim, floor_share * std::max(mean, 1e-12));
    CurvatureRound r{std::move(model.h), std::move(model.b), model.value, model.value};
    BandMatrix& h = r.h;
    double trace = 0.0;
    for (std::size_t i = 0; i < h.n; ++i) trace += h.at(i, 0);
    const double mu = proximal * trace / static_cast<double>(h.n);
    for (std::size_t i = 0; i < h.n; ++i) h.at(i, 0) += mu;
    // In x = x_k + d: f = x^T h x / 2 + (b - h x_k)^T x, and
    // model = 2 f + value + x_k^T h x_k - 2 b^T x_k.
    std::vector<double> hx;
    h.multiply(xk, hx, 1);
    for (std::size_t i = 0; i < r.g.size(); ++i) {
        r.offset += xk[i] * hx[i] - 2.0 * r.g[i] * xk[i];
        r.g[i] -= hx[i];
    }
    if (energy_share > 0.0) {
        std::vector<double> eq, ep;
        h_energy.multiply(q, eq, dim);
        h_energy.multiply(pv, ep, dim);
        double eq_v = 0.0, ep_v = 0.0;
        for (std::size_t i = 0; i < q.size(); ++i) eq_v += q[i] * eq[i], ep_v += pv[i] * ep[i];
        const double eps = eq_v > 0.0 ? energy_share * r.model_value / eq_v : 0.0;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t b = 0; b <= h_energy.bw && b <= i; ++b)
                for (std::size_t c = 0; c < dim; ++c) h.at(i * dim + c, b * dim) += eps * h_energy.at(i, b);
        for (std::size_t i = 0; i < r.g.size(); ++i) r.g[i] += eps * ep[i];
        r.offset += eps * ep_v;
    }
    return r;
}

}  // namespace tpsmooth::smooth::detail
