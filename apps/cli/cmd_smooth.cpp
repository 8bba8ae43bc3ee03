// tpsmooth smooth IN -o OUT --tolerance R [--method paper|optimal]: every
// pass moved inside its tolerance band to lower its curvature, with a proof
// that it stayed inside, and what that does to machining time.
//
// The job itself is the library's (smooth/job.hpp: defaults, G-code to
// G-code streamed, the whole program judged; smooth/program.hpp for other
// formats); this command reads the flags, shows progress on stderr when it
// is a terminal, and prints the summary or JSON.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "input.hpp"
#include "limits_options.hpp"
#include "output.hpp"
#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/report/html.hpp"
#include "tpsmooth/smooth/job.hpp"
#include "tpsmooth/smooth/program.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace tpsmooth::cli {
namespace {

struct SmoothArgs {
    std::string in;
    std::string out;
    InputOptions input;
    OutputOptions output;
    std::string method;  // empty: the job's default (smooth::settle_job)
    smooth::SmoothOptions options;
    int jobs = 0;
    std::size_t max_memory_mib = smooth::GcodeJob{}.max_memory >> 20;  // --max-memory
    bool fix_ends = false;
    bool free_ends = false;
    bool json = false;
    analysis::MetricsOptions metrics;
    ControllerOptions controller;
    std::optional<feed::Machine> machine;  // set when the linuxcnc planner judges the passes
    std::string report;   // --report FILE.html
    std::string svg_dir;  // --svg DIR
    bool keep_corners = false;  // --keep-corners
};

nlohmann::json metrics_json(const analysis::PathMetrics& m) {
    return {{"length", m.length},       {"curvature_avg", m.curvature_avg}, {"curvature_max", m.curvature_max},
            {"time", m.time},           {"feedrate_avg", m.feedrate_avg},   {"vlim_min", m.vlim_min},
            {"vlim_min_s", m.vlim_min_s}};
}

double pct_drop(double before, double after) { return before != 0.0 ? 100.0 * (before - after) / before : 0.0; }

// Moves the reader copied as programmed (never smoothed), by reason: how
// many, and the first and last line.
struct CopiedMoves {
    struct Group {
        std::size_t moves = 0, first_line = 0, last_line = 0;
    };
    std::map<std::string, Group> by_reason;
    void add(std::size_t line, const std::string& why) {
        Group& g = by_reason[why];
        if (g.moves++ == 0) g.first_line = line;
        g.first_line = std::min(g.first_line, line);
        g.last_line = std::max(g.last_line, line);
    }
    nlohmann::json json() const {
        nlohmann::json out = nlohmann::json::array();
        for (const auto& [why, g] : by_reason)
            out.push_back({{"reason", why}, {"count", g.moves}, {"first_line", g.first_line}, {"last_line", g.last_line}});
        return out;
    }
};

// "[#####     ] 12/40 passes, 3.1/s, 9 s left" on one terminal line.
class Progress {
public:
    explicit Progress(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
    void update(std::size_t done, std::size_t total) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
        const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
        constexpr std::size_t width = 30;
        const std::size_t filled = total ? width * done / total : width;
        fmt::print(stderr, "\r[{}{}] {}/{} passes, {:.1f}/s, {:.0f} s left ", std::string(filled, '#'),
                   std::string(width - filled, ' '), done, total, rate, left);
        if (done == total) fmt::print(stderr, "\n");
        std::fflush(stderr);
    }

