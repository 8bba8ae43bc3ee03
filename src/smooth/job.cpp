#include "tpsmooth/smooth/job.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <system_error>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/io/gcode_time.hpp"
#include "tpsmooth/smooth/corner_rounding.hpp"
#include "tpsmooth/smooth/optimal.hpp"

namespace tpsmooth::smooth {

JobSettings settle_job(const JobRequest& request) {
    const bool gcode_in = request.input == io::Format::gcode;
    const bool gcode_out = request.output == io::Format::gcode;
    const double R = request.smooth.tolerance;
    JobSettings s;
    s.method = request.method.value_or(gcode_in ? Method::optimal : Method::paper);
    SmoothOptions smooth = request.smooth;
    // G-code input fixes its ends in smooth_pass; elsewhere each method keeps its own.
    if (!gcode_in && !smooth.fix_ends) smooth.fix_ends = s.method == Method::optimal;
    // A spline, CSV or DXF path runs the curvature stage, as `bench` does, so
    // that smooth reproduces a bench row (the energy stage alone leaves case
    // 4 at R = 0.125 17 % above its input's average curvature); G-code
    // programs take the energy stage alone.
    if (!smooth.curvature_rounds) smooth.curvature_rounds = gcode_in ? 0 : OptimalOptions{}.curvature_rounds;
    s.program.method = s.method;
    s.program.smooth = smooth;
    s.program.jobs = request.jobs;
    s.program.metrics = request.metrics;
    s.program.metrics->precision = smooth.precision;
    s.write = request.write;
    s.program.curves_rounded = gcode_out;
    if (gcode_out) {
        s.write.chord = request.chord.value_or(default_allowance(R));
        s.program.path_control = request.path_control;
        s.program.chord = s.write.chord;
        const io::GcodeStyle style = s.write.gcode_style;
        s.program.chord_everywhere = style == io::GcodeStyle::g1 || style == io::GcodeStyle::automatic ||
                                     style == io::GcodeStyle::arcs;
        if (gcode_in && request.path_control) s.write.blend = s.program.blend = default_allowance(R);
    }
    if (gcode_in && gcode_out) {
        s.program.controller = request.machine;
        s.program.style = s.write.gcode_style;
        if (request.machine) s.write.servo_period = s.program.servo_period = request.machine->servo_period;
    }
    return s;
}

GcodeJob gcode_job(const JobSettings& settings) {
    GcodeJob job;
    job.program = settings.program;
    job.write = settings.write;
    return job;
}

namespace {

// Bytes of memory one pass of `moves` moves may take while it is smoothed
// and planned (interpolant, programmed polyline, smoother's banded systems,
// vlim samples of both plans), generously: the unit of GcodeJob::max_memory.
constexpr std::size_t bytes_per_move = 4096;

// Programs with up to this many moves in passes also try every pass in one
// G64 P Q: each such variant costs two reads of the program (about 1 s for
// 10^6 lines).
constexpr std::size_t max_moves_for_one_blend = 200'000;

bool crlf_lines(const std::string& path) {
    std::ifstream first(path, std::ios::binary);
    std::string line;
    std::getline(first, line);
    return !line.empty() && line.back() == '\r';
}

// The passes read, smoothed and written one by one into the temporary output file.
std::vector<PassOutcome> stream_passes(const std::string& input, std::ostream& out, const GcodeJob& job,
                                       HeldBlends& held, std::size_t& corners_rounded) {
    std::ifstream in(input, std::ios::binary);
    if (!in) throw IoError(input, fmt::format("cannot open ({})", std::strerror(errno)));
    std::error_code ec;
    const std::uintmax_t file_bytes = std::filesystem::file_size(input, ec);
    const std::size_t budget = job.max_memory;
    io::ReadOptions read = job.read;
    read.max_pass_moves = std::max<std::size_t>(1, budget / bytes_per_move);
    // A line that control flow runs is held until its block ends (1 KiB each, generously).
    read.max_expanded_lines = std::max<std::size_t>(10000, budget / 1024);
    const ProgramOptions& popts = job.program;

    std::vector<PassOutcome> outcomes;
    std::size_t read_bytes = 0;
    io::GcodeItemWriter writer(out, job.write);
    // The window does not depend on the threads: the same output and the
    // same first error for any number of them.
    OrderedPipeline pipeline(popts.jobs, std::max(16, 2 * popts.jobs), budget);
    std::size_t passes = 0;
    // The last pass smoothed waits for the next item: where that is a pass
    // meeting it, both drawn as polylines in the band, their joint is pulled
    // (pull_joint) before the first is written.
    struct Waiting {
        std::shared_ptr<io::Pass> pass;
        PassOutcome outcome;
        std::size_t end_bytes = 0;
    };
    std::optional<Waiting> waiting;
    const auto write_waiting = [&] {
        if (!waiting) return;
        io::Pass& pass = *waiting->pass;
        PassOutcome& o = waiting->outcome;
        if (job.on_pass) job.on_pass(pass, o);
        pass.path = o.result.path;
        pass.write_source = o.copy_source;
        pass.draw_arcs = o.draw_arcs;
        pass.draw_chord = o.draw_chord;
        pass.source_blend = o.source_blend;
        writer.pass(pass);
        // Written: only its figures are kept (a two-point placeholder path).
        o.result.path = BSpline::line(Vec3::Zero(), Vec3::UnitX());
        o.polyline.reset();
        outcomes.push_back(std::move(o));
        if (job.progress) job.progress(outcomes.size(), waiting->end_bytes, file_bytes);
        waiting.reset();
    };
    const auto smooth_item = [&](io::GcodeItem&& item) {
        if (auto* v = std::get_if<io::VerbatimLine>(&item)) {
            pipeline.submit({}, [&, text = std::move(v->text), role = v->role] { write_waiting(), writer.verbatim(text, role); });
            return;
        }
        if (auto* e = std::get_if<io::ExpansionBegin>(&item)) {
            pipeline.submit({}, [&, begin = std::move(*e)] { write_waiting(), writer.expansion_begin(begin); });
            return;
        }
        if (std::holds_alternative<io::ExpansionEnd>(item)) {
            pipeline.submit({}, [&] { write_waiting(), writer.expansion_end(); });
            return;
        }
        auto pass = std::make_shared<io::Pass>(std::move(std::get<io::Pass>(item)));
        if (pass->corner) {  // an arc made here: written as it is
            pipeline.submit({}, [&, pass] { write_waiting(), writer.pass(*pass); });
            return;
        }
        const std::size_t index = passes++;
        auto outcome = std::make_shared<std::optional<PassOutcome>>();
        const std::size_t pass_end_bytes = read_bytes;  // where the pass ends in the file
        const std::size_t moves = pass->programmed ? pass->programmed->size() : pass->path.size();
        pipeline.submit(
            [&, pass, outcome, index] {
                try {
                    try {
                        *outcome = smooth_pass(*pass, popts);
                    } catch (const Unsupported& e) {
                        throw PassUnsupported(index, e.what());
                    }
                } catch (const PassUnsupported& e) {
                    throw at_pass(input, e, pass->source_line);
                }
            },
            [&, pass, outcome, pass_end_bytes] {
                PassOutcome& o = **outcome;
                if (pass->cut_short && o.unchanged) {
                    o.unchanged = false;  // its lines are replaced by its moves to the arc
                    o.note = "cut short at the corner rounded after it; " + o.note;
                }
                if (waiting) pull_joint(*waiting->pass, waiting->outcome, *pass, o, popts);
                write_waiting();
                waiting = Waiting{pass, std::move(o), pass_end_bytes};
            },
            moves * bytes_per_move);
    };
    std::optional<CornerRounder> corners;
    if (job.round_corners && popts.controller) {
        corners.emplace(CornerOptions{.tolerance = popts.smooth.tolerance, .blend = popts.blend,
                                      .path_control = popts.path_control, .machine = *popts.controller},
                        smooth_item);
    }
    io::read_gcode(
        in, input, read,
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
    write_waiting();
    check_not_swallowed(input, popts.smooth.tolerance, outcomes);
    writer.finish();
    return outcomes;
}

// The input with every pass kept as programmed and run within R, once for
// each of `variants` (one read): each pass wrapped as its smoothing found a
// kept copy would be (PassOutcome::kept_blend) for std::nullopt, all in the
// one G64 P Q given otherwise. What the output must beat.
std::vector<std::string> kept_within_band(const std::string& input, const GcodeJob& job,
                                          const std::vector<PassOutcome>& outcomes,
                                          const std::vector<std::optional<feed::BlendTolerance>>& variants) {
    std::vector<std::ostringstream> outs(variants.size());
    std::vector<io::GcodeItemWriter> writers;
    writers.reserve(variants.size());
    for (std::ostringstream& out : outs) writers.emplace_back(out, job.write);
    std::ifstream in(input, std::ios::binary);
    if (!in) throw IoError(input, fmt::format("cannot open ({})", std::strerror(errno)));
    io::ReadOptions read = job.read;
    read.max_pass_moves = 0;
    read.on_copied = nullptr;  // told once, by the first read
    std::size_t index = 0;
    io::read_gcode(in, input, read, [&](io::GcodeItem&& item) {
        for (std::size_t k = 0; k < variants.size(); ++k) {
            io::GcodeItemWriter& writer = writers[k];
            if (auto* v = std::get_if<io::VerbatimLine>(&item)) {
                writer.verbatim(v->text, v->role);
            } else if (auto* e = std::get_if<io::ExpansionBegin>(&item)) {
                writer.expansion_begin(*e);
            } else if (std::holds_alternative<io::ExpansionEnd>(item)) {
                writer.expansion_end();
            } else {
                io::Pass& pass = std::get<io::Pass>(item);
                pass.write_source = true;
                pass.source_blend = variants[k] ? variants[k] : outcomes.at(index).kept_blend;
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

// Never worse: passes judged one by one can still slow the whole (the joints
// to the moves around them blend tighter). The output must beat the program
// as programmed, run within R: the input itself where every pass's own mode
// stays within R, and the input with its passes run as kept passes are
// (PassOutcome::kept_blend: within R, G64 P Q where that is faster), or all
// in one G64 P Q. A program the model runs no faster is written as the
// fastest of those.
void judge_whole(const std::string& input, const std::string& output, const GcodeJob& job, const HeldBlends& held_blends,
                 GcodeJobResult& r) {
    const feed::Machine& machine = *job.program.controller;
    io::ReadOptions read = job.read;
    read.max_pass_moves = 0;
    read.on_copied = nullptr;  // told once, by the first read
    ProgramTime t;
    t.before = io::gcode_file_time(input, read, machine, &t.motion_lines_before);
    try {
        t.after = io::gcode_file_time(output, read, machine, &t.motion_lines_after);
    } catch (const Error&) {
        // An output tpsmooth cannot read back is not left behind.
        std::error_code ignored;
        std::filesystem::remove(output, ignored);
        throw;
    }
    bool own_modes = true;
    for (const PassOutcome& o : r.passes) own_modes = own_modes && o.own_mode_in_band;
    std::optional<std::string> kept_text;
    std::size_t held_lines = 0;  // motion lines of kept_text
    std::optional<feed::ControllerTime> held;
    std::optional<feed::BlendTolerance> held_every;
    std::vector<std::optional<feed::BlendTolerance>> candidates{std::nullopt};
    if (job.program.path_control)
        for (const feed::BlendTolerance& every : held_blends.candidates()) candidates.push_back(every);
    std::vector<std::string> texts = kept_within_band(input, job, r.passes, candidates);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
        std::size_t lines = 0;
        const feed::ControllerTime time = io::gcode_text_time(texts[k], input, read, machine, &lines);
        if (!held || time.motion < held->motion * (1.0 - 1e-4))
            held = time, held_every = candidates[k], kept_text = std::move(texts[k]), held_lines = lines;
        texts[k].clear();
        texts[k].shrink_to_fit();
    }
    if (!own_modes) t.within_band = held;
    // Over the input itself only by more than the model tells apart on G5
    // (02_arcs_g5 held at R 0.01: 0.01 % faster in the model, 0.05 % slower on LinuxCNC).
    const bool held_wins = held && (!own_modes || held->motion < t.before.motion * (1.0 - 1e-3));
    const feed::ControllerTime& baseline = held_wins ? *held : t.before;
    if (!(t.after.motion < baseline.motion * (1.0 - 1e-4))) {
        io::write_file_atomically(output, [&](std::ostream& out) {
            if (held_wins) {
                out << *kept_text;
                return;
            }
            std::ifstream in(input, std::ios::binary);
            if (!in) throw IoError(input, fmt::format("cannot open ({})", std::strerror(errno)));
            out << in.rdbuf();
        });
        t.after = baseline;
        t.motion_lines_after = held_wins ? held_lines : t.motion_lines_before;
        r.kept_whole = true;
        r.corners_rounded = 0;
        r.kept_wrapped = held_wins && own_modes;
        for (PassOutcome& o : r.passes) {
            o.after = o.before;
            o.unchanged = true;
            o.note = "kept: the whole program is not faster on LinuxCNC";
            const std::optional<feed::BlendTolerance> wrap = held_every ? held_every : o.kept_blend;
            if (held_wins && wrap) o.note += fmt::format(" (run within G64 P{:.6g} Q{:.6g})", wrap->p, wrap->q);
        }
    }
    r.time = t;
}

}  // namespace

GcodeJobResult smooth_gcode_file(const std::string& input, const std::string& output, GcodeJob job) {
    if (!job.program.metrics) job.program.metrics.emplace();
    job.write.crlf = crlf_lines(input);  // a program with CR LF line ends keeps them
    GcodeJobResult r;
    HeldBlends held(job.program.smooth.tolerance, max_moves_for_one_blend);
    io::write_file_atomically(output, [&](std::ostream& out) {
        r.passes = stream_passes(input, out, job, held, r.corners_rounded);
    });
    if (job.program.controller) judge_whole(input, output, job, held, r);
    return r;
}

}  // namespace tpsmooth::smooth
