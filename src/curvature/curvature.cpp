#include "tpsmooth/curvature/curvature.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {
namespace {

using Local = std::array<Vec3, max_degree + 1>;

// Blossom f(x_1, ..., x_p) of span k: de Boor with a different argument at
// each level (the polar form). The Bezier points of the span restricted to
// [c, d] are f(c^{p-i}, d^i), which is how one segment is extracted without
// decomposing the whole spline (O(p^2) instead of O(n)).
Vec3 blossom(const BSpline& s, std::size_t k, const std::array<double, max_degree>& x) {
    const auto p = static_cast<std::size_t>(s.degree());
    const auto& u = s.knots();
    const auto& pts = s.control_points();
    Local d;
    for (std::size_t j = 0; j <= p; ++j) d[j] = pts[k - p + j];
    for (std::size_t r = 1; r <= p; ++r) {
        for (std::size_t j = p; j >= r; --j) {
            const double lo = u[j + k - p];
            const double hi = u[j + 1 + k - r];
            const double alpha = (x[r - 1] - lo) / (hi - lo);
            d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
        }
    }
    return d[p];
}

// The Bezier control points of span k over its whole knot interval.
Local span_bezier(const BSpline& s, std::size_t k) {
    const auto p = static_cast<std::size_t>(s.degree());
    const double a = s.knots()[k];
    const double b = s.knots()[k + 1];
    Local out;
    std::array<double, max_degree> x{};
    for (std::size_t i = 0; i <= p; ++i) {
        for (std::size_t j = 0; j < p; ++j) x[j] = j < p - i ? a : b;
        out[i] = blossom(s, k, x);
    }
    return out;
}

// kappa = |B' x B''| / |B'|^3 of a Bezier segment at local u (curvature does
// not depend on the parameterization, so the local parameter serves).
// de Casteljau is run down to its last three points e0, e1, e2, from which
// B' = n((1-u)(e1-e0) + u(e2-e1)) and B'' = n(n-1)(e2 - 2e1 + e0).
// `length` is the parameter length of the segment in its spline: the speed
// test uses |dr/dt| = |B'| / length, like curvature().
double bezier_curvature(const Local& pts, int degree, double length, double u) {
    if (degree < 2) return 0.0;
    const auto n = static_cast<std::size_t>(degree);
    Local d = pts;
    for (std::size_t r = 1; r + 2 <= n; ++r)
        for (std::size_t i = 0; i + r <= n; ++i) d[i] = (1.0 - u) * d[i] + u * d[i + 1];
    const double nn = static_cast<double>(degree);
    const Vec3 d1 = nn * ((1.0 - u) * (d[1] - d[0]) + u * (d[2] - d[1]));
    const Vec3 d2 = nn * (nn - 1.0) * (d[2] - 2.0 * d[1] + d[0]);
    const double speed = d1.norm();
    if (speed / length < tol::tiny_speed) return 0.0;
    return d1.cross(d2).norm() / (speed * speed * speed);
}

// One span's r'(u) and r''(u) in power form (u local in [0, 1]), for the
// statistics sweep: Horner costs a few multiply-adds per sample where de
// Casteljau costs O(n^2) (on [0, 1] and n <= 7 the power form loses at most
// a few hundred ulps, far below what the statistics need).
struct SpanCurve {
    std::array<Vec3, max_degree> d1{};      // coefficients of B'(u), u^0 first
    std::array<Vec3, max_degree - 1> d2{};  // coefficients of B''(u)
    int degree = 0;
    double length = 1.0;

    SpanCurve(const Local& pts, int n, double len) : degree(n), length(len) {
        // c_j = C(n, j) Delta^j P_0 are the power coefficients of B(u).
        Local diff = pts;
        std::array<Vec3, max_degree + 1> c;
        double binom = 1.0;
        const auto nn = static_cast<std::size_t>(n);
        for (std::size_t j = 0; j <= nn; ++j) {
            c[j] = binom * diff[0];
            for (std::size_t i = 0; i + j < nn; ++i) diff[i] = diff[i + 1] - diff[i];
            binom = binom * static_cast<double>(nn - j) / static_cast<double>(j + 1);
        }
        for (std::size_t j = 1; j <= nn; ++j) d1[j - 1] = static_cast<double>(j) * c[j];
        for (std::size_t j = 2; j <= nn; ++j) d2[j - 2] = static_cast<double>(j * (j - 1)) * c[j];
    }

