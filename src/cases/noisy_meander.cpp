#include "tpsmooth/cases/noisy_meander.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "tpsmooth/bspline/knots.hpp"

namespace tpsmooth::cases {

BSpline noisy_meander(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    std::vector<Vec3> pts(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i);
        pts[i] = Vec3(x, 5.0 * std::sin(x / 50.0) + noise(rng), 0.0);
    }
    std::vector<double> interior;
    for (std::size_t i = 1; i + 3 < n; ++i) interior.push_back(static_cast<double>(i));
    return BSpline(3, clamped_knots(3, 0.0, static_cast<double>(n - 3), interior), pts);
}

}  // namespace tpsmooth::cases
