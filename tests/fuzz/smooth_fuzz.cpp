// libFuzzer target: smoothing whatever a reader accepts. The last byte of the
// input chooses the reader, the method and the tolerance; the rest is the
// file. Checked: only tpsmooth::Error escapes, every smoothed pass is
// certified within its tolerance, and dense sampling (independent of the
// convex hull bound) never finds a point outside it.
#include <algorithm>
#include <array>
#include <optional>
#include <vector>

#include "fuzz_support.hpp"
#include "tpsmooth/io/csv.hpp"
#include "tpsmooth/io/dxf.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/io/json.hpp"
#include "tpsmooth/smooth/program.hpp"

namespace {

using namespace tpsmooth;

// Small enough that one input runs in milliseconds.
constexpr std::size_t max_passes = 4;
constexpr std::size_t max_control_points = 48;
constexpr int max_iterations = 12;

io::Program read(unsigned format, const std::string& text) {
    switch (format) {
        case 0: return io::read_gcode(text, "fuzz.ngc", {.max_expanded_lines = 100'000});
        case 1: return io::read_json(text, "fuzz.json");
        case 2: return io::read_csv(text, "fuzz.csv");
        default: return io::read_dxf_text(text, "fuzz.dxf");
    }
}

// Largest |a(t) - b(t)| over uniform samples and b's breakpoints.
double sampled_distance(const BSpline& a, const BSpline& b) {
    std::vector<double> ts = b.breakpoints();
    constexpr int n = 256;
    for (int i = 0; i <= n; ++i) ts.push_back(b.t_min() + (b.t_max() - b.t_min()) * i / n);
    double worst = 0.0;
    for (double t : ts) worst = std::max(worst, (a.eval(t) - b.eval(t)).norm());
    return worst;
}

void check_outcome(const io::Pass& pass, const smooth::PassOutcome& o, double R) {
    if (o.unchanged) return;
    const double slack = 1e-9 * R;
    fuzz::check_spline(o.result.path, "smoothed path");
    if (!(o.result.deviation_certified <= o.tolerance_used + slack))
        fuzz::violated_fmt("certified deviation {} above the tolerance used {}", o.result.deviation_certified,
                     o.tolerance_used);
    if (!(o.deviation_programmed <= R + slack))
        fuzz::violated_fmt("deviation from the programmed path {} above R = {}", o.deviation_programmed, R);
    const BSpline& programmed = pass.programmed ? *pass.programmed : pass.path;
    const double sampled = sampled_distance(o.result.path, programmed);
    // The samples themselves round: evaluating a point of magnitude m costs
    // a few ulps of m (tol::max_coordinate = 1e6 mm: ~1e-9 mm), which a
    // tolerance of 1e-4 mm does not dwarf.
    const double sample_rounding = 1e-14 * programmed.max_coordinate_magnitude();
    if (!(sampled <= o.deviation_programmed - pass.programmed_error + slack + sample_rounding))
        fuzz::violated_fmt("sampled deviation {} above the certified {}", sampled,
                     o.deviation_programmed - pass.programmed_error);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static constexpr std::array<double, 8> tolerances{1e-4, 3e-4, 1e-3, 1e-2, 0.05, 0.1, 0.5, 1.0};
    if (size == 0) return 0;
    const unsigned choice = data[size - 1];
    const std::string text(fuzz::as_text(data, size - 1));

    io::Program program;
    if (!fuzz::accepted([&] { program = read(choice & 3u, text); })) return 0;
    fuzz::check_program(program);
    if (program.passes.size() > max_passes) return 0;
    for (const io::Pass& pass : program.passes)
        if (pass.path.size() > max_control_points) return 0;

    smooth::ProgramOptions options;
    options.method = (choice >> 2) & 1u ? smooth::Method::paper : smooth::Method::optimal;
    options.smooth.tolerance = tolerances[(choice >> 3) & 7u];
    options.smooth.max_iterations = max_iterations;
    options.jobs = 1;
    for (const io::Pass& pass : program.passes) {
        std::optional<smooth::PassOutcome> outcome;
        if (!fuzz::accepted([&] { outcome = smooth::smooth_pass(pass, options); })) continue;
        check_outcome(pass, *outcome, options.smooth.tolerance);
    }
    return 0;
}