    double kappa(double u) const {
        if (degree < 2) return 0.0;
        const auto n = static_cast<std::size_t>(degree);
        Vec3 v = d1[n - 1];
        for (std::size_t j = n - 1; j-- > 0;) v = v * u + d1[j];
        Vec3 w = d2[n - 2];
        for (std::size_t j = n - 2; j-- > 0;) w = w * u + d2[j];
        const double speed = v.norm();
        if (speed / length < tol::tiny_speed) return 0.0;
        return v.cross(w).norm() / (speed * speed * speed);
    }
};

void check_precision(int precision) {
    if (precision < 1)
        throw InvalidArgument(fmt::format("curvature precision {}, expected at least 1 sample per span", precision));
}

}  // namespace

double curvature(const BSpline& s, double t) {
    if (s.degree() < 2) return 0.0;  // straight pieces
    const auto d = s.derivatives(t, 2);
    const double speed = d[1].norm();
    if (speed < tol::tiny_speed) return 0.0;
    return d[1].cross(d[2]).norm() / (speed * speed * speed);
}

double curvature_control_polygon(const BSpline& s, double t) {
    const int n = s.degree();
    if (n < 2) return 0.0;
    t = std::clamp(t, s.t_min(), s.t_max());
    const std::size_t k = find_span(s.knots(), n, t);
    const Local seg = span_bezier(s, k);
    const double a0 = s.knots()[k];
    const double b0 = s.knots()[k + 1];
    Bezier bez;
    bez.points.assign(seg.begin(), seg.begin() + n + 1);
    bez.t0 = a0;
    bez.t1 = b0;
    const auto nn = static_cast<std::size_t>(n);
    Vec3 p0, p1, p2;
    double length = 0.0;  // parameter length of the part whose polygon is used
    // The shorter part's polygon shrinks with its length, so its points lose
    // relative precision (a split 1e-6 before the segment end leaves a ~ 1e-6
    // against coordinates ~ 10: 1e-9 relative). Curvature does not depend on
    // the direction, so the longer part is used: after t (as the paper says)
    // when t is in the first half, else the part before t read backwards --
    // which is also the only choice at t = t_max.
    const double u = (t - a0) / (b0 - a0);
    const auto halves = bez.split(u);
    if (u <= 0.5) {
        const Bezier& after = halves.second;
        p0 = after.points[0];
        p1 = after.points[1];
        p2 = after.points[2];
        length = b0 - t;
    } else {
        const Bezier& before = halves.first;
        p0 = before.points[nn];
        p1 = before.points[nn - 1];
        p2 = before.points[nn - 2];
        length = t - a0;
    }
    // eq. 3.3: kappa = ((n-1)/n) h / a^2; h = |(P1-P0) x (P2-P0)| / a is the
    // distance of P2 from the line P0P1, valid in 3-D as well.
    const double a = (p1 - p0).norm();
    // |r'(t)| = n a / length; below tiny_speed the tangent is undefined.
    if (static_cast<double>(n) * a / length < tol::tiny_speed) return 0.0;
    const double h = (p1 - p0).cross(p2 - p0).norm() / a;
    return (static_cast<double>(n - 1) / static_cast<double>(n)) * h / (a * a);
}

std::vector<double> precision_samples(const BSpline& s, int precision) {
    check_precision(precision);
    const std::vector<double> bp = s.breakpoints();
    std::vector<double> out;
    out.reserve((bp.size() - 1) * static_cast<std::size_t>(precision) + 1);
    const double pp = static_cast<double>(precision);
    for (std::size_t i = 0; i + 1 < bp.size(); ++i) {
        const double a = bp[i];
        const double b = bp[i + 1];
        out.push_back(a);  // each span's start exactly
        for (int j = 1; j < precision; ++j) out.push_back(a + static_cast<double>(j) * (b - a) / pp);
    }
    out.push_back(bp.back());
    return out;
}

