#pragma once
// The band invariant every smoothing property checks: certified deviation
// <= R, proven again from scratch, and never below an independent dense
// sampling (sampled <= certified <= R).

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace tpsmooth::test {

// Largest |Q(t) - P(t)| at 4001 parameter-uniform samples: evaluation only,
// no library bound involved, so it is a lower bound of the true maximum.
inline double dense_deviation(const BSpline& q, const BSpline& p) {
    double worst = 0.0;
    const int n = 4000;
    for (int j = 0; j <= n; ++j) {
        const double t = p.t_min() + (p.t_max() - p.t_min()) * j / n;
        worst = std::max(worst, (q.eval(t) - p.eval(t)).norm());
    }
    return worst;
}

// Smooths `input` within R (default options otherwise) and checks the band;
// the result goes to `out` when given.
inline void expect_in_band(const BSpline& input, smooth::Method method, double R,
                           std::optional<smooth::SmoothResult>* out = nullptr) {
    smooth::SmoothOptions o;
    o.tolerance = R;
    const smooth::SmoothResult r = smooth::smooth_path(input, method, o);
    if (out) *out = r;
    SCOPED_TRACE(::testing::Message() << "degree " << input.degree() << " n " << input.size() << " R " << R
                                      << " note " << r.note);
    ASSERT_EQ(r.path.t_min(), input.t_min());
    ASSERT_EQ(r.path.t_max(), input.t_max());
    ASSERT_LE(r.deviation_certified, R);
    // Re-proven from scratch on the common basis of result and input.
    ASSERT_LE(deviation_bound(r.path, input).certified, R * (1.0 + 1e-9));
    // 1e-12 mm: the rounding of two evaluations of curves of size ~10 mm.
    ASSERT_LE(dense_deviation(r.path, input), r.deviation_certified * (1.0 + 1e-9) + 1e-12);
    ASSERT_LE(r.deviation_sampled, r.deviation_certified * (1.0 + 1e-9) + 1e-12);
}

}  // namespace tpsmooth::test
