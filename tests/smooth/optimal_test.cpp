// smooth_optimal on named cases: the noisy line, the tightness of
// the certificate, end conditions, 3-D passes and bad options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/cases/noisy_meander.hpp"
#include "tpsmooth/cases/paper_cases.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "smooth/optimal_parts.hpp"
#include "smooth/optimal_tuning.hpp"
#include "tpsmooth/smooth/optimal.hpp"

namespace {

using namespace tpsmooth;
using smooth::OptimalOptions;
using smooth::detail::OptimalSolver;
using smooth::detail::OptimalTuning;
using smooth::detail::smooth_optimal_tuned;
using smooth::smooth_optimal;

// The noisy line: a cubic through 39 points 1 mm apart on the x axis,
// two adjacent ones lifted by 0.3 mm (41 control points).
BSpline noisy_line() {
    std::vector<Vec3> pts;
    for (int i = 0; i < 39; ++i) pts.emplace_back(1.0 * i, (i == 13 || i == 14) ? 0.3 : 0.0, 0.0);
    return interpolate_cubic(pts);
}

double reduction(const BSpline& before, const BSpline& after) {
    return 1.0 - curvature_stats(after).average / curvature_stats(before).average;
}

TEST(SmoothOptimal, NoisyLineReductions) {
    // Given the noisy line; when smoothed with the plain energy and fixed
    // ends; then the average curvature falls as measured with the
    // constraint on D's curve (98.9 % at R = 0.25), and it grows with R.
    const BSpline in = noisy_line();
    ASSERT_EQ(in.size(), 41u);
    double last = 0.0;
    for (const double r : {0.025, 0.125, 0.25}) {
        const auto res = smooth_optimal(in, {.tolerance = r});
        EXPECT_FALSE(res.reverted) << res.note;
        EXPECT_LE(res.deviation_certified, r);
        const double red = reduction(in, res.path);
        EXPECT_GT(red, last);
        last = red;
    }
    EXPECT_GE(last, 0.988);  // 98.9 % with dense samples of D
}

TEST(SmoothOptimal, NoisyLineBeatsControlPointDiscs) {
    // Discs on D's control points (|Delta_i| <= R) reach only 69 %.
    // The curve constraint must do clearly better at R = 0.25.
    const auto res = smooth_optimal(noisy_line(), {.tolerance = 0.25});
    EXPECT_GT(reduction(noisy_line(), res.path), 0.9);
    // And the band is really used: the D's control points exceed R somewhere
    // (what the disc constraint would forbid), the curve D does not.
    double max_cp = 0.0;
    const BSpline d = difference(res.path, noisy_line());
    for (const auto& p : d.control_points()) max_cp = std::max(max_cp, p.norm());
    EXPECT_GT(max_cp, 0.25);
    EXPECT_LE(max_norm_bound(d).certified, 0.25);
}

TEST(SmoothOptimal, LineWithOneBumpUsesTheBand) {
    // Given a straight line with one 0.5 mm bump and R = 0.1; then the bump
    // cannot be removed, so the optimum touches the band: the sampled
    // deviation reaches at least 90 % of R.
    std::vector<Vec3> pts;
    for (int i = 0; i < 21; ++i) pts.emplace_back(2.0 * i, i == 10 ? 0.5 : 0.0, 0.0);
    const BSpline in = interpolate_cubic(pts);
    const double r = 0.1;
    const auto res = smooth_optimal(in, {.tolerance = r});
    EXPECT_LE(res.deviation_certified, r);
    // An independent dense sample of |Q(t) - P(t)|.
    double dense = 0.0;
    for (int j = 0; j <= 20000; ++j) {
        const double t = in.t_min() + (in.t_max() - in.t_min()) * j / 20000.0;
        dense = std::max(dense, (res.path.eval(t) - in.eval(t)).norm());
    }
    EXPECT_GE(dense, 0.9 * r);
    EXPECT_LE(dense, res.deviation_certified * (1.0 + 1e-12));
}

TEST(SmoothOptimal, EndsFixedTangentsFreeByDefault) {
    const BSpline in = noisy_line();
    const auto res = smooth_optimal(in, {.tolerance = 0.25});
    const auto& q = res.path.control_points();
    const auto& p = in.control_points();
    EXPECT_EQ(q.front(), p.front());
    EXPECT_EQ(q.back(), p.back());
    // The second point moved (tangent free): the input's first leg is bent by the noise.
    EXPECT_GT((q[1] - p[1]).norm(), 0.0);
    const auto fixed = smooth_optimal(in, {.tolerance = 0.25, .fix_tangents = true});
    EXPECT_EQ(fixed.path.control_points()[1], p[1]);
    EXPECT_EQ(fixed.path.control_points()[p.size() - 2], p[p.size() - 2]);
}

TEST(SmoothOptimal, FreeEndsMayMove) {
    const auto res = smooth_optimal(noisy_line(), {.tolerance = 0.25, .fix_ends = false});
    EXPECT_LE(res.deviation_certified, 0.25);
    EXPECT_LE(res.energy_after, res.energy_before);
}

TEST(SmoothOptimal, RefineInsertsKnotsIntoBoth) {
    const BSpline in = noisy_line();
    // The energy stage alone: its optimum is what more knots cannot worsen.
    const auto res = smooth_optimal(in, {.tolerance = 0.125, .refine = 1, .curvature_rounds = 0});
    // 38 spans, one extra knot each: 38 more control points.
    EXPECT_EQ(res.path.size(), in.size() + 38);
    EXPECT_LE(deviation_bound(res.path, in).certified, 0.125 * (1.0 + 1e-9));
    // More freedom cannot make the optimum worse (up to solver accuracy).
    const auto plain = smooth_optimal(in, {.tolerance = 0.125, .curvature_rounds = 0});
    EXPECT_LT(res.energy_after, plain.energy_after * 1.02);
}

TEST(SmoothOptimal, ThreeDimensionalHelixPass) {
    // A helix-like 3-D pass with noise in z: works unchanged, stays 3-D.
    std::vector<Vec3> pts;
    for (int i = 0; i < 40; ++i) {
        const double a = 0.3 * i;
        pts.emplace_back(10 * std::cos(a), 10 * std::sin(a), 0.2 * i + (i % 7 == 3 ? 0.2 : 0.0));
    }
    const BSpline in = interpolate_cubic(pts, 3);
    const auto res = smooth_optimal(in, {.tolerance = 0.05});
    EXPECT_EQ(res.path.dimension(), 3);
    EXPECT_LE(res.deviation_certified, 0.05);
    EXPECT_LE(deviation_bound(res.path, in).certified, 0.05 * (1.0 + 1e-9));
    EXPECT_LT(res.curvature_avg_after, res.curvature_avg_before);
}

TEST(SmoothOptimal, ReportsEnergyAndCurvature) {
    const BSpline in = noisy_line();
    const auto res = smooth_optimal(in, {.tolerance = 0.125});
    EXPECT_DOUBLE_EQ(res.energy_before, smooth::detail::bending_energy(in));
    EXPECT_DOUBLE_EQ(res.energy_after, smooth::detail::bending_energy(res.path));
    EXPECT_DOUBLE_EQ(res.curvature_avg_before, curvature_stats(in).average);
    EXPECT_DOUBLE_EQ(res.curvature_avg_after, curvature_stats(res.path).average);
    EXPECT_GT(res.iterations, 0);
    EXPECT_FALSE(res.note.empty());
}

TEST(SmoothOptimal, BarrierAndAdmmReachTheSameOptimum) {
    // Three solvers of one convex problem: their energies agree to the
    // stopping accuracy (0.1 * accuracy = 1e-3 relative, a few times over).
    for (const double r : {0.025, 0.25}) {
        // The energy stage alone (the curvature stage runs with the barriers only).
        const auto pd = smooth_optimal(noisy_line(), {.tolerance = r, .curvature_rounds = 0});
        const auto b = smooth_optimal_tuned(noisy_line(), {.tolerance = r, .curvature_rounds = 0},
                                            {.solver = OptimalSolver::barrier});
        const auto a = smooth_optimal_tuned(noisy_line(), {.tolerance = r}, {.solver = OptimalSolver::admm});
        EXPECT_NEAR(b.energy_after, pd.energy_after, 0.01 * pd.energy_after) << "R " << r;
        EXPECT_NEAR(a.energy_after, pd.energy_after, 0.01 * pd.energy_after) << "R " << r;
        EXPECT_LE(a.deviation_certified, r);
        EXPECT_LE(b.deviation_certified, r);
        EXPECT_LE(pd.deviation_certified, r);
    }
}

TEST(SmoothOptimal, PrimalDualReachesTheOptimumWhereThePrimalBarrierStalls) {
    // A noisy path whose band binds almost everywhere (R = 0.05, the noise's
    // size): the primal barrier drives rows to within 1e-14 R^2 of their
    // sphere, freezes them and stops 14 % above the optimum (measured 4.641
    // vs 4.0588 at 64 vs 30 Newton steps on 10^4 points; on 10^3 only 0.3 %);
    // the primal-dual method ends within its certified gap (1e-3) of a solve
    // 100x more accurate.
    const BSpline in = cases::noisy_meander(10000);
    const auto pd = smooth_optimal(in, {.tolerance = 0.05, .curvature_rounds = 0});
    const auto barrier =
        smooth_optimal_tuned(in, {.tolerance = 0.05, .curvature_rounds = 0}, {.solver = OptimalSolver::barrier});
    const auto tight = smooth_optimal(in, {.tolerance = 0.05, .accuracy = 1e-4, .curvature_rounds = 0});
    EXPECT_LT(pd.energy_after, 0.95 * barrier.energy_after);
    EXPECT_LT(pd.iterations, barrier.iterations);
    EXPECT_LE(tight.energy_after, pd.energy_after * (1.0 + 1e-9));
    EXPECT_LT(pd.energy_after, 1.002 * tight.energy_after);
    for (const auto* r : {&pd, &barrier, &tight}) EXPECT_LE(r->deviation_certified, 0.05);
}

TEST(SmoothOptimal, BadOptionsThrowWithMessages) {
    const BSpline in = noisy_line();
    auto message = [&](const OptimalOptions& o) {
        try {
            (void)smooth_optimal(in, o);
        } catch (const InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message({.tolerance = 0.0}).find("tolerance 0, expected a finite value > 0"), std::string::npos);
    EXPECT_NE(message({.tolerance = 0.1, .refine = -1}).find("refine -1, expected 0..64"), std::string::npos);
    EXPECT_NE(message({.tolerance = 0.1, .max_iterations = 0}).find("max-iterations 0, expected >= 1"),
              std::string::npos);
    EXPECT_NE(message({.tolerance = 0.1, .accuracy = 2.0}).find("accuracy 2, expected"), std::string::npos);
}

TEST(SmoothOptimal, ReweightingTowardTheMeanLowersTheAverageCurvature) {
    // Given the noisy line at R = 0.25; when 6 rounds reweight toward the
    // L1 norm of the curvature (exponent -1); then the average curvature is
    // below the plain energy's (measured 0.00178 -> 0.00137 /mm), the band
    // still holds, and the kept round is a reweighted one. Both without the
    // curvature stage, which those figures predate: after 40 rounds of it
    // both paths end near the same average (0.00034 / 0.00037 /mm), which
    // would hide the reweighting; that the stage alone also beats the plain
    // energy (measured 0.00048 -> 0.00037) is checked below.
    const BSpline in = noisy_line();
    const auto plain = smooth_optimal(in, {.tolerance = 0.25, .curvature_rounds = 0});
    const auto mean = smooth_optimal_tuned(in, {.tolerance = 0.25, .curvature_rounds = 0},
                                           {.peak_rounds = 6, .peak_exponent = -1.0});
    EXPECT_FALSE(mean.reverted) << mean.note;
    EXPECT_LE(mean.deviation_certified, 0.25);
    EXPECT_GT(mean.best_round, 0);
    EXPECT_LT(curvature_stats(mean.path).average, 0.9 * curvature_stats(plain.path).average);
    EXPECT_LT(curvature_stats(smooth_optimal(in, {.tolerance = 0.25}).path).average,
              0.9 * curvature_stats(plain.path).average);
    EXPECT_THROW((void)smooth_optimal_tuned(in, {.tolerance = 0.25}, {.peak_exponent = -3.0}), InvalidArgument);
}

TEST(SmoothOptimal, EveryPointFixedReturnsInput) {
    const BSpline in = interpolate_cubic(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 1, 0)});
    const auto res = smooth_optimal(in, {.tolerance = 0.1, .fix_tangents = true});
    EXPECT_EQ(res.path.control_points(), in.control_points());
    EXPECT_EQ(res.deviation_certified, 0.0);
}