namespace {

// curvature_stats, and without with_maximum its average alone (the same
// sums, bit for bit, at 5 of the 38 curvature evaluations per span).
CurvatureStats stats(const BSpline& s, int precision, bool with_maximum) {
    check_precision(precision);
    CurvatureStats st;
    st.t_at_maximum = s.t_min();
    if (s.degree() < 2) return st;
    const int p = s.degree();
    const auto pp = static_cast<std::size_t>(p);
    const auto& knots = s.knots();

    // One sweep over the non-empty spans; each span's Bezier points come from
    // the blossom, so the whole pass is O(spans) with no allocation per span.
    constexpr int dense = 32;   // samples per span for the maximum search
    constexpr int keep = 8;     // best samples refined by golden-section search
    struct Candidate {
        double kappa;
        std::size_t span;  // knot index k of the span
        int i;             // sample index 0..dense
    };
    std::array<Candidate, keep> best{};
    int best_count = 0;
    auto offer = [&](double kappa, std::size_t span, int i) {
        if (best_count < keep) {
            best[static_cast<std::size_t>(best_count++)] = {kappa, span, i};
            return;
        }
        auto worst = std::min_element(best.begin(), best.end(),
                                      [](const Candidate& x, const Candidate& y) { return x.kappa < y.kappa; });
        if (kappa > worst->kappa) *worst = {kappa, span, i};
    };

    double sum = 0.0;
    std::size_t count = 0;
    const double prec = static_cast<double>(precision);
    for (std::size_t k = pp; k + 1 + pp < knots.size(); ++k) {
        const double a = knots[k];
        const double b = knots[k + 1];
        if (!(b > a)) continue;
        const SpanCurve seg(span_bezier(s, k), p, b - a);
        for (int j = 0; j < precision; ++j) {
            sum += seg.kappa(static_cast<double>(j) / prec);
            ++count;
        }
        // Keep only the best sample of each span as a candidate: a single
        // sharp span must not crowd out the others.
        double span_best = -1.0;
        int span_i = 0;
        for (int i = 0; with_maximum && i <= dense; ++i) {
            const double kappa = seg.kappa(static_cast<double>(i) / dense);
            if (kappa > span_best) {
                span_best = kappa;
                span_i = i;
            }
        }
        if (with_maximum) offer(span_best, k, span_i);
        if (k + 2 + pp == knots.size()) {  // the last span: final end point once
            sum += seg.kappa(1.0);
            ++count;
        }
    }
    st.average = count > 0 ? sum / static_cast<double>(count) : 0.0;

    for (int c = 0; c < best_count; ++c) {
        const Candidate& cand = best[static_cast<std::size_t>(c)];
        const double a = knots[cand.span];
        const double b = knots[cand.span + 1];
        const Local seg = span_bezier(s, cand.span);
        const double len = b - a;
        auto f = [&](double u) { return bezier_curvature(seg, p, len, u); };
        if (cand.kappa > st.maximum) {
            st.maximum = cand.kappa;
            st.t_at_maximum = a + (static_cast<double>(cand.i) / dense) * len;
        }
        // Golden-section search for the maximum on the bracket around the sample.
        double lo = std::max(0.0, static_cast<double>(cand.i - 1) / dense);
        double hi = std::min(1.0, static_cast<double>(cand.i + 1) / dense);
        const double g = (std::sqrt(5.0) - 1.0) / 2.0;
        double x1 = hi - g * (hi - lo);
        double x2 = lo + g * (hi - lo);
        double f1 = f(x1);
        double f2 = f(x2);
        for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
            if (f1 < f2) {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = f(x2);
            } else {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = f(x1);
            }
        }
        for (const auto& [u, kappa] : {std::pair{x1, f1}, std::pair{x2, f2}}) {
            if (kappa > st.maximum) {
                st.maximum = kappa;
                st.t_at_maximum = a + u * len;
            }
        }
    }
    return st;
}

}  // namespace

CurvatureStats curvature_stats(const BSpline& s, int precision) { return stats(s, precision, true); }

double curvature_average(const BSpline& s, int precision) { return stats(s, precision, false).average; }

}  // namespace tpsmooth