    // Streaming: the total number of passes is not known until the end, so
    // the bar and the time left follow the bytes of the file read so far.
    void stream(std::size_t done, std::uintmax_t bytes, std::uintmax_t total_bytes) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        const bool end = total_bytes > 0 && bytes >= total_bytes;
        if (!end && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const double fraction = total_bytes > 0 ? std::min(1.0, static_cast<double>(bytes) / static_cast<double>(total_bytes)) : 0.0;
        const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
        const double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
        constexpr std::size_t width = 30;
        const auto filled = static_cast<std::size_t>(static_cast<double>(width) * fraction);
        fmt::print(stderr, "\r[{}{}] {} passes, {:.0f} % of {:.1f} MB, {:.1f}/s, {:.0f} s left ", std::string(filled, '#'),
                   std::string(width - filled, ' '), done, 100.0 * fraction, static_cast<double>(total_bytes) / 1e6,
                   rate, left);
        std::fflush(stderr);
    }
    void stream_end() {
        if (enabled_) fmt::print(stderr, "\n");
    }

private:
    bool enabled_;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point last_{};
};

// A pass's figures; `programmed`: G-code input, whose band is around the programmed path.
nlohmann::json report_json(const std::string& method, double tolerance, const smooth::PassOutcome& r, bool programmed) {
    return {{"method", method},
            {"tolerance", tolerance},
            {"iterations", r.result.iterations},
            {"deviation_sampled", r.result.deviation_sampled},
            {"deviation_certified", r.result.deviation_certified},
            {"cpu_seconds", r.cpu_seconds},
            {"reverted", r.result.reverted},
            {"note", r.result.note},
            {"deviation_programmed", programmed ? r.deviation_programmed : r.result.deviation_certified},
            {"tolerance_used", programmed ? r.tolerance_used : tolerance},
            {"unchanged", programmed ? r.unchanged : false},
            {"lines", nlohmann::json::array({r.first_line, r.last_line})},
            {"before", metrics_json(r.before)},
            {"after", metrics_json(r.after)}};
}

void print_pass(std::size_t index, std::size_t count, double tolerance, const smooth::PassOutcome& r, bool programmed) {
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
    if (programmed) {
        fmt::print("{}deviation from the programmed path {:.6g} mm (certified; interpolation alone {:.6g} mm){}\n",
                   std::string(name.size(), ' '), r.deviation_programmed, r.interpolation_deviation,
                   r.allowance > 0 ? fmt::format(", {:.6g} mm of R kept for the G1 chord or the curves' rounding, the "
                                                 "controller's blending and arc errors", r.allowance) : "");
        if (!r.note.empty()) fmt::print("{}{}\n", std::string(name.size(), ' '), r.note);
    }
}

void add_visual(report::PassCollector& visual, std::size_t i, const BSpline& programmed, std::size_t source_line,
                const smooth::PassOutcome& o, double tolerance) {
    const smooth::SmoothResult& r = o.result;
    std::string name = source_line ? fmt::format("pass {} (line {})", i + 1, source_line) : fmt::format("pass {}", i + 1);
    report::PassRow row{i + 1, name, o.before.length, o.before.time, o.after.time, o.before.curvature_avg,
                        o.after.curvature_avg};
    visual.add({std::move(name), programmed, r.path, tolerance, r.deviation_certified, r.deviation_sampled,
                o.cpu_seconds, r.iterations, r.note, 0, o.before, o.after},
               std::move(row));
}

int run_smooth(SmoothArgs& args) {
    const io::Format in_format = io::format_for(args.in, args.input.format);
    const bool gcode_in = in_format == io::Format::gcode;
    std::optional<smooth::Method> method;
    if (!args.method.empty()) {
        method = smooth::method_from_name(args.method);
        if (!method) throw InvalidArgument(fmt::format("--method {}, expected paper or optimal", args.method));
    }
    if (args.fix_ends) args.options.fix_ends = true;
    if (args.free_ends) args.options.fix_ends = false;
    check_not_overwriting_input(args.in, args.out, args.output.in_place);
    const io::Format out_format = io::format_for(args.out, args.output.format, "--to");
    const bool gcode_out = out_format == io::Format::gcode;
    if (gcode_out) args.output.settle_style(args.out);
    const bool controller = args.controller.linuxcnc(gcode_in);
    if (controller && !gcode_in)
        throw InvalidArgument("--planner linuxcnc times G-code programs, expected a G-code input (or --planner scurve)");
    if (controller) args.machine = args.controller.machine(args.metrics.limits);

    const smooth::JobSettings settled = smooth::settle_job(
        {.smooth = args.options,
         .method = method,
         .input = in_format,
         .output = out_format,
         .write = args.output.write,
         .chord = args.output.chord_given() ? std::optional(args.output.write.chord) : std::nullopt,
         .path_control = args.output.linuxcnc_output(args.out),
         .machine = args.machine,
         .metrics = args.metrics,
         .jobs = args.jobs});
    smooth::ProgramOptions popts = settled.program;
    args.output.write = settled.write;
    args.method = smooth::method_name(settled.method);
    const double R = args.options.tolerance;

    report::ReportData visual{"smooth", args.in, args.method, args.metrics.limits, args.metrics.plan,
                              args.options.precision, {}, {}, {}};
    report::PassCollector collector(visual);
    const bool visual_wanted = !args.report.empty() || !args.svg_dir.empty();
    std::vector<smooth::PassOutcome> reports;
    CopiedMoves copied;
    const auto on_copied = [&copied](std::size_t line, const std::string& why) { copied.add(line, why); };
    Progress progress(::isatty(STDERR_FILENO) != 0);
    std::optional<smooth::GcodeJobResult> whole;  // G-code to G-code
    if (gcode_in && gcode_out) {
        smooth::GcodeJob job = smooth::gcode_job(settled);
        job.read = args.input.read;
        job.round_corners = !args.keep_corners;
        job.max_memory = args.max_memory_mib << 20;
        job.read.on_copied = on_copied;
        std::size_t index = 0;
        if (visual_wanted) {
            job.on_pass = [&](const io::Pass& pass, const smooth::PassOutcome& o) {
                add_visual(collector, index++, pass.path, pass.source_line, o, R);
            };
        }
        job.progress = [&progress](std::size_t done, std::uintmax_t bytes, std::uintmax_t total) {
            progress.stream(done, bytes, total);
        };
        whole = smooth::smooth_gcode_file(args.in, args.out, std::move(job));
        progress.stream_end();
        reports = std::move(whole->passes);
    } else {
        InputOptions input = args.input;
        input.read.on_copied = on_copied;
        io::Program program = load(args.in, input);
        std::vector<std::pair<BSpline, std::size_t>> programmed;  // for the report: each pass as read
        if (visual_wanted)
            for (const io::Pass& pass : program.passes) programmed.emplace_back(pass.path, pass.source_line);
        popts.progress = [&progress](std::size_t done, std::size_t total) { progress.update(done, total); };
        try {
            reports = smooth::smooth_program(program, popts);
        } catch (const smooth::PassUnsupported& e) {
            throw smooth::at_pass(args.in, e, program.passes[e.pass()].source_line);
        }
        // Passes of other formats have no lines of their own to copy.
        if (!gcode_in)
            for (io::Pass& pass : program.passes) pass.write_source = false;
        for (std::size_t i = 0; i < programmed.size(); ++i)
            add_visual(collector, i, programmed[i].first, programmed[i].second, reports[i], R);
        if (gcode_in) smooth::check_not_swallowed(args.in, R, reports);  // a program's R in the wrong units
        save(args.out, program, args.output);
    }
    if (!args.report.empty()) report::write_html(args.report, visual);
    if (!args.svg_dir.empty()) report::write_svgs(args.svg_dir, visual);

    const std::optional<smooth::ProgramTime> program_time = whole ? whole->time : std::nullopt;
    const std::size_t corners_rounded = whole ? whole->corners_rounded : 0;
    const bool kept_whole = whole && whole->kept_whole;
    const bool kept_wrapped = whole && whole->kept_wrapped;
    const auto program_json = [&] {
        const smooth::ProgramTime& t = *program_time;
        nlohmann::json j{{"before", t.before.motion}, {"after", t.after.motion}, {"dwell", t.before.dwell},
                         {"segments_before", t.before.segments}, {"segments_after", t.after.segments},
                         {"kept_whole", kept_whole}, {"corners_rounded", corners_rounded},
                         {"motion_lines_before", t.motion_lines_before}, {"motion_lines_after", t.motion_lines_after}};
        if (t.within_band) j["within_band"] = t.within_band->motion;
        return j;
    };
    if (args.json) {
        if (reports.size() == 1) {
            nlohmann::json out = report_json(args.method, R, reports.front(), gcode_in);
            out["planner"] = args.machine ? "linuxcnc" : "scurve";
            if (program_time) out["program_time"] = program_json();
            if (gcode_in) out["copied"] = copied.json();
            std::cout << out.dump(2) << '\n';
            return 0;
        }
        nlohmann::json passes = nlohmann::json::array();
        std::vector<analysis::PathMetrics> before, after;
        int iterations = 0;
        double dev_s = 0, dev_c = 0, dev_p = 0, cpu = 0;
        for (const smooth::PassOutcome& r : reports) {
            passes.push_back(report_json(args.method, R, r, gcode_in));
            before.push_back(r.before);
            after.push_back(r.after);
            iterations += r.result.iterations;
            dev_s = std::max(dev_s, r.result.deviation_sampled);
            dev_c = std::max(dev_c, r.result.deviation_certified);
            dev_p = std::max(dev_p, gcode_in ? r.deviation_programmed : r.result.deviation_certified);
            cpu += r.cpu_seconds;
        }
        nlohmann::json out{{"method", args.method},
                                 {"planner", args.machine ? "linuxcnc" : "scurve"},
                                 {"tolerance", R},
                                 {"iterations", iterations},
                                 {"deviation_sampled", dev_s},
                                 {"deviation_certified", dev_c},
                                 {"deviation_programmed", dev_p},
                                 {"cpu_seconds", cpu},
                                 {"before", metrics_json(analysis::total(before))},
                                 {"after", metrics_json(analysis::total(after))},
                                 {"passes", passes}};
        if (program_time) out["program_time"] = program_json();
        if (gcode_in) out["copied"] = copied.json();
        std::cout << out.dump(2) << '\n';
        return 0;
    }
    fmt::print("{} -> {}: {} pass{} smoothed by the {} method within R = {} mm\n", args.in, args.out,
               reports.size(), reports.size() == 1 ? "" : "es", args.method, R);
    for (std::size_t i = 0; i < reports.size(); ++i) print_pass(i, reports.size(), R, reports[i], gcode_in);
    if (reports.size() > 1) {
        std::vector<analysis::PathMetrics> before, after;
        for (const smooth::PassOutcome& r : reports) {
            before.push_back(r.before);
            after.push_back(r.after);
        }
        const auto b = analysis::total(before);
        const auto a = analysis::total(after);
        fmt::print("total: time {:.6f} -> {:.6f} s (saved {:.6f} s, {:.2f} %)\n", b.time, a.time, b.time - a.time,
                   pct_drop(b.time, a.time));
    }
    if (program_time) {
        const double b = program_time->before.motion, a = program_time->after.motion;
        if (program_time->within_band) {
            // Its own G64 blends beyond R: what it is judged against is the program run within R.
            const double w = program_time->within_band->motion;
            fmt::print("program on LinuxCNC (model, rapids included): {:.6f} s as programmed (its G64 blends beyond "
                       "R), {:.6f} s within R -> {:.6f} s (saved {:.6f} s, {:.2f} % within R){}\n",
                       b, w, a, w - a, pct_drop(w, a),
                       kept_whole ? "; not faster as a whole: written as programmed, within R" : "");
        } else {
            fmt::print("program on LinuxCNC (model, rapids included): {:.6f} -> {:.6f} s (saved {:.6f} s, {:.2f} %){}\n",
                       b, a, b - a, pct_drop(b, a),
                       !kept_whole   ? ""
                       : kept_wrapped ? "; not faster as a whole: written as programmed, passes in G64 P Q within R"
                                      : "; not faster as a whole: written as it was");
        }
    }
    if (program_time) {
        const std::size_t lines_before = program_time->motion_lines_before, lines_after = program_time->motion_lines_after;
        fmt::print("motion lines: {} -> {} ({:.3g} of the input's){}\n", lines_before, lines_after,
                   lines_before > 0 ? static_cast<double>(lines_after) / static_cast<double>(lines_before) : 1.0,
                   corners_rounded > 0 ? fmt::format("; {} corner{} rounded by an arc", corners_rounded,
                                                     corners_rounded == 1 ? "" : "s")
                                       : "");
    }
    for (const auto& [why, g] : copied.by_reason) {
        fmt::print("copied as programmed: {} {}, lines {}-{}\n", g.moves, why, g.first_line, g.last_line);
    }
    return 0;
}

}  // namespace

