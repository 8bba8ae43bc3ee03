// tpsmooth smooth IN -o OUT --tolerance R [--method paper|optimal]: every
// pass moved inside its tolerance band to lower its curvature, with a proof
// that it stayed inside, and what that does to machining time.
//
// Decisions:
// - G-code input: default method optimal with fixed ends (joints between
//   passes stay where they were); the band is around the programmed path
//   (smooth/program.hpp). Other inputs keep the paper method as default.
// - Passes (smoothing and planning) run on --jobs threads; results land in
//   pass order, so the output does not depend on the thread count.
// - G-code to G-code streams: passes are read, smoothed and written one by
//   one through a window of at most 16 passes (and --max-memory) in flight,
//   so memory follows the largest pass, not the program; the output is the
//   same as the whole-program path (tested) and still written atomically.
// - Progress on stderr only when stderr is a terminal.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "input.hpp"
#include "limits_options.hpp"
#include "output.hpp"
#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/report/html.hpp"
#include "tpsmooth/smooth/corner_rounding.hpp"
#include "tpsmooth/smooth/optimal.hpp"
#include "tpsmooth/smooth/program.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace tpsmooth::cli {
namespace {

struct SmoothArgs {
    std::string in;
    std::string out;
    InputOptions input;
    OutputOptions output;
    std::string method;  // empty: optimal for G-code input, paper otherwise
    smooth::SmoothOptions options;
    int jobs = 0;
    std::size_t max_memory_mib = 4096;  // --max-memory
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

struct PassReport {
    smooth::SmoothResult result;
    analysis::PathMetrics before;
    analysis::PathMetrics after;
    double cpu_seconds = 0.0;  // wall time of this pass's smoothing on its thread
    std::optional<smooth::PassOutcome> program;  // G-code input: deviation from the programmed path
    bool copy_source = false;  // kept: its own input lines go out as they came in
    std::size_t first_line = 0, last_line = 0;  // G-code input: the pass's input lines (1-based)
};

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

// The figures of a path with the controller model's time in place of the S-curve planner's.
analysis::PathMetrics with_controller_time(analysis::PathMetrics m, double time) {
    m.time = time;
    m.feedrate_avg = time > 0.0 ? m.length / time : 0.0;
    return m;
}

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
    // the bar and the time left follow the bytes of the file written so far.
    void stream(std::size_t done, std::size_t bytes, std::uintmax_t total_bytes) {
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

nlohmann::json report_json(const std::string& method, double tolerance, const PassReport& r) {
    return {{"method", method},
            {"tolerance", tolerance},
            {"iterations", r.result.iterations},
            {"deviation_sampled", r.result.deviation_sampled},
            {"deviation_certified", r.result.deviation_certified},
            {"cpu_seconds", r.cpu_seconds},
            {"reverted", r.result.reverted},
            {"note", r.result.note},
            {"deviation_programmed", r.program ? r.program->deviation_programmed : r.result.deviation_certified},
            {"tolerance_used", r.program ? r.program->tolerance_used : tolerance},
            {"unchanged", r.program ? r.program->unchanged : false},
            {"lines", nlohmann::json::array({r.first_line, r.last_line})},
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
    if (r.program) {
        const smooth::PassOutcome& o = *r.program;
        fmt::print("{}deviation from the programmed path {:.6g} mm (certified; interpolation alone {:.6g} mm){}\n",
                   std::string(name.size(), ' '), o.deviation_programmed, o.interpolation_deviation,
                   o.allowance > 0 ? fmt::format(", {:.6g} mm of R kept for the G1 chord, the controller's blending "
                                                 "and arc errors", o.allowance) : "");
        if (!o.note.empty()) fmt::print("{}{}\n", std::string(name.size(), ' '), o.note);
    }
}

// Smooths one pass and measures it before and after (on a worker thread).
PassReport process_pass(const io::Pass& pass, std::size_t index, const smooth::ProgramOptions& popts,
                        const SmoothArgs& args, bool gcode_in) {
    const auto t0 = std::chrono::steady_clock::now();
    smooth::PassOutcome outcome = [&] {
        try {
            return smooth::smooth_pass(pass, popts);
        } catch (const Unsupported& e) {
            throw smooth::PassUnsupported(index, e.what());
        }
    }();
    analysis::PathMetrics before = analysis::measure(pass.path, args.metrics);
    // A pass kept claims no change of time.
    analysis::PathMetrics after = outcome.unchanged ? before : analysis::measure(outcome.result.path, args.metrics);
    if (popts.controller) {
        before = with_controller_time(before, outcome.time_programmed);
        after = with_controller_time(after, outcome.time_written);
    }
    const bool copy_source = outcome.copy_source;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    PassReport r{outcome.result, before, after, seconds, std::nullopt, copy_source && gcode_in,
                 pass.source_line, pass.source_line_end};
    if (gcode_in) r.program = std::move(outcome);
    return r;
}

[[noreturn]] void rethrow_with_line(const SmoothArgs& args, const smooth::PassUnsupported& e, std::size_t source_line) {
    const std::string where = source_line ? fmt::format("{}:{}:1", args.in, source_line)
                                          : fmt::format("{}: pass {}", args.in, e.pass() + 1);
    throw Unsupported(where, e.what());
}

void add_visual(report::PassCollector& visual, std::size_t i, const io::Pass& pass, const PassReport& report,
                double tolerance) {
    const smooth::SmoothResult& r = report.result;
    std::string name = pass.source_line ? fmt::format("pass {} (line {})", i + 1, pass.source_line)
                                        : fmt::format("pass {}", i + 1);
    report::PassRow row{i + 1, name, report.before.length, report.before.time, report.after.time,
                        report.before.curvature_avg, report.after.curvature_avg};
    visual.add({std::move(name), pass.path, r.path, tolerance, r.deviation_certified, r.deviation_sampled,
                report.cpu_seconds, r.iterations, r.note, 0},
               std::move(row));
}

// Bytes of memory one pass of `moves` moves may take while it is smoothed
// and planned (interpolant, programmed polyline, smoother's banded systems,
// vlim samples of both plans), generously: the unit of --max-memory.
constexpr std::size_t bytes_per_move = 4096;

// R so wide that it would swallow every pass (a tolerance in the wrong
// units): an error naming the largest pass, before anything is written.
void check_not_swallowed(const SmoothArgs& args, const std::vector<PassReport>& reports) {
    if (reports.empty()) return;
    const PassReport* largest = nullptr;
    for (const PassReport& r : reports) {
        if (!r.program || !r.program->swallowed) return;
        if (!largest || r.before.length > largest->before.length) largest = &r;
    }
    throw InvalidArgument(args.in, fmt::format("tolerance R = {} mm swallows every pass (the longest, lines {}-{}, is {:.6g} "
                                               "mm long), expected R well under a quarter of a pass's extent (-R is in mm)", args.options.tolerance, largest->first_line, largest->last_line,
                                               largest->before.length));
}

// G-code to G-code: the file is read, smoothed and written pass by pass,
// with a bounded window of passes in flight, into the temporary output file.
std::vector<PassReport> smooth_streaming(const SmoothArgs& args, const smooth::ProgramOptions& popts,
                                         report::PassCollector& visual, CopiedMoves& copied,
                                         smooth::HeldBlends& held, std::size_t& corners_rounded) {
    const bool visual_wanted = !args.report.empty() || !args.svg_dir.empty();
    std::ifstream in(args.in, std::ios::binary);
    if (!in) throw IoError(args.in, fmt::format("cannot open ({})", std::strerror(errno)));
    std::error_code ec;
    const std::uintmax_t file_bytes = std::filesystem::file_size(args.in, ec);
    const std::size_t budget = args.max_memory_mib << 20;
    io::ReadOptions read = args.input.read;
    read.on_copied = [&copied](std::size_t line, const std::string& why) { copied.add(line, why); };
    read.max_pass_moves = std::max<std::size_t>(1, budget / bytes_per_move);
    // A line that control flow runs is held until its block ends (1 KiB each, generously).
    read.max_expanded_lines = std::max<std::size_t>(10000, budget / 1024);

    std::vector<PassReport> reports;
    Progress progress(::isatty(STDERR_FILENO) != 0);
    std::size_t read_bytes = 0;
    io::write_file_atomically(args.out, [&](std::ostream& out) {
        io::GcodeItemWriter writer(out, args.output.write);
        // The window does not depend on --jobs: the same output and the same
        // first error for any number of threads.
        smooth::OrderedPipeline pipeline(args.jobs, std::max(16, 2 * args.jobs), budget);
        std::size_t passes = 0;
        const auto smooth_item = [&](io::GcodeItem&& item) {
                if (auto* v = std::get_if<io::VerbatimLine>(&item)) {
                    pipeline.submit({}, [&writer, text = std::move(v->text)] { writer.verbatim(text); });
                    return;
                }
                if (auto* e = std::get_if<io::ExpansionBegin>(&item)) {
                    pipeline.submit({}, [&writer, begin = std::move(*e)] { writer.expansion_begin(begin); });
                    return;
                }
                if (std::holds_alternative<io::ExpansionEnd>(item)) {
                    pipeline.submit({}, [&writer] { writer.expansion_end(); });
                    return;
                }
                auto pass = std::make_shared<io::Pass>(std::move(std::get<io::Pass>(item)));
                if (pass->corner) {  // an arc made here: written as it is
                    pipeline.submit({}, [&writer, pass] { writer.pass(*pass); });
                    return;
                }
                const std::size_t index = passes++;
                auto report = std::make_shared<std::optional<PassReport>>();
                const std::size_t pass_end_bytes = read_bytes;  // where the pass ends in the file
                const std::size_t moves = pass->programmed ? pass->programmed->size() : pass->path.size();
                pipeline.submit(
                    [&, pass, report, index] {
                        try {
                            *report = process_pass(*pass, index, popts, args, true);
                        } catch (const smooth::PassUnsupported& e) {
                            rethrow_with_line(args, e, pass->source_line);
                        }
                    },
                    [&, pass, report, index, pass_end_bytes] {
                        PassReport& r = **report;
                        if (pass->cut_short && r.program && r.program->unchanged) {
                            r.program->unchanged = false;  // its lines are replaced by its moves to the arc
                            r.program->note = "cut short at the corner rounded after it; " + r.program->note;
                        }
                        if (visual_wanted) add_visual(visual, index, *pass, r, args.options.tolerance);
                        pass->path = r.result.path;
                        pass->write_source = r.copy_source;
                        pass->source_blend = r.program ? r.program->source_blend : std::nullopt;
                        writer.pass(*pass);
                        // Written (and collected for the report): only its figures are
                        // kept (a two-point placeholder path).
                        r.result.path = BSpline::line(Vec3::Zero(), Vec3::UnitX());
                        reports.push_back(std::move(r));
                        progress.stream(reports.size(), pass_end_bytes, file_bytes);
                    },
                    moves * bytes_per_move);
        };
        // Corners between G1 passes rounded by an arc where the model runs it
        // faster (a LinuxCNC model judges: G-code to G-code always has one).
        std::optional<smooth::CornerRounder> corners;
        if (!args.keep_corners && popts.controller) {
            corners.emplace(smooth::CornerOptions{.tolerance = args.options.tolerance, .blend = popts.blend,
                                                  .path_control = popts.path_control, .machine = *popts.controller},
                            smooth_item);
        }
        io::read_gcode(
            in, args.in, read,
            [&](io::GcodeItem&& item) {
                // The blends tried for the program held whole are the input's own moves'.
                if (const auto* p = std::get_if<io::Pass>(&item)) held.add(p->moves);
                if (corners) corners->push(std::move(item));
                else smooth_item(std::move(item));
            },
            [&](std::size_t bytes) { read_bytes = bytes; });
        if (corners) corners->finish();
        corners_rounded = corners ? corners->rounded() : 0;
        pipeline.finish();
        check_not_swallowed(args, reports);
        writer.finish();
        progress.stream_end();
    });
    return reports;
}

// Programs with up to this many moves in passes also try every pass in one
// G64 P Q: each such variant costs two reads of the program (about 1 s for
// 10^6 lines).
constexpr std::size_t max_moves_for_one_blend = 200'000;

// The input with every pass kept as programmed and run within R, once for
// each of `variants` (one read): each pass wrapped as its smoothing found a
// kept copy would be (PassOutcome::kept_blend) for std::nullopt, all in the
// one G64 P Q given otherwise. What the output must beat. `reports` are the
// passes' in program order.
std::vector<std::string> kept_within_band(const SmoothArgs& args, const std::vector<PassReport>& reports,
                                          const std::vector<std::optional<feed::BlendTolerance>>& variants) {
    std::vector<std::ostringstream> outs(variants.size());
    std::vector<io::GcodeItemWriter> writers;
    writers.reserve(variants.size());
    for (std::ostringstream& out : outs) writers.emplace_back(out, args.output.write);
    std::ifstream in(args.in, std::ios::binary);
    if (!in) throw IoError(args.in, fmt::format("cannot open ({})", std::strerror(errno)));
    io::ReadOptions read = args.input.read;
    read.max_pass_moves = 0;
    std::size_t index = 0;
    io::read_gcode(in, args.in, read, [&](io::GcodeItem&& item) {
        for (std::size_t k = 0; k < variants.size(); ++k) {
            io::GcodeItemWriter& writer = writers[k];
            if (auto* v = std::get_if<io::VerbatimLine>(&item)) {
                writer.verbatim(v->text);
            } else if (auto* e = std::get_if<io::ExpansionBegin>(&item)) {
                writer.expansion_begin(*e);
            } else if (std::holds_alternative<io::ExpansionEnd>(item)) {
                writer.expansion_end();
            } else {
                io::Pass& pass = std::get<io::Pass>(item);
                const PassReport& r = reports.at(index);
                pass.write_source = true;
                pass.source_blend = variants[k] ? variants[k] : r.program ? r.program->kept_blend : std::nullopt;
                writer.pass(pass);
            }
        }
        if (std::holds_alternative<io::Pass>(item)) ++index;
    });
    std::vector<std::string> texts;
    for (std::size_t k = 0; k < variants.size(); ++k) {
        writers[k].finish();
        texts.push_back(outs[k].str());
    }
    return texts;
}

int run_smooth(SmoothArgs& args) {
    const io::Format in_format = io::format_for(args.in, args.input.format);
    const bool gcode_in = in_format == io::Format::gcode;
    if (args.method.empty()) args.method = gcode_in ? "optimal" : "paper";
    const auto method = smooth::method_from_name(args.method);
    if (!method) throw InvalidArgument(fmt::format("--method {}, expected paper or optimal", args.method));
    if (args.fix_ends) args.options.fix_ends = true;
    if (args.free_ends) args.options.fix_ends = false;
    // Outside G-code, each method keeps its own default for the ends.
    if (!gcode_in && !args.options.fix_ends) args.options.fix_ends = *method == smooth::Method::optimal;
    // Outside G-code (a spline, CSV or DXF path) the optimal method runs its
    // curvature stage, as `bench` does, so that smooth reproduces a bench
    // row (the energy stage alone leaves case 4 at R = 0.125 17 % *above*
    // its input's average curvature: 0.4316 /mm, the bench row 0.2785);
    // G-code programs take the energy stage alone (smooth_pass).
    if (!gcode_in && !args.options.curvature_rounds)
        args.options.curvature_rounds = smooth::OptimalOptions{}.curvature_rounds;
    args.metrics.precision = args.options.precision;
    check_not_overwriting_input(args.in, args.out, args.output.in_place);

    smooth::ProgramOptions popts;
    popts.method = *method;
    popts.smooth = args.options;
    popts.jobs = args.jobs;
    const bool gcode_out = io::format_for(args.out, args.output.format, "--to") == io::Format::gcode;
    const double R = args.options.tolerance;
    if (gcode_out) {
        io::WriteOptions& w = args.output.write;
        if (gcode_in) {  // a program with CR LF line ends keeps them
            std::ifstream first(args.in, std::ios::binary);
            std::string line;
            std::getline(first, line);
            w.crlf = !line.empty() && line.back() == '\r';
        }
        // A tenth of R for the G1 drawing and a tenth for the controller's
        // blending of its joints: longer segments run faster on LinuxCNC
        // (a noisy contour at R = 0.05: 2.33 s at 0.001 mm each, 2.22 s at 0.004).
        if (!args.output.chord_given()) w.chord = std::max(io::min_chord, R / 10.0);
        args.output.settle_style(args.out);
        popts.path_control = args.output.linuxcnc_output(args.out);
        popts.chord = w.chord;
        popts.chord_everywhere = w.gcode_style == io::GcodeStyle::g1 || w.gcode_style == io::GcodeStyle::automatic ||
                                 w.gcode_style == io::GcodeStyle::arcs;
        if (gcode_in && popts.path_control) w.blend = popts.blend = std::max(io::min_chord, R / 10.0);
    }
    const bool controller = args.controller.linuxcnc(gcode_in);
    if (controller && !gcode_in)
        throw InvalidArgument("--planner linuxcnc times G-code programs, expected a G-code input (or --planner scurve)");
    if (controller) args.machine = args.controller.machine(args.metrics.limits);
    if (gcode_in && gcode_out) {
        popts.controller = args.machine;
        popts.style = args.output.write.gcode_style;
        if (args.machine) args.output.write.servo_period = popts.servo_period = args.machine->servo_period;
    }
    report::ReportData visual{"smooth", args.in, args.method, args.metrics.limits, args.metrics.plan,
                              args.options.precision, {}, {}, {}};
    report::PassCollector collector(visual);
    std::vector<PassReport> reports;
    CopiedMoves copied;
    smooth::HeldBlends held_blends(args.options.tolerance, max_moves_for_one_blend);  // G-code to G-code
    std::size_t corners_rounded = 0;
    if (gcode_in && gcode_out) {
        reports = smooth_streaming(args, popts, collector, copied, held_blends, corners_rounded);
    } else {
        InputOptions input = args.input;
        input.read.on_copied = [&copied](std::size_t line, const std::string& why) { copied.add(line, why); };
        io::Program program = load(args.in, input);
        const std::size_t n = program.passes.size();
        std::vector<std::optional<PassReport>> slots(n);
        Progress progress(::isatty(STDERR_FILENO) != 0);
        std::mutex progress_mutex;
        std::size_t done = 0;
        try {
            smooth::parallel_for(n, args.jobs, [&](std::size_t i) {
                slots[i] = process_pass(program.passes[i], i, popts, args, gcode_in);
                const std::lock_guard lock(progress_mutex);
                progress.update(++done, n);
            });
        } catch (const smooth::PassUnsupported& e) {
            rethrow_with_line(args, e, program.passes[e.pass()].source_line);
        }
        reports.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            if (!args.report.empty() || !args.svg_dir.empty())
                add_visual(collector, i, program.passes[i], *slots[i], args.options.tolerance);
            program.passes[i].path = slots[i]->result.path;
            program.passes[i].write_source = slots[i]->copy_source;
            program.passes[i].source_blend = slots[i]->program ? slots[i]->program->source_blend : std::nullopt;
            reports.push_back(std::move(*slots[i]));
        }
        check_not_swallowed(args, reports);
        save(args.out, program, args.output);
    }
    if (!args.report.empty()) report::write_html(args.report, visual);
    if (!args.svg_dir.empty()) report::write_svgs(args.svg_dir, visual);

    // The whole program, rapids and the moves outside passes included, as the controller runs it.
    std::optional<std::pair<feed::ControllerTime, feed::ControllerTime>> program_times;
    std::optional<feed::ControllerTime> within_band;  // the input run within R, where its own modes leave R
    bool kept_whole = false;
    bool kept_wrapped = false;  // kept whole, its passes in G64 P Q within R (faster than its own modes)
    std::size_t lines_before = 0, lines_after = 0;  // lines that move the machine, input and output
    if (args.machine && gcode_out) {
        io::ReadOptions read = args.input.read;
        read.max_pass_moves = 0;
        const feed::ControllerTime before = program_time(args.in, read, *args.machine, &lines_before);
        feed::ControllerTime after;
        try {
            after = program_time(args.out, read, *args.machine, &lines_after);
        } catch (const Error&) {
            // An output tpsmooth cannot read back is not left behind.
            std::error_code ignored;
            std::filesystem::remove(args.out, ignored);
            throw;
        }
        program_times.emplace(before, after);
        // Never worse: passes judged one by one can still slow the whole (the
        // joints to the moves around them blend tighter). The output must
        // beat the program as programmed, run within R: the input itself
        // where every pass's own mode stays within R, and the input with its
        // passes run as kept passes are (PassOutcome::kept_blend: within R,
        // G64 P Q where that is faster). A program the model runs no faster
        // is written as the faster of those two.
        bool own_modes = true;
        for (const PassReport& r : reports) own_modes = own_modes && !(r.program && !r.program->own_mode_in_band);
        auto& [b, a] = *program_times;
        // The held program: each pass in its own kept wrap, or all in one
        // G64 P Q (moves merged across the passes' joints), the fastest.
        std::optional<std::string> kept_text;
        std::size_t held_lines = 0;  // motion lines of kept_text
        std::optional<feed::ControllerTime> held;
        std::optional<feed::BlendTolerance> held_every;
        if (gcode_in) {
            std::vector<std::optional<feed::BlendTolerance>> candidates{std::nullopt};
            if (popts.path_control)
                for (const feed::BlendTolerance& every : held_blends.candidates()) candidates.push_back(every);
            std::vector<std::string> texts = kept_within_band(args, reports, candidates);
            for (std::size_t k = 0; k < candidates.size(); ++k) {
                std::size_t lines = 0;
                const feed::ControllerTime t = program_text_time(texts[k], args.in, read, *args.machine, &lines);
                if (!held || t.motion < held->motion * (1.0 - 1e-4))
                    held = t, held_every = candidates[k], kept_text = std::move(texts[k]), held_lines = lines;
                texts[k].clear();
                texts[k].shrink_to_fit();
            }
        }
        if (!own_modes) within_band = held;
        // Over the input itself only by more than the model tells apart on
        // G5 (02_arcs_g5 held at R 0.01: 0.01 % faster in the model, 0.05 %
        // slower on LinuxCNC).
        const bool held_wins = held && (!own_modes ? true : held->motion < b.motion * (1.0 - 1e-3));
        const feed::ControllerTime& baseline = held_wins ? *held : b;
        if (gcode_in && !(a.motion < baseline.motion * (1.0 - 1e-4))) {
            io::write_file_atomically(args.out, [&](std::ostream& out) {
                if (held_wins) {
                    out << *kept_text;
                    return;
                }
                std::ifstream in(args.in, std::ios::binary);
                if (!in) throw IoError(args.in, fmt::format("cannot open ({})", std::strerror(errno)));
                out << in.rdbuf();
            });
            a = baseline;
            lines_after = held_wins ? held_lines : lines_before;
            kept_whole = true;
            corners_rounded = 0;
            kept_wrapped = held_wins && own_modes;
            for (PassReport& r : reports) {
                r.after = r.before;
                if (r.program) {
                    r.program->unchanged = true;
                    r.program->note = "kept: the whole program is not faster on LinuxCNC";
                    const std::optional<feed::BlendTolerance> wrap = held_every ? held_every : r.program->kept_blend;
                    if (held_wins && wrap) r.program->note += fmt::format(" (run within G64 P{:.6g} Q{:.6g})", wrap->p, wrap->q);
                }
            }
        }
    }
    const auto program_json = [&] {
        const auto& [b, a] = *program_times;
        nlohmann::json j{{"before", b.motion}, {"after", a.motion}, {"dwell", b.dwell},
                         {"segments_before", b.segments}, {"segments_after", a.segments},
                         {"kept_whole", kept_whole}, {"corners_rounded", corners_rounded},
                         {"motion_lines_before", lines_before}, {"motion_lines_after", lines_after}};
        if (within_band) j["within_band"] = within_band->motion;
        return j;
    };
    if (args.json) {
        if (reports.size() == 1) {
            nlohmann::json out = report_json(args.method, R, reports.front());
            out["planner"] = args.machine ? "linuxcnc" : "scurve";
            if (program_times) out["program_time"] = program_json();
            if (gcode_in) out["copied"] = copied.json();
            std::cout << out.dump(2) << '\n';
            return 0;
        }
        nlohmann::json passes = nlohmann::json::array();
        std::vector<analysis::PathMetrics> before, after;
        int iterations = 0;
        double dev_s = 0, dev_c = 0, dev_p = 0, cpu = 0;
        for (const PassReport& r : reports) {
            passes.push_back(report_json(args.method, R, r));
            before.push_back(r.before);
            after.push_back(r.after);
            iterations += r.result.iterations;
            dev_s = std::max(dev_s, r.result.deviation_sampled);
            dev_c = std::max(dev_c, r.result.deviation_certified);
            dev_p = std::max(dev_p, r.program ? r.program->deviation_programmed : r.result.deviation_certified);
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
        if (program_times) out["program_time"] = program_json();
        if (gcode_in) out["copied"] = copied.json();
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
    if (program_times) {
        const auto& [b, a] = *program_times;
        if (within_band) {
            // Its own G64 blends beyond R: what it is judged against is the program run within R.
            const double w = within_band->motion;
            fmt::print("program on LinuxCNC (model, rapids included): {:.6f} s as programmed (its G64 blends beyond "
                       "R), {:.6f} s within R -> {:.6f} s (saved {:.6f} s, {:.2f} % within R){}\n",
                       b.motion, w, a.motion, w - a.motion, pct_drop(w, a.motion),
                       kept_whole ? "; not faster as a whole: written as programmed, within R" : "");
        } else {
            fmt::print("program on LinuxCNC (model, rapids included): {:.6f} -> {:.6f} s (saved {:.6f} s, {:.2f} %){}\n",
                       b.motion, a.motion, b.motion - a.motion, pct_drop(b.motion, a.motion),
                       !kept_whole   ? ""
                       : kept_wrapped ? "; not faster as a whole: written as programmed, passes in G64 P Q within R"
                                      : "; not faster as a whole: written as it was");
        }
    }
    if (program_times) {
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
