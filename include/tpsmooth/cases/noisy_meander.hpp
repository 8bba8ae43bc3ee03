#pragma once
// The synthetic path of the optimizer's scale benchmark (bench/optimal_bench.cpp)
// and of the tests that compare its solvers: a planar cubic whose control
// points follow a gentle 1 mm-step meander (y = 5 sin(x / 50), curvature
// radius ~100 mm) with uniform noise of +-0.05 mm each, on uniform knots.
// At R = 0.05 mm the band binds almost everywhere, which is what makes it hard.

#include <cstddef>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth::cases {

// n >= 4 control points; the same seed gives the same bits.
BSpline noisy_meander(std::size_t n, unsigned seed = 42);

}  // namespace tpsmooth::cases
