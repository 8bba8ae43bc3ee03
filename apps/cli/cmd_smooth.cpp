// tpsmooth smooth IN -o OUT --tolerance R [--method paper|optimal]: every
// pass moved inside its tolerance band to lower its curvature, with a proof
// that it stayed inside, and what that does to machining time.
#include <ctime>
#include <iostream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "input.hpp"
#include "limits_options.hpp"
#include "output.hpp"
#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/report/html.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace tpsmooth::cli {
namespace {

struct SmoothArgs {
    std::string in;
    std::string out;
    InputOptions input;
    OutputOptions output;
    std::string method = "paper";
    smooth::SmoothOptions options;
    bool fix_ends = false;
    bool free_ends = false;
    bool json = false;
    analysis::MetricsOptions metrics;
    std::string report;   // --report FILE.html
    std::string svg_dir;  // --svg DIR
};

nlohmann::json metrics_json(const analysis::PathMetrics& m) {
    return {{"length", m.length},       {"curvature_avg", m.curvature_avg}, {"curvature_max", m.curvature_max},
            {"time", m.time},           {"feedrate_avg", m.feedrate_avg},   {"vlim_min", m.vlim_min},
            {"vlim_min_s", m.vlim_min_s}};
}

double pct_drop(double before, double after) { return before != 0.0 ? 100.0 * (before - after) / before : 0.0; }

struct PassReport {
    smooth::SmoothResult result;
    analysis::PathMetrics before;
    analysis::PathMetrics after;
    double cpu_seconds = 0.0;
};

nlohmann::json report_json(const std::string& method, double tolerance, const PassReport& r) {
    return {{"method", method},
            {"tolerance", tolerance},
            {"iterations", r.result.iterations},
            {"deviation_sampled", r.result.deviation_sampled},
            {"deviation_certified", r.result.deviation_certified},
            {"cpu_seconds", r.cpu_seconds},
            {"reverted", r.result.reverted},
            {"note", r.result.note},
            {"before", metrics_json(r.before)},
            {"after", metrics_json(r.after)}};
}

void print_pass(std::size_t index, std::size_t count, double tolerance, const PassReport& r) {
    const auto& b = r.before;
    const auto& a = r.after;
    const std::string name = count > 1 ? fmt::format("pass {}: ", index + 1) : "";
    fmt::print("{}curvature avg {:.6g} -> {:.6g} /mm ({:+.2f} %), max {:.6g} -> {:.6g} /mm\n", name, b.curvature_avg,
               a.curvature_avg, -pct_drop(b.curvature_avg, a.curvature_avg), b.curvature_max, a.curvature_max);
    fmt::print("{}time {:.6f} -> {:.6f} s (saved {:.6f} s, {:.2f} %), feedrate avg {:.2f} -> {:.2f} mm/s\n",
               std::string(name.size(), ' '), b.time, a.time, b.time - a.time, pct_drop(b.time, a.time),
               b.feedrate_avg, a.feedrate_avg);
    fmt::print("{}deviation certified {:.6g} mm (sampled {:.6g}) <= R = {} mm; {} iterations, {:.3f} s CPU{}\n",
               std::string(name.size(), ' '), r.result.deviation_certified, r.result.deviation_sampled, tolerance,
               r.result.iterations, r.cpu_seconds, r.result.reverted ? "; curvature would have risen: input kept" : "");
}

int run_smooth(SmoothArgs& args) {
    const auto method = smooth::method_from_name(args.method);
    if (!method) throw Error(fmt::format("error: --method {}, expected paper or optimal", args.method));
    if (args.fix_ends) args.options.fix_ends = true;
    if (args.free_ends) args.options.fix_ends = false;
    args.metrics.precision = args.options.precision;
    check_not_overwriting_input(args.in, args.out, args.output.in_place);
    io::Program program = load(args.in, args.input);

    std::vector<PassReport> reports;
    report::ReportData visual{"smooth", args.in, args.method, args.metrics.limits, args.metrics.plan,
                              args.options.precision, {}, {}};
    for (std::size_t i = 0; i < program.passes.size(); ++i) {
        io::Pass& pass = program.passes[i];
        const std::clock_t c0 = std::clock();
        std::optional<smooth::SmoothResult> result;
        try {
            result = smooth::smooth_path(pass.path, *method, args.options);
        } catch (const Unsupported& e) {
            const std::string where = pass.source_line ? fmt::format("{}:{}:1", args.in, pass.source_line)
                                                       : fmt::format("{}: pass {}", args.in, i + 1);
            std::string msg = e.what();
            if (msg.rfind("error: ", 0) == 0) msg = msg.substr(7);
            throw Error(fmt::format("{}: error: {}", where, msg));
        }
        PassReport r{*result, {}, {}, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC};
        r.before = analysis::measure(pass.path, args.metrics);
        r.after = analysis::measure(r.result.path, args.metrics);
        if (!args.report.empty() || !args.svg_dir.empty())
            visual.passes.push_back({pass.source_line ? fmt::format("pass {} (line {})", i + 1, pass.source_line)
                                                      : fmt::format("pass {}", i + 1),
                                     pass.path, r.result.path, args.options.tolerance, r.result.deviation_certified,
                                     r.result.deviation_sampled, r.cpu_seconds, r.result.iterations, r.result.note});
        pass.path = r.result.path;
        reports.push_back(std::move(r));
    }
    save(args.out, program, args.output);
    if (!args.report.empty()) report::write_html(args.report, visual);
    if (!args.svg_dir.empty()) report::write_svgs(args.svg_dir, visual);

    const double R = args.options.tolerance;
    if (args.json) {
        if (reports.size() == 1) {
            std::cout << report_json(args.method, R, reports.front()).dump(2) << '\n';
            return 0;
        }
        nlohmann::json passes = nlohmann::json::array();
        std::vector<analysis::PathMetrics> before, after;
        int iterations = 0;
        double dev_s = 0, dev_c = 0, cpu = 0;
        for (const PassReport& r : reports) {
            passes.push_back(report_json(args.method, R, r));
            before.push_back(r.before);
            after.push_back(r.after);
            iterations += r.result.iterations;
            dev_s = std::max(dev_s, r.result.deviation_sampled);
            dev_c = std::max(dev_c, r.result.deviation_certified);
            cpu += r.cpu_seconds;
        }
        const nlohmann::json out{{"method", args.method},
                                 {"tolerance", R},
                                 {"iterations", iterations},
                                 {"deviation_sampled", dev_s},
                                 {"deviation_certified", dev_c},
                                 {"cpu_seconds", cpu},
                                 {"before", metrics_json(analysis::total(before))},
                                 {"after", metrics_json(analysis::total(after))},
                                 {"passes", passes}};
        std::cout << out.dump(2) << '\n';
        return 0;
    }
    fmt::print("{} -> {}: {} pass{} smoothed by the {} method within R = {} mm\n", args.in, args.out,
               reports.size(), reports.size() == 1 ? "" : "es", args.method, R);
    for (std::size_t i = 0; i < reports.size(); ++i) print_pass(i, reports.size(), R, reports[i]);
    if (reports.size() > 1) {
        std::vector<analysis::PathMetrics> before, after;
        for (const PassReport& r : reports) {
            before.push_back(r.before);
            after.push_back(r.after);
        }
        const auto b = analysis::total(before);
        const auto a = analysis::total(after);
        fmt::print("total: time {:.6f} -> {:.6f} s (saved {:.6f} s, {:.2f} %)\n", b.time, a.time, b.time - a.time,
                   pct_drop(b.time, a.time));
    }
    return 0;
}

}  // namespace