TEST(SmoothOptimal, CurvatureStageLowersTheAverageCurvatureOfTheZigZag) {
    // Given test case 4 (a zig-zag with 0.6 mm fillets) at R = 0.125; when
    // smoothed by the energy alone, its average curvature rises (measured
    // +17 %: the energy spreads curvature into the straight legs); with the
    // curvature stage (default) it falls below the input's (measured -12.7 %),
    // and the band is still certified.
    const BSpline in = cases::paper_cases()[3].path;
    const auto energy = smooth_optimal(in, {.tolerance = 0.125, .curvature_rounds = 0});
    const auto res = smooth_optimal(in, {.tolerance = 0.125});
    EXPECT_GT(energy.curvature_avg_after, energy.curvature_avg_before);
    EXPECT_TRUE(res.curvature_stage) << res.note;
    EXPECT_LT(res.curvature_avg_after, 0.9 * res.curvature_avg_before);
    EXPECT_EQ(res.curvature_avg_after, curvature_stats(res.path).average);
    EXPECT_LE(deviation_bound(res.path, in).certified, 0.125 * (1.0 + 1e-9));
}

TEST(SmoothOptimal, InfeasibleWarmStartAfterRefinementEndsTheRound) {
    // Regression: on case 3 at R = 0.25 with a larger energy share, a round
    // started from a point that rounding put on the boundary of refined rows;
    // the barrier returned without a step and the driver looped forever. Now
    // the round ends there, and the result is certified.
    const BSpline in = cases::paper_cases()[2].path;
    const auto res = smooth_optimal_tuned(in, {.tolerance = 0.25}, {.curvature_energy_share = 0.3});
    EXPECT_FALSE(res.reverted) << res.note;
    EXPECT_LE(deviation_bound(res.path, in).certified, 0.25 * (1.0 + 1e-9));
}

