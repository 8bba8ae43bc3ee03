#pragma once
// A smoothing job from start to end: the defaults of a request decided in
// one place (settle_job), and a G-code program smoothed file to file,
// streamed (smooth_gcode_file). Other inputs and outputs go through
// smooth_program (program.hpp) with the same settled options.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/io/format.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/program.hpp"

namespace tpsmooth::smooth {

// What the user asks; what is left unset is settled by settle_job.
struct JobRequest {
    SmoothOptions smooth;          // smooth.tolerance = R (mm)
    std::optional<Method> method;  // unset: optimal for G-code input, paper otherwise
    io::Format input = io::Format::gcode;
    io::Format output = io::Format::gcode;
    // G-code output: the writer's options; chord unset: R/10 (at least io::min_chord).
    io::WriteOptions write;
    std::optional<double> chord;
    bool path_control = true;              // the output may carry LinuxCNC's G64 P Q
    std::optional<feed::Machine> machine;  // the controller model: judges the passes of G-code to G-code
    analysis::MetricsOptions metrics;      // its precision is smooth.precision
    int jobs = 0;
};

struct JobSettings {
    Method method = Method::optimal;
    ProgramOptions program;  // metrics set: every pass is measured
    io::WriteOptions write;
};

// The defaults, decided here only:
// - G-code input: the optimal method, ends fixed (joints between passes stay
//   put), the energy stage alone (curvature_rounds 0); other inputs: the
//   paper method, each method's own ends, the optimal method's curvature
//   stage (as `bench` runs it).
// - G-code output: a tenth of R for the chord of the G1 or arc drawing and,
//   from G-code with path control, a tenth for the controller's blending of
//   its joints (G64 P): longer segments run faster on LinuxCNC.
// - A controller model judges the passes of G-code to G-code only.
JobSettings settle_job(const JobRequest& request);

// A G-code program smoothed file to file.
struct GcodeJob {
    ProgramOptions program;  // settled; program.metrics must be set
    io::ReadOptions read;
    io::WriteOptions write;  // crlf follows the input's first line
    // Round the corners between G1 passes by an arc where the controller
    // runs that faster (needs program.controller).
    bool round_corners = true;
    std::size_t max_memory = std::size_t{4096} << 20;  // bytes of the passes in flight
    // Each smoothed pass, in program order, on the caller's thread: as read
    // (`as_read.path` the programmed path) and its outcome (result.path the new one).
    std::function<void(const io::Pass& as_read, const PassOutcome& outcome)> on_pass;
    // After each pass: passes done, bytes of the input read, the input's size.
    std::function<void(std::size_t passes, std::uintmax_t bytes, std::uintmax_t file_bytes)> progress;
};

// A job with the settled program and writer options (the rest at its defaults).
GcodeJob gcode_job(const JobSettings& settings);

// The whole program, rapids and moves outside passes included, on the
// controller model.
struct ProgramTime {
    feed::ControllerTime before, after;
    // The input run within R, where its own modes blend beyond R: what the
    // output is judged against then.
    std::optional<feed::ControllerTime> within_band;
    std::size_t motion_lines_before = 0, motion_lines_after = 0;  // lines that move the machine
};

struct GcodeJobResult {
    std::vector<PassOutcome> passes;  // in program order; result.path dropped (a two-point placeholder)
    std::optional<ProgramTime> time;  // with program.controller
    std::size_t corners_rounded = 0;
    bool kept_whole = false;    // not faster as a whole: the input written as programmed
    bool kept_wrapped = false;  // ... with its passes in G64 P Q within R (faster than its own modes)
};

// Reads, smooths and writes `input` to `output` pass by pass, through a
// window of at most 16 passes (and job.max_memory) in flight: memory follows
// the largest pass, not the program, and the output does not depend on the
// number of threads. The output is written atomically; with a controller it
// is never slower than the input run within R (otherwise the input, or the
// input held within R, is written instead). Throws ParseError, IoError,
// Unsupported (at the pass's line) and InvalidArgument (R swallows every
// pass); nothing is left at `output` then.
GcodeJobResult smooth_gcode_file(const std::string& input, const std::string& output, GcodeJob job);

}  // namespace tpsmooth::smooth
