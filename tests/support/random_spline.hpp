#pragma once
// Seeded random clamped splines for property tests.

#include <random>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"

namespace tpsmooth::test {

// Spans of length 0.2..1 starting anywhere in [-2, 2], some interior knots
// repeated up to the degree when `repeats`, points in [-10, 10]^dim.
inline BSpline random_spline(std::mt19937& rng, int degree, int dim, bool repeats = true) {
    std::uniform_int_distribution<int> extra(0, 8);
    std::uniform_real_distribution<double> len(0.2, 1.0), coord(-10.0, 10.0), coin(0.0, 1.0);
    const int n = degree + 1 + extra(rng);
    std::vector<double> interior;
    double t = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    const double t0 = t;
    int run = 0;
    while (static_cast<int>(interior.size()) < n - degree - 1) {
        if (repeats && !interior.empty() && run < degree && coin(rng) < 0.2) {
            interior.push_back(interior.back());
            ++run;
        } else {
            t += len(rng);
            interior.push_back(t);
            run = 1;
        }
    }
    const double t1 = t + len(rng);
    std::vector<Vec3> pts(static_cast<std::size_t>(n));
    for (auto& p : pts) p = Vec3(coord(rng), coord(rng), dim == 3 ? coord(rng) : 0.0);
    return BSpline(degree, clamped_knots(degree, t0, t1, interior), pts, dim);
}

}  // namespace tpsmooth::test