TEST(SmoothOptimal, ResultDoesNotDependOnWhereThePathLies) {
    // Given bench case 4 at R = 0.25 (every stage runs: energy, refinement,
    // curvature rounds judged by the planner) and the same path moved by
    // (+1000, -700) mm, as a part far from the machine's origin; when both
    // are smoothed; then the results are the same path, moved (measured:
    // control points within 5.6e-9 mm, the average curvature 0.241458 /mm
    // both, the same Newton steps and rounds). The optimizer works on the displacements, and the energy on
    // the control points' differences: a formulation that summed raw
    // coordinates would cancel ~10^6 against ~1 here and drift.
    const BSpline in = cases::paper_cases()[3].path;
    const Vec3 shift(1000.0, -700.0, 0.0);
    std::vector<Vec3> moved = in.control_points();
    for (auto& p : moved) p += shift;
    const BSpline far = in.with_control_points(moved);
    const auto near_res = smooth_optimal(in, {.tolerance = 0.25});
    const auto far_res = smooth_optimal(far, {.tolerance = 0.25});
    ASSERT_FALSE(near_res.reverted || far_res.reverted);
    EXPECT_EQ(far_res.rounds, near_res.rounds);
    EXPECT_NEAR(far_res.curvature_avg_after, near_res.curvature_avg_after, 1e-6 * near_res.curvature_avg_after);
    double gap = 0.0;
    for (std::size_t i = 0; i < in.size(); ++i)
        gap = std::max(gap, (far_res.path.control_points()[i] - shift - near_res.path.control_points()[i]).norm());
    EXPECT_LT(gap, 1e-6);  // mm
    EXPECT_LE(deviation_bound(far_res.path, far).certified, 0.25 * (1.0 + 1e-9));
}

}  // namespace
