#include "tpsmooth/bspline/arc_length.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/core.h>

#include "detail/gauss_legendre.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {
namespace {

// Halvings allowed: a cusp (speed like |t - c|) gains two digits per level,
// so 50 levels reach double precision; smooth spans stop at one or two.
constexpr int max_depth = 50;

// The hodograph (first derivative, with respect to the spline parameter) of
// one Bezier segment, held in the power basis of the local parameter
// u = (t - t0) / (t1 - t0): Horner is several times cheaper than de Casteljau,
// and the speed is what every quadrature node costs. The conversion is
// well conditioned for degree <= 6 on [0, 1].
struct Hodograph {
    std::array<Vec3, max_degree> c{};  // r'(t) = sum c_k u^k
    int q = 0;
    double t0 = 0.0;
    double t1 = 1.0;

    explicit Hodograph(const Bezier& b) : q(b.degree() - 1), t0(b.t0), t1(b.t1) {
        const double scale = b.degree() / (t1 - t0);
        std::array<Vec3, max_degree> d{};
        for (int j = 0; j <= q; ++j) {
            const auto jj = static_cast<std::size_t>(j);
            d[jj] = scale * (b.points[jj + 1] - b.points[jj]);
        }
        // c_k = C(q, k) * (k-th forward difference of d at 0).
        double binom = 1.0;  // C(q, k)
        for (int k = 0; k <= q; ++k) {
            const auto kk = static_cast<std::size_t>(k);
            c[kk] = binom * d[0];
            for (int j = 0; j + k < q; ++j) {
                const auto jj = static_cast<std::size_t>(j);
                d[jj] = d[jj + 1] - d[jj];
            }
            binom = binom * (q - k) / (k + 1);
        }
    }

    double speed(double t) const {
        const double u = (t - t0) / (t1 - t0);
        Vec3 v = c[static_cast<std::size_t>(q)];
        for (int k = q - 1; k >= 0; --k) v = v * u + c[static_cast<std::size_t>(k)];
        return v.norm();
    }

    double gauss(double a, double b) const {
        return detail::gauss_legendre<double>([this](double t) { return speed(t); }, a, b);
    }

    // Compare the rule on [a, b] with the sum over its halves; recurse where
    // they disagree by more than tol::arc_length_rel.
    double adaptive(double a, double b, double whole, int depth) const {
        const double m = 0.5 * (a + b);
        const double left = gauss(a, m);
        const double right = gauss(m, b);
        const double both = left + right;
        if (depth >= max_depth || std::abs(both - whole) <= tol::arc_length_rel * std::abs(both) ||
            m <= a || m >= b)
            return both;
        return adaptive(a, m, left, depth + 1) + adaptive(m, b, right, depth + 1);
    }

    double length(double a, double b) const {
        if (!(b > a)) return 0.0;
        if (q == 0) return speed(a) * (b - a);  // degree 1: constant speed on the span
        return adaptive(a, b, gauss(a, b), 0);
    }
};

void check_range(const BSpline& s, double a, double b) {
    if (!(a <= b) || a < s.t_min() || b > s.t_max())
        throw InvalidArgument(fmt::format("arc length range [{}, {}], expected t_min {} <= a <= b <= t_max {}", a, b,
                                          s.t_min(), s.t_max()));
}

}  // namespace

double arc_length(const BSpline& s, double a, double b) {
    check_range(s, a, b);
    double total = 0.0;
    for (const Bezier& seg : s.to_bezier()) {
        const double lo = std::max(a, seg.t0);
        const double hi = std::min(b, seg.t1);
        if (hi > lo) total += Hodograph(seg).length(lo, hi);
    }
    return total;
}

double arc_length(const BSpline& s) { return arc_length(s, s.t_min(), s.t_max()); }

ArcLengthMap::ArcLengthMap(const BSpline& s) : segments_(s.to_bezier()) {
    breaks_.reserve(segments_.size() + 1);
    cumulative_.reserve(segments_.size() + 1);
    breaks_.push_back(segments_.front().t0);
    cumulative_.push_back(0.0);
    for (const Bezier& seg : segments_) {
        breaks_.push_back(seg.t1);
        cumulative_.push_back(cumulative_.back() + Hodograph(seg).length(seg.t0, seg.t1));
    }
}

std::size_t ArcLengthMap::segment_of(double t) const {
    // Last k with breaks_[k] <= t, at most the last segment.
    const auto it = std::upper_bound(breaks_.begin(), breaks_.end(), t);
    const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - breaks_.begin() - 1, 0));
    return std::min(k, segments_.size() - 1);
}

double ArcLengthMap::within(std::size_t k, double t) const { return Hodograph(segments_[k]).length(breaks_[k], t); }

double ArcLengthMap::s_at(double t) const {
    t = std::clamp(t, breaks_.front(), breaks_.back());
    if (t == breaks_.back()) return cumulative_.back();
    const std::size_t k = segment_of(t);
    return cumulative_[k] + within(k, t);
}

double ArcLengthMap::t_at(double s) const {
    if (!(s > 0.0)) return breaks_.front();
    if (s >= length()) return breaks_.back();
    // Segment k with cumulative_[k] <= s < cumulative_[k+1].
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
    const auto k = std::min(static_cast<std::size_t>(it - cumulative_.begin() - 1), segments_.size() - 1);
    const Hodograph h(segments_[k]);
    const double target = s - cumulative_[k];
    const double seg_len = cumulative_[k + 1] - cumulative_[k];
    double lo = breaks_[k];
    double hi = breaks_[k + 1];
    // Rounding of s itself bounds how close we can get for long paths.
    const double stop = std::max(tol::arc_length_inverse, 4.0 * std::numeric_limits<double>::epsilon() * s);
    double t = lo + (hi - lo) * (seg_len > 0.0 ? target / seg_len : 0.5);
    for (int iter = 0; iter < 100; ++iter) {
        const double f = h.length(breaks_[k], t) - target;
        if (std::abs(f) <= stop) return t;
        if (f > 0.0)
            hi = t;
        else
            lo = t;
        const double v = h.speed(t);
        double next = v > tol::tiny_speed ? t - f / v : lo - 1.0;  // Newton on s(t) - s, s'(t) = |r'(t)|
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);      // safeguard: bisect the bracket
        if (next == t) return t;
        t = next;
    }
    return t;
}

}  // namespace tpsmooth
