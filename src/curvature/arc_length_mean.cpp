#include "tpsmooth/curvature/arc_length_mean.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "detail/gauss_legendre.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {
namespace {

// A near-cusp whose speed dips to 1e-15 of its neighbourhood's needs ~50
// halvings around the dip; smooth pieces stop after one or two.
constexpr int max_depth = 60;
// Points per piece at which a planar segment's inflections are looked for:
// z of r' x r'' has degree 2n - 4 <= 10, so at most 10 sign changes.
constexpr int inflection_samples = 32;

struct Integrals {
    double turning = 0.0;
    double length = 0.0;
    Integrals operator+(const Integrals& o) const { return {turning + o.turning, length + o.length}; }
    Integrals operator*(double w) const { return {turning * w, length * w}; }
};

// First and second hodograph of one Bezier segment (derivatives with respect
// to its local parameter u), evaluated by de Casteljau: kept apart from
// curvature.cpp's power form so the two averages share no arithmetic.
class Segment {
public:
    // `planar`: the segment lies in a plane z = const, so r' x r'' is along z.
    Segment(const Bezier& b, bool planar) : n_(static_cast<std::size_t>(b.degree())), span_(b.t1 - b.t0), planar_(planar) {
        for (std::size_t i = 0; i < n_; ++i) d1_[i] = static_cast<double>(n_) * (b.points[i + 1] - b.points[i]);
        for (std::size_t i = 0; i + 1 < n_; ++i) d2_[i] = static_cast<double>(n_ - 1) * (d1_[i + 1] - d1_[i]);
    }

    // Integrals over [a, b] in local u. In a plane |kappa| has a kink at
    // each inflection (z of r' x r'' changes sign), where the halving test
    // can stop too early by coincidence (seen: 5e-8 relative on a random
    // cubic); so the piece is first split at every sign change found among
    // inflection_samples points (a pair of roots closer than the sampling
    // hides a kink of a tiny stretch only, which the halving then handles).
    Integrals integrate(double a, double b) const {
        if (!planar_ || n_ < 3) return adaptive(a, b, gauss(a, b), 0);
        Integrals sum;
        double lo = a;
        double prev = signed_cross(a);
        for (int i = 1; i <= inflection_samples; ++i) {
            const double u = a + (b - a) * i / inflection_samples;
            const double here = signed_cross(u);
            if ((prev < 0.0 && here > 0.0) || (prev > 0.0 && here < 0.0)) {
                const double root = bisect(u - (b - a) / inflection_samples, u, prev);
                sum = sum + adaptive(lo, root, gauss(lo, root), 0);
                lo = root;
            }
            prev = here;
        }
        return sum + adaptive(lo, b, gauss(lo, b), 0);
    }

private:
    using Points = std::array<Vec3, max_degree>;

    static Vec3 casteljau(Points p, std::size_t count, double u) {
        for (std::size_t r = count; r-- > 1;)
            for (std::size_t i = 0; i < r; ++i) p[i] = (1.0 - u) * p[i] + u * p[i + 1];
        return p[0];
    }

    double signed_cross(double u) const {
        const Vec3 v = casteljau(d1_, n_, u);
        const Vec3 w = casteljau(d2_, n_ - 1, u);
        return v.x() * w.y() - v.y() * w.x();
    }

    // The sign change of signed_cross in [lo, hi], where its sign at lo is
    // that of `at_lo`, to the last bit.
    double bisect(double lo, double hi, double at_lo) const {
        for (int it = 0; it < 80; ++it) {
            const double m = 0.5 * (lo + hi);
            if (m <= lo || m >= hi) break;
            if ((signed_cross(m) < 0.0) == (at_lo < 0.0))
                lo = m;
            else
                hi = m;
        }
        return 0.5 * (lo + hi);
    }

    // kappa ds/du and ds/du at local u.
    Integrals at(double u) const {
        const Vec3 v = casteljau(d1_, n_, u);
        const double speed = v.norm();
        // The same cut as curvature(): below tiny_speed (per spline parameter
        // unit) the tangent is undefined; kappa |r'| stays bounded there.
        if (n_ < 2 || speed / span_ < tol::tiny_speed) return {0.0, speed};
        return {v.cross(casteljau(d2_, n_ - 1, u)).norm() / (speed * speed), speed};
    }

    Integrals gauss(double a, double b) const {
        return detail::gauss_legendre<Integrals>([this](double u) { return at(u); }, a, b);
    }

    Integrals adaptive(double a, double b, const Integrals& whole, int depth) const {
        const double m = 0.5 * (a + b);
        const Integrals left = gauss(a, m);
        const Integrals right = gauss(m, b);
        const Integrals both = left + right;
        const bool settled =
            std::abs(both.turning - whole.turning) <= tol::turning_rel * both.turning + tol::turning_abs * (b - a) &&
            std::abs(both.length - whole.length) <= tol::arc_length_rel * both.length;
        if (settled || depth >= max_depth || m <= a || m >= b) return both;
        return adaptive(a, m, left, depth + 1) + adaptive(m, b, right, depth + 1);
    }

    std::size_t n_;  // degree
    Points d1_{};    // n (P_{i+1} - P_i), i < n
    Points d2_{};    // n (n-1) (P_{i+2} - 2 P_{i+1} + P_i), i < n - 1
    double span_;    // parameter length of the segment in its spline
    bool planar_;
};

}  // namespace

ArcLengthCurvature arc_length_curvature(const BSpline& s, int pieces) {
    if (pieces < 1)
        throw InvalidArgument(fmt::format("arc-length curvature pieces per span {}, expected at least 1", pieces));
    Integrals total;
    const double n = static_cast<double>(pieces);
    const bool planar = s.is_planar();
    for (const Bezier& b : s.to_bezier()) {
        const Segment seg(b, planar);
        for (int k = 0; k < pieces; ++k) total = total + seg.integrate(k / n, (k + 1) / n);
    }
    return {total.turning, total.length, total.length > 0.0 ? total.turning / total.length : 0.0};
}

}  // namespace tpsmooth
