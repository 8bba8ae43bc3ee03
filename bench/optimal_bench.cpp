// smooth_optimal on noisy synthetic paths of 10^3 .. 10^6 control points
// (linear growth, 10^6 under 10 s on one core).
#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/cases/noisy_meander.hpp"
#include "tpsmooth/smooth/optimal.hpp"

namespace {

using tpsmooth::BSpline;

void run_optimal(benchmark::State& state, int curvature_rounds) {
    const BSpline in = tpsmooth::cases::noisy_meander(static_cast<std::size_t>(state.range(0)));
    int iterations = 0;
    double certified = 0.0, energy = 0.0;
    for (auto _ : state) {
        const auto res = tpsmooth::smooth::smooth_optimal(
            in, {.tolerance = 0.05, .curvature_rounds = curvature_rounds});
        iterations = res.iterations;
        certified = res.deviation_certified;
        energy = res.energy_after;
        benchmark::DoNotOptimize(res.path.control_points().data());
    }
    state.counters["solver_iterations"] = iterations;  // Newton steps (default solver)
    state.counters["certified_mm"] = certified;
    // The result's bending energy: a faster solve must not stop higher.
    state.counters["energy"] = energy;
    // Peak resident memory of the process so far: the
    // sizes run in increasing order, so it is this size's peak or an earlier,
    // smaller one's.
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    state.counters["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
    state.SetComplexityN(state.range(0));
}

// The default options (up to 40 curvature rounds for a single path). Capped at
// 10^5: the rounds' planner checks make 10^6 minutes long, and a G-code
// program (the only place paths get that long) runs energy-only anyway.
void BM_SmoothOptimal(benchmark::State& state) { run_optimal(state, tpsmooth::smooth::OptimalOptions{}.curvature_rounds); }
BENCHMARK(BM_SmoothOptimal)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

// Energy stage only (curvature_rounds = 0, what G-code programs run).
void BM_SmoothOptimalEnergy(benchmark::State& state) { run_optimal(state, 0); }
BENCHMARK(BM_SmoothOptimalEnergy)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

}  // namespace
