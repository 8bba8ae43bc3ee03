// tpsmooth analyze FILE [--feed F --accel A --jerk J] [--json]: length,
// curvature, machining time and average feedrate per pass.
#include <algorithm>
#include <iostream>
#include <optional>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "input.hpp"
#include "limits_options.hpp"
#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/planner.hpp"
#include "tpsmooth/report/html.hpp"

namespace tpsmooth::cli {
namespace {

struct AnalyzeArgs {
    std::string file;
    InputOptions input;
    feed::FeedLimits limits;
    feed::PlanOptions plan;
    ControllerOptions controller;
    bool json = false;
    int precision = 5;
    std::string report;   // --report FILE.html
    std::string svg_dir;  // --svg DIR
};

struct PassFigures {
    double length, curvature_avg, curvature_max, time, feedrate_avg, vlim_min, vlim_min_s;
    std::size_t curvature_samples;
    // Certified distance of the analysed path from the programmed one: a G1
    // run is analysed as the cubic through its points, which can be far from
    // the polyline the controller is given (0 when the path is the input).
    double interpolation_deviation;
};

nlohmann::json to_json(const PassFigures& f) {
    return {{"length", f.length},     {"curvature_avg", f.curvature_avg}, {"curvature_max", f.curvature_max},
            {"time", f.time},         {"feedrate_avg", f.feedrate_avg},   {"vlim_min", f.vlim_min},
            {"vlim_min_s", f.vlim_min_s}, {"interpolation_deviation", f.interpolation_deviation}};
}

int run_analyze(const AnalyzeArgs& args) {
    feed::validate(args.limits);
    const bool gcode_in = io::format_for(args.file, args.input.format) == io::Format::gcode;
    const bool controller = args.controller.linuxcnc(gcode_in);
    if (controller && !gcode_in)
        throw InvalidArgument("--planner linuxcnc times G-code programs, expected a G-code input (or --planner scurve)");
    const feed::Machine machine = controller ? args.controller.machine(args.limits) : feed::Machine{};
    InputOptions input = args.input;
    std::optional<feed::LinuxcncTimer> timer;
    if (controller) {
        timer.emplace(machine);
        input.read.on_move = [&timer](const feed::Move& m) { timer->add(m); };
    }
    const io::Program program = load(args.file, input);
    std::vector<PassFigures> figures;
    for (const io::Pass& pass : program.passes) {
        const BSpline& s = pass.path;
        const CurvatureStats k = curvature_stats(s, args.precision);
        const feed::PlanResult r = feed::plan(s, args.limits, args.plan);
        const double length = arc_length(s);
        const double interpolation = pass.programmed ? deviation_bound(s, *pass.programmed).certified : 0.0;
        const double time = controller ? feed::linuxcnc_time(pass.moves, machine).motion : r.time;
        figures.push_back({length, k.average, k.maximum, time, time > 0.0 ? length / time : 0.0, r.vlim_min,
                           r.vlim_min_s, static_cast<std::size_t>(args.precision) * s.span_count() + 1,
                           interpolation});
    }
    const feed::ControllerTime whole = timer ? timer->finish() : feed::ControllerTime{};
    // The whole program: sums, the largest curvature, the mean over every
    // curvature sample of every pass, and the slowest point.
    PassFigures total{0, 0, 0, 0, 0, figures.empty() ? 0.0 : figures[0].vlim_min, 0, 0, 0};
    std::size_t slowest = 0;
    for (std::size_t i = 0; i < figures.size(); ++i) {
        const PassFigures& f = figures[i];
        total.length += f.length;
        total.time += f.time;
        total.curvature_max = std::max(total.curvature_max, f.curvature_max);
        total.interpolation_deviation = std::max(total.interpolation_deviation, f.interpolation_deviation);
        total.curvature_avg += f.curvature_avg * static_cast<double>(f.curvature_samples);
        total.curvature_samples += f.curvature_samples;
        if (f.vlim_min < total.vlim_min) slowest = i;
        total.vlim_min = std::min(total.vlim_min, f.vlim_min);
    }
    if (total.curvature_samples > 0) total.curvature_avg /= static_cast<double>(total.curvature_samples);
    total.feedrate_avg = total.time > 0.0 ? total.length / total.time : 0.0;
    if (!figures.empty()) total.vlim_min_s = figures[slowest].vlim_min_s;
    if (!args.report.empty() || !args.svg_dir.empty()) {
        report::ReportData visual{"analyze", args.file, "", args.limits, args.plan, args.precision, {}, {}, {}};
        report::PassCollector collector(visual);
        for (std::size_t i = 0; i < program.passes.size(); ++i) {
            const std::size_t line = program.passes[i].source_line;
            std::string name = line ? fmt::format("pass {} (line {})", i + 1, line) : fmt::format("pass {}", i + 1);
            report::PassRow row{i + 1, name, figures[i].length, figures[i].time, std::nullopt, figures[i].curvature_avg, 0.0};
            const PassFigures& f = figures[i];
            const analysis::PathMetrics measured{f.length, f.curvature_avg, f.curvature_max, f.time, f.feedrate_avg,
                                                 f.vlim_min, f.vlim_min_s, static_cast<int>(f.curvature_samples)};
            collector.add({std::move(name), program.passes[i].path, std::nullopt, 0.0, 0.0, 0.0, 0.0, 0, "", 0, measured},
                          std::move(row));
        }
        if (!args.report.empty()) report::write_html(args.report, visual);
        if (!args.svg_dir.empty()) report::write_svgs(args.svg_dir, visual);
    }

    if (args.json) {
        nlohmann::json out;
        if (figures.size() == 1) {
            out = to_json(figures[0]);
        } else {
            nlohmann::json passes = nlohmann::json::array();
            for (const PassFigures& f : figures) passes.push_back(to_json(f));
            nlohmann::json t = to_json(total);
            t["vlim_min_pass"] = slowest + 1;
            out = {{"passes", passes}, {"total", t}};
        }
        out["planner"] = controller ? "linuxcnc" : "scurve";
        if (controller) {
            out["program"] = {{"time", whole.motion}, {"dwell", whole.dwell}, {"segments", whole.segments}};
        }
        std::cout << out.dump(2) << '\n';
        return 0;
    }
    if (controller) {
        fmt::print("{}: {} pass{}, times of LinuxCNC 2.9's planner (model), {} mm/s, {} mm/s^2, servo period {} ms\n",
                   args.file, figures.size(), figures.size() == 1 ? "" : "es", machine.max_velocity,
                   machine.max_acceleration, machine.servo_period * 1e3);
    } else {
        fmt::print("{}: {} pass{}, limits F {} mm/s, A {} mm/s^2, J {} mm/s^3\n", args.file, figures.size(),
                   figures.size() == 1 ? "" : "es", args.limits.feed, args.limits.accel, args.limits.jerk);
    }
    for (std::size_t i = 0; i < figures.size(); ++i) {
        const PassFigures& f = figures[i];
        const std::size_t line = program.passes[i].source_line;
        fmt::print("pass {}{}: length {:.6f} mm, curvature avg {:.6g} /mm, max {:.6g} /mm, time {:.6f} s, "
                   "feedrate avg {:.3f} mm/s, vlim min {:.4g} mm/s at s = {:.4f} mm{}\n",
                   i + 1, line ? fmt::format(" (line {})", line) : "", f.length, f.curvature_avg, f.curvature_max,
                   f.time, f.feedrate_avg, f.vlim_min, f.vlim_min_s,
                   program.passes[i].programmed
                       ? fmt::format("; G1 points analysed as the cubic through them, {:.4g} mm from their polyline",
                                     f.interpolation_deviation)
                       : "");
    }
    if (figures.size() > 1)
        fmt::print("total: length {:.6f} mm, time {:.6f} s, feedrate avg {:.3f} mm/s, vlim min {:.4g} mm/s "
                   "(pass {})\n",
                   total.length, total.time, total.feedrate_avg, total.vlim_min, slowest + 1);
    if (controller) {
        fmt::print("program: {:.6f} s in motion on LinuxCNC (rapids and moves outside passes included; {} planner "
                   "segments){}\n",
                   whole.motion, whole.segments, whole.dwell > 0 ? fmt::format(", plus {:.6g} s of dwells", whole.dwell) : "");
    }
    return 0;
}

}  // namespace

void register_analyze(CLI::App& app, Action& action) {
    auto args = std::make_shared<AnalyzeArgs>();
    CLI::App* cmd = app.add_subcommand("analyze", "Length, curvature, machining time and average feedrate per pass");
    cmd->add_option("FILE", args->file, "Input file (.json .csv .ngc .nc .gcode .tap .dxf)")->required()->check(input_file);
    add_input_options(*cmd, args->input);
    add_limits_options(*cmd, args->limits);
    add_plan_options(*cmd, args->plan);
    add_controller_options(*cmd, args->controller);
    cmd->add_flag("--json", args->json, "Print one JSON object instead of text");
    cmd->add_option("--report", args->report, "Also write a self-contained HTML report (plots) to this file");
    cmd->add_option("--svg", args->svg_dir, "Also write the report's plots as SVG files into this folder");
    cmd->add_option("--precision", args->precision, "Curvature samples per knot span for the average")
        ->check(CLI::Range(1, 1000).description(""))
        ->capture_default_str();
    cmd->callback([args, &action] { action = [args] { return run_analyze(*args); }; });
}

}  // namespace tpsmooth::cli
