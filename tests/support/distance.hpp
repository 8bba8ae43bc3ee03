#pragma once
// Independent distance checks for tests: brute force plus refinement, no
// library geometry beyond evaluation.

#include <algorithm>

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

}  // namespace tpsmooth::test