void register_smooth(CLI::App& app, Action& action) {
    auto args = std::make_shared<SmoothArgs>();
    CLI::App* cmd = app.add_subcommand("smooth", "Lower the curvature of every pass inside its tolerance band, proven");
    cmd->add_option("IN", args->in, "Input file")->required()->check(input_file);
    cmd->add_option("-o,--output", args->out, "Output file (any format tpsmooth writes)")->required()->check(output_file);
    cmd->add_option("--tolerance,-R", args->options.tolerance, "Tolerance band radius R (mm)")
        ->required()
        ->check(positive_finite);
    cmd->add_option("--method", args->method,
                    "paper (Naseath & Red) or optimal; default: optimal for G-code input, paper otherwise")
        ->check(CLI::IsMember({"paper", "optimal"}));
    cmd->add_option("--jobs,-j", args->jobs, "Passes smoothed in parallel (default: all hardware threads)")
        ->check(CLI::Range(1, 4096).description(""));
    cmd->add_option("--max-memory", args->max_memory_mib,
                    "G-code: memory bound in MiB for the passes in flight; a pass that alone would need more "
                    "(4 KiB per move) is an error")
        ->check(CLI::Range(std::size_t{16}, std::size_t{1} << 24).description(""))
        ->capture_default_str();
    cmd->add_option("--alpha", args->options.alpha, "Paper: apex weight of eq. 3.7")
        ->check(CLI::Range(0.0, 1e6).description(""))
        ->capture_default_str();
    cmd->add_option("--accuracy", args->options.accuracy, "Stop within this fraction of R of the band")
        ->check(CLI::Range(1e-9, 1.0).description(""))
        ->capture_default_str();
    cmd->add_option("--max-iterations", args->options.max_iterations, "Iteration limit")
        ->check(CLI::Range(1, 100000000).description(""))
        ->capture_default_str();
    cmd->add_option("--precision", args->options.precision, "Samples per knot span (the paper's precision)")
        ->check(CLI::Range(1, 1000).description(""))
        ->capture_default_str();
    auto* fix = cmd->add_flag("--fix-ends", args->fix_ends, "Keep the first and last control points in place");
    auto* free_ends = cmd->add_flag("--free-ends", args->free_ends, "Let the ends move (optimal method)");
    fix->excludes(free_ends);
    cmd->add_option("--refine", args->options.refine, "Optimal: extra knots per span")
        ->check(CLI::Range(0, 16).description(""))
        ->capture_default_str();
    cmd->add_flag("--fix-tangents", args->options.fix_tangents, "Optimal: keep the end tangents");
    cmd->add_option("--curvature-rounds", args->options.curvature_rounds,
                    "Optimal: rounds of the curvature stage after the energy solve; default 40 for a path read "
                    "from a spline, CSV or DXF file (as bench runs it), 0 (energy stage alone) for G-code programs")
        ->check(CLI::Range(0, 100).description(""));
    cmd->add_option("--curvature-round-steps", args->options.curvature_round_steps,
                    "Optimal: Newton steps per curvature round; 0 centres every round (the default), N > 0 "
                    "takes N steps per round (4: about 1.8x less CPU on the bench, averages up to 9 % higher)")
        ->check(CLI::Range(0, 1000).description(""))
        ->capture_default_str();
    cmd->add_flag("--json", args->json, "Print one JSON object instead of text");
    cmd->add_flag("--keep-corners", args->keep_corners,
                  "G-code: keep the corners between G1 passes for the controller to blend (by default each is "
                  "rounded by the largest tangent arc within R where the controller runs that faster)");
    cmd->add_option("--report", args->report, "Also write a self-contained HTML report (plots) to this file")
        ->check(in_existing_folder);
    cmd->add_option("--svg", args->svg_dir, "Also write the report's plots as SVG files into this folder")
        ->check(in_existing_folder);
    add_input_options(*cmd, args->input);
    add_output_options(*cmd, args->output);
    add_limits_options(*cmd, args->metrics.limits);
    add_plan_options(*cmd, args->metrics.plan);
    add_controller_options(*cmd, args->controller);
    cmd->callback([args, &action] { action = [args] { return run_smooth(*args); }; });
}

}  // namespace tpsmooth::cli
