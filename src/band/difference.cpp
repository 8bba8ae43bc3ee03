#include "tpsmooth/band/difference.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include <fmt/core.h>

#include "detail/large_buffer.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth {
namespace {

// A Bezier piece in fixed storage: the bound walks up to 2^max_depth pieces
// per segment and must not allocate for each.
struct Piece {
    std::array<Vec3, max_degree + 1> p;
    int depth = 0;
};

double hull_norm(const Piece& c, std::size_t n) {
    double m = 0.0;
    for (std::size_t i = 0; i <= n; ++i) m = std::max(m, c.p[i].norm());
    return m;
}

// de Casteljau halves; returns the midpoint (the shared end of both halves).
Vec3 halve(const Piece& c, std::size_t n, Piece& left, Piece& right) {
    std::array<Vec3, max_degree + 1> d = c.p;
    left.p[0] = d[0];
    right.p[n] = d[n];
    for (std::size_t r = 1; r <= n; ++r) {
        for (std::size_t i = 0; i + r <= n; ++i) d[i] = 0.5 * (d[i] + d[i + 1]);
        left.p[r] = d[0];
        right.p[n - r] = d[n - r];
    }
    left.depth = right.depth = c.depth + 1;
    return d[0];
}

// The blossom (polar form) of span k at (a^{p-i}, b^i): de Boor with a
// different argument per level. f(t^p) is the point at t, and f(a^{p-i}, b^i)
// the i-th Bezier point over [a, b] = [knots[k], knots[k+1]]. Streaming
// the spans this way keeps max_norm_bound free of one allocation per segment
// (to_bezier's vectors cost more than the bound itself at 10^6 spans).
// The knot differences of span k are shared by every polar value: their
// reciprocals are taken once per span (divisions dominated the sweep).
class SpanBlossom {
public:
    SpanBlossom(const BSpline& s, std::size_t k) : s_(s), k_(k), p_(static_cast<std::size_t>(s.degree())) {
        const auto& u = s.knots();
        for (std::size_t r = 1; r <= p_; ++r)
            for (std::size_t j = r; j <= p_; ++j) {
                lo_[r][j] = u[j + k - p_];
                inv_[r][j] = 1.0 / (u[j + 1 + k - r] - u[j + k - p_]);
            }
    }

    Vec3 polar(std::size_t i, double a, double b) const {
        const auto& pts = s_.control_points();
        std::array<Vec3, max_degree + 1> d;
        for (std::size_t j = 0; j <= p_; ++j) d[j] = pts[k_ - p_ + j];
        for (std::size_t r = 1; r <= p_; ++r) {
            const double x = r <= p_ - i ? a : b;  // polar arguments a^{p-i} b^i
            for (std::size_t j = p_; j >= r; --j) {
                const double alpha = (x - lo_[r][j]) * inv_[r][j];
                d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
            }
        }
        return d[p_];
    }

    void piece(Piece& out) const {
        const double a = s_.knots()[k_];
        const double b = s_.knots()[k_ + 1];
        for (std::size_t i = 0; i <= p_; ++i) out.p[i] = polar(i, a, b);
        out.depth = 0;
    }

private:
    const BSpline& s_;
    std::size_t k_;
    std::size_t p_;
    std::array<std::array<double, max_degree + 1>, max_degree + 1> lo_{};
    std::array<std::array<double, max_degree + 1>, max_degree + 1> inv_{};
};

// The extra knots that take `own` to `target`, where both are sorted and
// target holds every value of own at least as often (the union).
std::vector<double> missing_knots(const std::vector<double>& own, const std::vector<double>& target) {
    std::vector<double> extra;
    std::size_t i = 0;
    for (const double v : target) {
        if (i < own.size() && own[i] == v)
            ++i;
        else
            extra.push_back(v);
    }
    return extra;
}

// Union of two sorted knot vectors: each value with the larger of its two
// multiplicities (a plain merge would add them, which breaks the degree limit).
std::vector<double> knot_union(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> out;
    out.reserve(std::max(a.size(), b.size()));
    std::size_t i = 0;
    std::size_t j = 0;
    while (i < a.size() || j < b.size()) {
        double v;
        if (j >= b.size() || (i < a.size() && a[i] <= b[j]))
            v = a[i];
        else
            v = b[j];
        std::size_t ca = 0;
        std::size_t cb = 0;
        while (i < a.size() && a[i] == v) ++i, ++ca;
        while (j < b.size() && b[j] == v) ++j, ++cb;
        out.insert(out.end(), std::max(ca, cb), v);
    }
    return out;
}

}  // namespace

