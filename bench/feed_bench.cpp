// Feed planning throughput, in vlim (arc-length) samples per second, for
// wiggly cubic paths of 10^3 .. 10^6 spans.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/feed/planner.hpp"

namespace {

using tpsmooth::BSpline;
using tpsmooth::Vec3;

// A planar cubic with n - 3 spans: points 1 mm apart in x, y random in
// [-0.2, 0.2] mm (CAM-like ripples: a curvature peak in most spans).
BSpline wiggly_cubic(std::size_t n, unsigned seed = 42) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> y(-0.2, 0.2);
    std::vector<Vec3> pts(n);
    for (std::size_t i = 0; i < n; ++i) pts[i] = Vec3(static_cast<double>(i), y(rng), 0.0);
    std::vector<double> interior;
    for (std::size_t i = 1; i + 3 < n; ++i) interior.push_back(static_cast<double>(i));
    return BSpline(3, tpsmooth::clamped_knots(3, 0.0, static_cast<double>(n - 3), interior), pts);
}

void BM_SampleVelocityLimit(benchmark::State& state) {
    const BSpline s = wiggly_cubic(static_cast<std::size_t>(state.range(0)) + 3);
    std::size_t samples = 0;
    for (auto _ : state) {
        const auto c = tpsmooth::feed::sample_velocity_limit(s, {});
        samples = c.s.size();
        benchmark::DoNotOptimize(c.s.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * samples));
    state.counters["samples"] = static_cast<double>(samples);
}

void BM_Plan(benchmark::State& state) {
    const BSpline s = wiggly_cubic(static_cast<std::size_t>(state.range(0)) + 3);
    std::size_t samples = 0, nodes = 0;
    int rounds = 0;
    for (auto _ : state) {
        const auto r = tpsmooth::feed::plan(s, {});
        samples = r.vlim.s.size();
        nodes = r.nodes;
        rounds = r.iterations;
        benchmark::DoNotOptimize(r.time);
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * samples));
    state.counters["samples"] = static_cast<double>(samples);
    state.counters["nodes"] = static_cast<double>(nodes);
    state.counters["rounds"] = rounds;
}

}  // namespace

BENCHMARK(BM_SampleVelocityLimit)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
