// Whole programs at scale: a generated G1 finishing
// raster of 10^4 .. 10^6 lines: parsing (lines/s), smoothing every pass with
// --jobs 1 and 2 (optimal method, band around the programmed polyline), and
// writing. Planning (analysis::measure) is left out: it is measured by
// feed_bench. Peak RSS of the process is reported as a counter (MiB).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <sstream>
#include <string>

#include "raster_program.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/program.hpp"

namespace {

using tpsmooth::bench::raster_program;

double peak_rss_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void BM_ProgramParse(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::string text = raster_program(n);
    for (auto _ : state) {
        const auto p = tpsmooth::io::read_gcode(text, "raster.ngc");
        benchmark::DoNotOptimize(p.passes.data());
    }
    state.counters["lines/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["peak_MiB"] = peak_rss_mib();
}

// One G5.2 NURBS block of n points, each written three times (a cusp, so a
// corner the reader cuts the block at): the cuts must cost O(n) together,
// not a copy of the rest of the block at each.
std::string cusped_nurbs_block(std::size_t n) {
    std::ostringstream out;
    out << "G21 G90 G64 P0.01\nG0 X0 Y0\nG1 F1000 X0 Y0\nG5.2 X0 Y0 P1 L4\n";
    for (std::size_t i = 1; i < n; ++i)
        for (int k = 0; k < 3; ++k) out << 'X' << i << " Y" << (i % 2) << " P1\n";
    out << "G5.3\nM2\n";
    return out.str();
}

void BM_ProgramParseCuspedNurbs(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::string text = cusped_nurbs_block(n);
    for (auto _ : state) {
        const auto p = tpsmooth::io::read_gcode(text, "cusps.ngc");
        benchmark::DoNotOptimize(p.passes.data());
    }
    state.SetComplexityN(state.range(0));
    state.counters["points/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ProgramSmooth(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const int jobs = static_cast<int>(state.range(1));
    const auto program = tpsmooth::io::read_gcode(raster_program(n), "raster.ngc");
    tpsmooth::smooth::ProgramOptions o;
    o.smooth.tolerance = 0.02;
    o.jobs = jobs;
    std::size_t kept = 0;
    for (auto _ : state) {
        state.PauseTiming();
        auto p = program;
        state.ResumeTiming();
        const auto out = tpsmooth::smooth::smooth_program(p, o);
        kept = 0;
        for (const auto& r : out) kept += r.unchanged ? 1 : 0;
        benchmark::DoNotOptimize(p.passes.data());
    }
    state.counters["passes"] = static_cast<double>(program.passes.size());
    state.counters["kept"] = static_cast<double>(kept);
    state.counters["peak_MiB"] = peak_rss_mib();
}

// Read, smooth and write: what `tpsmooth smooth` does without planning.
void BM_ProgramEndToEnd(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const int jobs = static_cast<int>(state.range(1));
    const std::string text = raster_program(n);
    tpsmooth::smooth::ProgramOptions o;
    o.smooth.tolerance = 0.02;
    o.jobs = jobs;
    for (auto _ : state) {
        auto p = tpsmooth::io::read_gcode(text, "raster.ngc");
        tpsmooth::smooth::smooth_program(p, o);
        std::ostringstream out;
        tpsmooth::io::write_gcode(out, p);
        benchmark::DoNotOptimize(out.str().data());
    }
    state.counters["peak_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK(BM_ProgramParse)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProgramParseCuspedNurbs)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);
BENCHMARK(BM_ProgramSmooth)
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Args({100000, 1})
    ->Args({100000, 2})
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(BM_ProgramEndToEnd)->Args({1000000, 2})->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
