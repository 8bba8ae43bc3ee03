// smooth_optimal on noisy synthetic paths of 10^3 .. 10^6 control points
// (issue 5 section 4: linear growth, 10^6 under 10 s on one core).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/smooth/optimal.hpp"

namespace {

using tpsmooth::BSpline;
using tpsmooth::Vec3;

// A noisy planar cubic: a gentle 1 mm-step meander (curvature radius ~ 100
// mm) plus uniform noise of +-0.05 mm per control point, uniform knots.
BSpline noisy_path(std::size_t n, unsigned seed = 42) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    std::vector<Vec3> pts(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i);
        pts[i] = Vec3(x, 5.0 * std::sin(x / 50.0) + noise(rng), 0.0);
    }
    std::vector<double> interior;
    for (std::size_t i = 1; i + 3 < n; ++i) interior.push_back(static_cast<double>(i));
    return BSpline(3, tpsmooth::clamped_knots(3, 0.0, static_cast<double>(n - 3), interior), pts);
}

void run_optimal(benchmark::State& state, int curvature_rounds) {
    const BSpline in = noisy_path(static_cast<std::size_t>(state.range(0)));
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
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
    state.SetComplexityN(state.range(0));
}

// The default options (12 curvature rounds for a single path). Capped at
// 10^5: the rounds' planner checks make 10^6 minutes long, and a G-code
// program (the only place paths get that long) runs energy-only anyway.
void BM_SmoothOptimal(benchmark::State& state) { run_optimal(state, tpsmooth::smooth::OptimalOptions{}.curvature_rounds); }
BENCHMARK(BM_SmoothOptimal)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

// Energy stage only (curvature_rounds = 0, what G-code programs run).
void BM_SmoothOptimalEnergy(benchmark::State& state) { run_optimal(state, 0); }
BENCHMARK(BM_SmoothOptimalEnergy)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

}  // namespace
