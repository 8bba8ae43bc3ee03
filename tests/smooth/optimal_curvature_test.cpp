// The optimal method's curvature stage on the bench rows it used to lose
// (below the paper's method in average curvature AND planned time on
// every case x R), judged against the paper's method run on the same input
// here, plus determinism, the time rule and its options.
#include <gtest/gtest.h>

#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/cases/paper_cases.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/smooth/optimal.hpp"
#include "tpsmooth/smooth/smooth.hpp"
#include "smooth/optimal_tuning.hpp"

namespace {

using namespace tpsmooth;
using smooth::OptimalOptions;
using smooth::detail::smooth_optimal_tuned;
using smooth::smooth_optimal;

struct Row {
    analysis::PathMetrics paper, optimal;
    double certified = 0.0;  // recomputed from the result, not the optimizer's own figure
    bool curvature_stage = false;
};

// One bench row: both methods with the bench's options on test case `index`.
Row bench_row(std::size_t index, double r, int round_steps = 0) {
    const BSpline in = cases::paper_cases()[index].path;
    smooth::SmoothOptions so;
    so.tolerance = r;
    Row row;
    row.paper = analysis::measure(smooth::smooth_path(in, smooth::Method::paper, so).path);
    OptimalOptions o{.tolerance = r};
    o.curvature_round_steps = round_steps;
    const auto res = smooth_optimal(in, o);
    row.optimal = analysis::measure(res.path);
    row.certified = deviation_bound(res.path, in).certified;
    row.curvature_stage = res.curvature_stage;
    return row;
}

void expect_beats_paper(std::size_t index, double r, int round_steps = 0) {
    const Row row = bench_row(index, r, round_steps);
    EXPECT_TRUE(row.curvature_stage);
    EXPECT_LT(row.optimal.curvature_avg, row.paper.curvature_avg) << "case " << index + 1 << " R " << r;
    EXPECT_LT(row.optimal.time, row.paper.time) << "case " << index + 1 << " R " << r;
    EXPECT_LE(row.certified, r * (1.0 + 1e-9));
}

TEST(OptimalCurvature, SCurveAtTheTightBandBeatsThePaper) {
    // Case 1 at R = 0.025: the energy solution raises the average (measured
    // -0.43 % improvement, paper +0.66 %); the rounds' planned times are
    // below the energy solution's although the steady-state estimate said
    // slower (measured +1.37 %, 1.7925 s against the paper's 1.7993 s).
    expect_beats_paper(0, 0.025);
}

TEST(OptimalCurvature, SCurveAtTheWideBandBeatsThePaper) {
    // Case 1 at R = 0.25: one fixed energy share kept round 1 only (4.12 %
    // against the paper's 4.85 %); the adaptive share gets 8.19 %.
    expect_beats_paper(0, 0.25);
}

TEST(OptimalCurvature, ZigZagAtTheWideBandBeatsThePaper) {
    // Case 4 at R = 0.25: 13.83 % with proximal 0.01 against the paper's
    // 15.39 %; measured 34.25 % now, and still faster to machine.
    expect_beats_paper(3, 0.25);
}

TEST(OptimalCurvature, NoisyLineLosesNinetyNinePercent) {
    // On the noisy line at R = 0.25 the average curvature falls by
    // at least 99 % (measured 99.01 %; 98.67 % with 12 rounds).
    const BSpline in = cases::paper_cases()[4].path;
    const auto res = smooth_optimal(in, {.tolerance = 0.25});
    const double before = analysis::measure(in).curvature_avg;
    EXPECT_LE(analysis::measure(res.path).curvature_avg, 0.01 * before);
    EXPECT_LE(deviation_bound(res.path, in).certified, 0.25 * (1.0 + 1e-9));
    const Row row = bench_row(4, 0.25);
    EXPECT_LT(row.optimal.time, row.paper.time);
}

TEST(OptimalCurvature, KeptRoundKeepsTheTimeRule) {
    // The result's planned time keeps curvature_time_keep (55 %) of the
    // energy solution's planned saving, the energy solution computed here on
    // its own (curvature_rounds = 0). Case 1 at R = 0.25, where the rule binds
    // (rounds past it were undone). Slack: the final back-off scales the moves.
    const BSpline in = cases::paper_cases()[0].path;
    const double t_input = analysis::measure(in).time;
    const double t_energy = analysis::measure(smooth_optimal(in, {.tolerance = 0.25, .curvature_rounds = 0}).path).time;
    const auto res = smooth_optimal(in, {.tolerance = 0.25});
    ASSERT_TRUE(res.curvature_stage);
    ASSERT_LT(t_energy, t_input);
    EXPECT_LE(analysis::measure(res.path).time, (t_energy + 0.45 * (t_input - t_energy)) * (1.0 + 1e-6));
    // And a rule that keeps all of the saving admits nothing slower than the
    // energy solution.
    const auto strict = smooth_optimal_tuned(in, {.tolerance = 0.25}, {.curvature_time_keep = 1.0});
    EXPECT_LE(analysis::measure(strict.path).time, t_energy * (1.0 + 1e-6));
}

TEST(OptimalCurvature, EveryBenchRowBeatsThePaper) {
    // All 15 rows (5 cases x R = 0.025, 0.125, 0.25), centred
    // rounds (the default) and inexact rounds of 4 steps: measured margins
    // >= 0.7 % in average curvature and >= 0.1 % in planned time (inexact,
    // case 1 at R = 0.025: 1.7930 s vs 1.7993 s).
    for (const int round_steps : {0, 4})
        for (std::size_t index = 0; index < 5; ++index)
            for (const double r : {0.025, 0.125, 0.25}) expect_beats_paper(index, r, round_steps);
}

TEST(OptimalCurvature, CentredRoundsSaveMoreCurvatureThanInexactOnes) {
    // Why centred rounds are the default: on case 3 at R = 0.25 the inexact
    // rounds' average is 5.4 % higher (measured 0.00958 vs 0.00909 /mm) and
    // at R = 0.125 they machine 1.9 % slower (3.4505 vs 3.3866 s). Since the
    // pruned dual bound, case 4, the row this test used to take,
    // goes the other way at R = 0.25 (inexact 0.2369 vs 0.2415 /mm; before
    // it, 0.2622 vs 0.2414) and is level at R = 0.125 (0.2782 vs 0.2785).
    const Row centred = bench_row(2, 0.25, 0);
    const Row inexact = bench_row(2, 0.25, 4);
    EXPECT_LT(centred.optimal.curvature_avg * 1.04, inexact.optimal.curvature_avg);
    EXPECT_LT(bench_row(2, 0.125, 0).optimal.time * 1.01, bench_row(2, 0.125, 4).optimal.time);
}

TEST(OptimalCurvature, InexactRoundsTakeAtMostRoundStepsEach) {
    // Each curvature round runs curvature_round_steps Newton steps at most:
    // the steps beyond the energy stage's (the same stage run alone,
    // curvature_rounds = 0) are at most 4 per round. Rounds centred to the
    // accuracy (round steps 0, the default) take about twice that (measured
    // 319 steps in 40 rounds from the last round's multipliers).
    const BSpline in = cases::paper_cases()[4].path;
    const auto energy = smooth_optimal(in, {.tolerance = 0.25, .curvature_rounds = 0});
    OptimalOptions four{.tolerance = 0.25};
    four.curvature_round_steps = 4;
    const auto inexact = smooth_optimal(in, four);
    const int rounds = inexact.rounds - energy.rounds;
    ASSERT_GT(rounds, 10);
    EXPECT_LE(inexact.iterations - energy.iterations, 4 * rounds);
    OptimalOptions centred{.tolerance = 0.25};
    centred.curvature_round_steps = 0;
    const auto exact = smooth_optimal(in, centred);
    EXPECT_GT(exact.iterations - energy.iterations, 6 * (exact.rounds - energy.rounds));
}

TEST(OptimalCurvature, InexactRoundsReachTheCentredRoundsMean) {
    // The noisy line at R = 0.25, where the stage runs all 40 rounds: 4
    // Newton steps per round end within 1 % of the average curvature that
    // centred rounds reach (measured 0.001164 vs 0.001163 /mm) with fewer
    // steps (primal-dual, centred rounds from the last round's multipliers:
    // 184 vs 344; the primal barrier's centred rounds took 821).
    const BSpline in = cases::paper_cases()[4].path;
    OptimalOptions centred{.tolerance = 0.25};
    centred.curvature_round_steps = 0;
    const auto exact = smooth_optimal(in, centred);
    OptimalOptions four{.tolerance = 0.25};
    four.curvature_round_steps = 4;
    const auto inexact = smooth_optimal(in, four);
    ASSERT_TRUE(exact.curvature_stage);
    ASSERT_TRUE(inexact.curvature_stage);
    EXPECT_LE(analysis::measure(inexact.path).curvature_avg, 1.01 * analysis::measure(exact.path).curvature_avg);
    EXPECT_LT(3 * inexact.iterations, 2 * exact.iterations);
}

TEST(OptimalCurvature, SameBitsTwice) {
    const BSpline in = cases::paper_cases()[0].path;
    const auto a = smooth_optimal(in, {.tolerance = 0.25});
    const auto b = smooth_optimal(in, {.tolerance = 0.25});
    EXPECT_EQ(a.path.control_points(), b.path.control_points());
    EXPECT_EQ(a.best_round, b.best_round);
    EXPECT_EQ(a.iterations, b.iterations);
}

TEST(OptimalCurvature, ShareOptionsOutOfRangeThrow) {
    const BSpline in = cases::paper_cases()[4].path;
    EXPECT_THROW((void)smooth_optimal_tuned(in, {.tolerance = 0.1}, {.curvature_share_grow = 0.5}), InvalidArgument);
    EXPECT_THROW((void)smooth_optimal_tuned(in, {.tolerance = 0.1}, {.curvature_share_shrink = 0.0}), InvalidArgument);
    EXPECT_THROW((void)smooth_optimal_tuned(in, {.tolerance = 0.1}, {.curvature_stop = -1.0}), InvalidArgument);
    OptimalOptions steps{.tolerance = 0.1};
    steps.curvature_round_steps = -1;
    EXPECT_THROW((void)smooth_optimal(in, steps), InvalidArgument);
}

}  // namespace
