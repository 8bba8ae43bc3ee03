#pragma once
// Independent distance checks for tests: brute force plus refinement, no
// library geometry beyond evaluation.

#include <algorithm>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth::test {

// Smallest distance from q to the curve: 2000 parameter-uniform samples, then
// golden-section refinement around the best one.
inline double distance_to(const BSpline& s, const Vec3& q) {
    const int n = 2000;
    double best = 1e300;
    double best_t = s.t_min();
    for (int k = 0; k <= n; ++k) {
        const double t = s.t_min() + (s.t_max() - s.t_min()) * k / n;
        const double d = (s.eval(t) - q).norm();
        if (d < best) {
            best = d;
            best_t = t;
        }
    }
    const double h = (s.t_max() - s.t_min()) / n;
    double a = std::max(s.t_min(), best_t - h);
    double b = std::min(s.t_max(), best_t + h);
    for (int it = 0; it < 100; ++it) {
        const double m1 = a + (b - a) * 0.382;
        const double m2 = a + (b - a) * 0.618;
        if ((s.eval(m1) - q).norm() < (s.eval(m2) - q).norm())
            b = m2;
        else
            a = m1;
    }
    return std::min(best, (s.eval(0.5 * (a + b)) - q).norm());
}

// Distance from p to the segment a-b (a point when they coincide).
inline double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 d = b - a;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (a + u * d)).norm();
}

// Distance from p to the polyline through `poly`.
inline double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& poly) {
    double best = (p - poly.front()).norm();
    for (std::size_t k = 1; k < poly.size(); ++k) best = std::min(best, distance_to_segment(p, poly[k - 1], poly[k]));
    return best;
}

// The largest distance from points of the polyline `from` (its vertices and
// `per_segment` points on each segment) to the polyline `to`.
inline double polyline_one_way(const std::vector<Vec3>& from, const std::vector<Vec3>& to, int per_segment = 50) {
    double worst = 0.0;
    for (std::size_t k = 1; k < from.size(); ++k)
        for (int i = 0; i <= per_segment; ++i)
            worst = std::max(worst, distance_to_polyline(from[k - 1] + (from[k] - from[k - 1]) * (double(i) / per_segment), to));
    return worst;
}

}  // namespace tpsmooth::test