void register_smooth(CLI::App& app, Action& action) {
    auto args = std::make_shared<SmoothArgs>();
    CLI::App* cmd = app.add_subcommand("smooth", "Lower the curvature of every pass inside its tolerance band, proven");
    cmd->add_option("IN", args->in, "Input file")->required();
    cmd->add_option("-o,--output", args->out, "Output file (any format tpsmooth writes)")->required();
    cmd->add_option("--tolerance,-R", args->options.tolerance, "Tolerance band radius R (mm)")
        ->required()
        ->check(positive_finite);
    cmd->add_option("--method", args->method, "paper (Naseath & Red) or optimal")
        ->check(CLI::IsMember({"paper", "optimal"}))
        ->capture_default_str();
    cmd->add_option("--alpha", args->options.alpha, "Paper: apex weight of eq. 3.7")
        ->check(CLI::Range(0.0, 1e6))
        ->capture_default_str();
    cmd->add_option("--accuracy", args->options.accuracy, "Stop within this fraction of R of the band")
        ->check(CLI::Range(1e-9, 1.0))
        ->capture_default_str();
    cmd->add_option("--max-iterations", args->options.max_iterations, "Iteration limit")
        ->check(CLI::Range(1, 100000000))
        ->capture_default_str();
    cmd->add_option("--precision", args->options.precision, "Samples per knot span (the paper's precision)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    auto* fix = cmd->add_flag("--fix-ends", args->fix_ends, "Keep the first and last control points in place");
    auto* free_ends = cmd->add_flag("--free-ends", args->free_ends, "Let the ends move (optimal method)");
    fix->excludes(free_ends);
    cmd->add_option("--refine", args->options.refine, "Optimal: extra knots per span")
        ->check(CLI::Range(0, 16))
        ->capture_default_str();
    cmd->add_flag("--fix-tangents", args->options.fix_tangents, "Optimal: keep the end tangents");
    cmd->add_flag("--json", args->json, "Print one JSON object instead of text");
    cmd->add_option("--report", args->report, "Also write a self-contained HTML report (plots) to this file");
    cmd->add_option("--svg", args->svg_dir, "Also write the report's plots as SVG files into this folder");
    add_input_options(*cmd, args->input);
    add_output_options(*cmd, args->output);
    add_limits_options(*cmd, args->metrics.limits);
    add_plan_options(*cmd, args->metrics.plan);
    cmd->callback([args, &action] { action = [args] { return run_smooth(*args); }; });
}

}  // namespace tpsmooth::cli
