// Properties of smooth_optimal on 1000 seeded random 2-D and 3-D splines
// certified deviation <= R, confirmed by an independent
// dense sampling; objective (energy, or mean curvature after the curvature
// stage) not above the input's; bitwise determinism.
#include <gtest/gtest.h>

#include <random>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/smooth/optimal.hpp"

namespace {

using namespace tpsmooth;

constexpr int cases = 1000;  // at least 1000

struct Case {
    BSpline spline;
    double tolerance;
    smooth::OptimalOptions options;
};

// A wiggly path: degree 2..5, 6..40 control points along x with random
// offsets, random knot gaps, 2-D or 3-D, random R and end conditions.
Case random_case(std::mt19937& rng) {
    std::uniform_int_distribution<int> deg(2, 5), count(6, 40), coin(0, 1), refine(0, 2);
    std::uniform_real_distribution<double> off(-1.0, 1.0), gap(0.2, 2.0), tol(0.005, 0.3);
    const int degree = deg(rng);
    const auto n = static_cast<std::size_t>(std::max(count(rng), degree + 1));
    const int dim = coin(rng) ? 3 : 2;
    const double amp = std::pow(10.0, off(rng));  // noise 0.1 .. 10 mm
    std::vector<Vec3> pts(n);
    for (std::size_t i = 0; i < n; ++i)
        pts[i] = Vec3(static_cast<double>(i), amp * off(rng), dim == 3 ? amp * off(rng) : 0.0);
    std::vector<double> interior;
    double t = 0.0;
    for (std::size_t i = 0; i + static_cast<std::size_t>(degree) + 1 < n; ++i) interior.push_back(t += gap(rng));
    Case c{BSpline(degree, clamped_knots(degree, 0.0, t + gap(rng), interior), pts, dim), tol(rng), {}};
    c.options.tolerance = c.tolerance;
    c.options.fix_tangents = coin(rng) == 1;
    c.options.fix_ends = rng() % 5 != 0;  // mostly the default, one in five free
    if (rng() % 10 == 0) c.options.refine = refine(rng);
    // The curvature stage (default 40 rounds) on one case in ten keeps the
    // suite fast; the energy stage runs on all of them.
    if (rng() % 10 != 0) c.options.curvature_rounds = 0;
    return c;
}

TEST(SmoothOptimalProperty, RandomSplinesStayInBandAndImprove) {
    std::mt19937 rng(20080517);
    int reverted = 0;
    for (int k = 0; k < cases; ++k) {
        const Case c = random_case(rng);
        const auto res = smooth::smooth_optimal(c.spline, c.options);
        SCOPED_TRACE(::testing::Message() << "case " << k << " degree " << c.spline.degree() << " n "
                                          << c.spline.size() << " R " << c.tolerance << " " << res.note);
        // Certified, and re-proven independently on the common basis with the input.
        ASSERT_LE(res.deviation_certified, c.tolerance);
        const auto again = deviation_bound(res.path, c.spline);
        ASSERT_LE(again.certified, c.tolerance * (1.0 + 1e-9));
        // Dense sampling (a lower bound of the true maximum) never exceeds the proof.
        double dense = 0.0;
        for (int j = 0; j <= 2000; ++j) {
            const double t = c.spline.t_min() + (c.spline.t_max() - c.spline.t_min()) * j / 2000.0;
            dense = std::max(dense, (res.path.eval(t) - c.spline.eval(t)).norm());
        }
        ASSERT_LE(dense, res.deviation_certified * (1.0 + 1e-9) + 1e-12);  // 1e-12: rounding of two evaluations
        // The objective is never worse than the input's: the bending energy
        // for the energy solution, the paper's average curvature for a round
        // of the curvature stage.
        if (res.curvature_stage)
            ASSERT_LE(res.curvature_avg_after, res.curvature_avg_before * (1.0 + 1e-12));
        else
            ASSERT_LE(res.energy_after, res.energy_before * (1.0 + 1e-12));
        if (res.reverted) ++reverted;
        // Ends stay where they were unless freed.
        if (c.options.fix_ends) {
            ASSERT_EQ(res.path.front(), c.spline.front());
            ASSERT_EQ(res.path.back(), c.spline.back());
        }
        // Determinism: the same input gives the same bits (every 10th case).
        if (k % 10 == 0) {
            const auto twice = smooth::smooth_optimal(c.spline, c.options);
            ASSERT_EQ(twice.path.control_points(), res.path.control_points());
            ASSERT_EQ(twice.path.knots(), res.path.knots());
            ASSERT_EQ(twice.iterations, res.iterations);
        }
    }
    // Random wiggles always leave room to smooth: reverting is rare.
    EXPECT_LT(reverted, cases / 20);
}

}  // namespace
