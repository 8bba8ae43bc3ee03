// CPU time of the paper's smoother (section 3) for growing paths: a noisy
// line (the paper's case 5 pattern repeated) and a rippled arc, interpolated
// cubics with 40 .. 4000 points, at rho = 0.125 mm. The paper reports under
// 1 s per path (at most 2 s) on a 2.13 GHz Core 2 Duo.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/smooth/paper.hpp"

namespace {

using tpsmooth::BSpline;
using tpsmooth::Vec3;

// Points 2 mm apart on y = 0, every 15th one a 0.3 mm bump.
BSpline noisy_line(std::size_t points) {
    std::vector<Vec3> pts;
    for (std::size_t i = 0; i < points; ++i)
        pts.emplace_back(2.0 * static_cast<double>(i), i % 15 == 12 ? 0.3 : 0.0, 0.0);
    return tpsmooth::interpolate_cubic(pts);
}

// Points 1 mm apart on a circle of radius points/4 mm with random radial
// noise of +-0.05 mm (CAM-style ripples on a smooth arc).
BSpline rippled_arc(std::size_t points) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    const double radius = static_cast<double>(points) / 4.0;
    std::vector<Vec3> pts;
    for (std::size_t i = 0; i < points; ++i) {
        const double a = static_cast<double>(i) / radius;
        const double r = radius + noise(rng);
        pts.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    }
    return tpsmooth::interpolate_cubic(pts);
}

template <BSpline (*Make)(std::size_t)>
void BM_SmoothPaper(benchmark::State& state) {
    const BSpline path = Make(static_cast<std::size_t>(state.range(0)));
    tpsmooth::smooth::SmoothResult r{path, 0, 0, 0, 0, 0, false, ""};
    for (auto _ : state) {
        r = tpsmooth::smooth::smooth_paper(path, {.tolerance = 0.125});
        benchmark::DoNotOptimize(r.path.control_points().data());
    }
    state.counters["iterations"] = r.iterations;
    state.counters["reduction_pct"] = 100.0 * (1.0 - r.curvature_avg_after / r.curvature_avg_before);
    state.counters["control_points"] = static_cast<double>(path.size());
    state.SetComplexityN(state.range(0));
}
BENCHMARK_TEMPLATE(BM_SmoothPaper, noisy_line)->RangeMultiplier(10)->Range(40, 4000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_SmoothPaper, rippled_arc)->RangeMultiplier(10)->Range(40, 4000)->Unit(benchmark::kMillisecond);

}  // namespace