BSpline difference(const BSpline& q, const BSpline& p) {
    if (q.degree() != p.degree())
        throw InvalidSpline(fmt::format("difference of splines of degree {} and {}, expected equal degrees "
                                        "(use common_basis)",
                                        q.degree(), p.degree()));
    if (q.knots().size() != p.knots().size())
        throw InvalidSpline(fmt::format("difference of splines with {} and {} knots, expected the same knot "
                                        "vector (use common_basis)",
                                        q.knots().size(), p.knots().size()));
    for (std::size_t i = 0; i < q.knots().size(); ++i)
        if (q.knots()[i] != p.knots()[i])
            throw InvalidSpline(fmt::format("knot {} is {} in one spline and {} in the other, expected the "
                                            "same knot vector (use common_basis)",
                                            i, q.knots()[i], p.knots()[i]));
    // eq. 2.5: on a shared basis, D(t) = sum N_i(t) (Q_i - P_i).
    std::vector<Vec3> d;
    detail::reserve_large(d, q.size(), true);
    for (std::size_t i = 0; i < q.size(); ++i) d.push_back(q.control_points()[i] - p.control_points()[i]);
    return BSpline(q.degree(), detail::copy_large(q.knots()), std::move(d), std::max(q.dimension(), p.dimension()));
}

std::pair<BSpline, BSpline> common_basis(const BSpline& a, const BSpline& b) {
    if (a.t_min() != b.t_min() || a.t_max() != b.t_max())
        throw InvalidSpline(fmt::format("parameter ranges [{}, {}] and [{}, {}], expected the same range",
                                        a.t_min(), a.t_max(), b.t_min(), b.t_max()));
    const int degree = std::max(a.degree(), b.degree());
    const int dim = std::max(a.dimension(), b.dimension());
    BSpline ea = a.elevate_degree(degree - a.degree()).with_dimension(dim);
    BSpline eb = b.elevate_degree(degree - b.degree()).with_dimension(dim);
    const std::vector<double> target = knot_union(ea.knots(), eb.knots());
    const std::vector<double> xa = missing_knots(ea.knots(), target);
    const std::vector<double> xb = missing_knots(eb.knots(), target);
    return {ea.refine(xa), eb.refine(xb)};
}

DeviationBound max_norm_bound(const BSpline& d, double slack, int max_depth) {
    const auto n = static_cast<std::size_t>(d.degree());
    const auto& knots = d.knots();
    DeviationBound out;
    // First pass: a lower bound of max |D| from every segment's ends and
    // midpoint. A piece whose hull bound is below (1 + slack) times it cannot
    // raise the result beyond (1 + slack) times a value |D| really reaches, so
    // it needs no subdivision: this keeps the work O(segments).
    for (std::size_t k = n; k + 1 + n < knots.size(); ++k) {
        if (!(knots[k + 1] > knots[k])) continue;
        const SpanBlossom f(d, k);
        const double m = 0.5 * (knots[k] + knots[k + 1]);
        out.sampled = std::max({out.sampled, f.polar(0, knots[k], knots[k]).norm(), f.polar(0, m, m).norm()});
    }
    out.sampled = std::max(out.sampled, d.back().norm());
    std::vector<Piece> stack;
    stack.reserve(static_cast<std::size_t>(2 * max_depth + 2));
    for (std::size_t k = n; k + 1 + n < knots.size(); ++k) {
        if (!(knots[k + 1] > knots[k])) continue;
        stack.emplace_back();
        SpanBlossom(d, k).piece(stack.back());
        while (!stack.empty()) {
            const Piece c = stack.back();
            stack.pop_back();
            const double bound = hull_norm(c, n);
            // The piece's ends are points of D (end interpolation): samples too.
            out.sampled = std::max({out.sampled, c.p[0].norm(), c.p[n].norm()});
            if (bound <= (1.0 + slack) * out.sampled || c.depth >= max_depth) {
                out.certified = std::max(out.certified, bound);
                continue;
            }
            Piece left, right;
            const Vec3 mid = halve(c, n, left, right);
            out.sampled = std::max(out.sampled, mid.norm());
            stack.push_back(right);
            stack.push_back(left);
        }
    }
    // Each leaf's hull bounds its piece and the leaves cover D: certified is a
    // proof; the samples are points of D, so sampled <= max |D| <= certified
    // (the max only guards against the last-bit rounding of the samples).
    out.certified = std::max(out.certified, out.sampled);
    return out;
}

DeviationBound deviation_bound(const BSpline& q, const BSpline& p, double slack, int max_depth) {
    const auto [cq, cp] = common_basis(q, p);
    return max_norm_bound(difference(cq, cp), slack, max_depth);
}

}  // namespace tpsmooth
