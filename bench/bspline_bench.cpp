// Kernel throughput: evaluation, Bezier decomposition, curvature statistics
// and the certified deviation bound, for 10^3 .. 10^6 control points.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/curvature/curvature.hpp"

namespace {

using tpsmooth::BSpline;
using tpsmooth::Vec3;

// A random planar cubic with n control points on uniform knots (a wiggly
// tool path: each point a step of 1 mm in x with random y).
BSpline random_cubic(std::size_t n, unsigned seed = 42) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> y(-1.0, 1.0);
    std::vector<Vec3> pts(n);
    for (std::size_t i = 0; i < n; ++i) pts[i] = Vec3(static_cast<double>(i), y(rng), 0.0);
    std::vector<double> interior;
    for (std::size_t i = 1; i + 3 < n; ++i) interior.push_back(static_cast<double>(i));
    return BSpline(3, tpsmooth::clamped_knots(3, 0.0, static_cast<double>(n - 3), interior), pts);
}

void BM_Eval(benchmark::State& state) {
    const BSpline s = random_cubic(static_cast<std::size_t>(state.range(0)));
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
    std::vector<double> ts(4096);
    for (double& t : ts) t = at(rng);
    std::size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(s.eval(ts[i++ & 4095]));
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_Eval)->RangeMultiplier(10)->Range(1000, 1000000);

void BM_ToBezier(benchmark::State& state) {
    const BSpline s = random_cubic(static_cast<std::size_t>(state.range(0)));
    for (auto _ : state) {
        auto segs = s.to_bezier();
        benchmark::DoNotOptimize(segs.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
    state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ToBezier)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity();

void BM_CurvatureStats(benchmark::State& state) {
    const BSpline s = random_cubic(static_cast<std::size_t>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(tpsmooth::curvature_stats(s));
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
    state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_CurvatureStats)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity();

// D of a spline and a perturbed copy (the optimizer's situation: small,
// smooth deviations, most segments far below the maximum).
void BM_MaxNormBound(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const BSpline p = random_cubic(n, 7);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> bump(-0.01, 0.01);
    std::vector<Vec3> moved = p.control_points();
    for (auto& v : moved) v += Vec3(bump(rng), bump(rng), 0.0);
    const BSpline d = tpsmooth::difference(p.with_control_points(moved), p);
    for (auto _ : state) benchmark::DoNotOptimize(tpsmooth::max_norm_bound(d));
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
    state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_MaxNormBound)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity();

}  // namespace
