#pragma once
// Smoothing a whole program: every feed pass inside a band around the path
// as programmed (G1 polyline, arcs, G5), passes in parallel, the same result
// for any number of threads.

#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/io/format.hpp"
#include "tpsmooth/io/program.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace tpsmooth::smooth {

// What of R a rewritten pass spends by default on the chord of its drawing
// and on the controller's blending of its joints: a tenth each (at least
// io::min_chord), because longer segments run faster on LinuxCNC.
double default_allowance(double tolerance);

struct ProgramOptions {
    Method method = Method::optimal;  // keeps end points: joints between passes stay put
    SmoothOptions smooth;             // smooth.tolerance = R (mm); fix_ends defaults to true here
    // Chord error (mm) of the G1 polylines or arcs the writer will make of a
    // smoothed spline; it counts against R for every pass so drawn: non-planar
    // passes always, planar ones too when `chord_everywhere` (--gcode-style
    // auto, g1 or arcs).
    // 0: default_allowance(R).
    double chord = 0.0;
    bool chord_everywhere = false;
    // Whether planar passes not drawn within the chord are written as G-code
    // curves (G5, G5.1, G5.2), whose control points the writer rounds within
    // a twentieth of the chord (io::WriteOptions::chord): that counts against
    // R too. false: the output keeps the spline exactly (JSON, CSV, DXF).
    bool curves_rounded = true;
    // The controller's corner blending (G64 P) the writer allows around a
    // rewritten pass (io::WriteOptions::blend), mm: it counts against R too.
    double blend = 0.0;
    // Whether the writer may put LinuxCNC's path-control words (G64 P Q)
    // around a pass, rewritten or kept; false: every pass runs in the
    // program's own mode (a controller other than LinuxCNC).
    bool path_control = true;
    // The controller that judges (G-code output): a pass is replaced only
    // when this model of its planner runs the written moves (`style`, `chord`,
    // `blend`) faster than the pass as programmed; otherwise it keeps its own
    // lines (io::Pass::write_source). std::nullopt: every pass in the band is replaced.
    std::optional<feed::Machine> controller;
    io::GcodeStyle style = io::GcodeStyle::automatic;
    double servo_period = 0.0;  // io::WriteOptions::servo_period of the writer
    // When set, each pass is measured as programmed and as written
    // (PassOutcome::before/after; times are the controller's when it judges).
    std::optional<analysis::MetricsOptions> metrics;
    int jobs = 0;  // threads; 0: std::thread::hardware_concurrency()
    // Called after each pass (done, total), from any thread, one call at a time.
    std::function<void(std::size_t, std::size_t)> progress;
};

struct PassOutcome {
    SmoothResult result;                   // result.path is what the pass now holds
    double interpolation_deviation = 0.0;  // certified |path - programmed| as read, mm
    // Certified bound of the distance from the new path to the programmed
    // path, mm (includes pass.programmed_error; excludes the writer's chord).
    double deviation_programmed = 0.0;
    double allowance = 0.0;       // chord (or curve rounding) + blend + programmed_error spent before smoothing, mm
    double tolerance_used = 0.0;  // R handed to the smoother, mm (0 when unchanged)
    bool unchanged = false;       // kept: no tolerance left, or not faster on the controller
    bool copy_source = false;     // unchanged: write the pass's own input lines
    // Written as G2/G3 arcs (io::Pass::draw_arcs): with a controller and the
    // automatic style, the model runs them faster than the G1 drawing.
    bool draw_arcs = false;
    // Drawn within this chord (mm) instead of the output's: a coarser one
    // that keeps the pass within the moves it has as programmed (the
    // smoothing left room for it). io::Pass::draw_chord.
    std::optional<double> draw_chord = {};
    // With copy_source and a controller: run them in G64 P Q with these
    // tolerances, because the program's own blending would leave R or runs
    // slower (io::Pass::source_blend).
    std::optional<feed::BlendTolerance> source_blend = {};
    bool own_mode_in_band = true;  // the program's own blending for the pass stays within R
    bool swallowed = false;        // kept: R is not small against the pass's extent
    // The blend and merge tolerance (mm) the pass's own lines are run with
    // when kept, G64 P Q around them; std::nullopt: its own mode. Set with a
    // controller, whether the pass is kept or not.
    std::optional<feed::BlendTolerance> kept_blend = std::nullopt;
    double time_programmed = 0.0;  // controller model's time of the pass as programmed, s (with `controller`)
    double time_written = 0.0;     // ... of what is written, s
    std::string note = {};        // why the tolerance was reduced or the pass kept
    // Written as the shortest polyline in the band (result.path of degree 1):
    // what its proof needs for its vertices to move again where it meets
    // another such pass (pull_joint).
    struct Polyline {
        double band = 0.0;           // mm
        std::vector<Vec3> points;    // its vertices before those on a line are dropped
        std::vector<Vec3> homes;     // the programmed vertex each follows
        std::vector<double> params;  // and that vertex's parameter on the pass
        std::vector<double> merged;  // each segment's merge deviation, mm
        // On a pass written otherwise (kept as programmed, or smoothed) that
        // the polyline runs nearly as fast as: written as the polyline once a
        // joint is pulled and it then runs no slower.
        bool standby = false;
    };
    std::optional<Polyline> polyline = std::nullopt;
    // With ProgramOptions::metrics: the pass as programmed and as written (a
    // kept pass claims no change).
    analysis::PathMetrics before = {}, after = {};
    double cpu_seconds = 0.0;                   // wall time of the pass's smoothing and measuring
    std::size_t first_line = 0, last_line = 0;  // the pass's input lines (G-code, 1-based)
};

// A pass the method cannot take; pass() is its index in Program::passes.
class PassUnsupported : public Unsupported {
public:
    PassUnsupported(std::size_t pass, const std::string& message);
    std::size_t pass() const { return pass_; }

private:
    std::size_t pass_;
};

// The error of a pass the method cannot take, placed at the pass's first
// line in `input` ("FILE:LINE:1"), or by its number when it has none.
Unsupported at_pass(const std::string& input, const PassUnsupported& e, std::size_t source_line);

// Runs fn(i) for every i in [0, n) on up to `jobs` threads (0: hardware
// threads). When calls throw, the exception of the lowest i is rethrown after
// every thread has stopped.
void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn);

// Tasks through a bounded window, for streaming: each task's `work` runs on
// one of `jobs` threads (jobs <= 1: at once, on the caller's thread) and its
// `then` on the caller's thread, in submission order. A task without work (a
// verbatim line) is passed on as soon as every task before it is. At most
// `window` tasks with work, of at most `budget` bytes together (their own
// estimates; one task alone may exceed it), are in flight: submit() runs the
// oldest task's `then` (waiting for its work) until the new one fits. The
// window does not depend on `jobs`, so neither does anything the `then`s do
// nor which error is thrown first. An exception from a work or a then is
// rethrown from submit()/finish() at that task's turn.
class OrderedPipeline {
public:
    OrderedPipeline(int jobs, std::size_t window, std::size_t budget);
    ~OrderedPipeline();  // drops what is still queued, waits for running work
    OrderedPipeline(const OrderedPipeline&) = delete;
    OrderedPipeline& operator=(const OrderedPipeline&) = delete;

    void submit(std::function<void()> work, std::function<void()> then, std::size_t bytes = 0);
    // Runs every remaining task's then, in order.
    void finish();

private:
    struct Task;
    struct Shared;
    void pop_front();
    void pass_on_ready();
    std::shared_ptr<Shared> shared_;
    std::vector<std::thread> threads_;
    std::deque<std::shared_ptr<Task>> order_;
    std::size_t window_, budget_;
    std::size_t in_flight_ = 0, bytes_ = 0;
};

// The G64 P Q pairs tried for running passes as programmed within R, one
// pair for all the passes, added in program order (canon may merge moves
// across their joints): for each share of R that moves may be merged within
// (Q), the largest P that leaves the bound of feed::blended_deviation_bound
// inside R. None once more than `max_moves` were added (each pair costs the
// caller a run of the whole program).
class HeldBlends {
public:
    HeldBlends(double tolerance, std::size_t max_moves);
    void add(std::span<const feed::Move> moves);
    std::vector<feed::BlendTolerance> candidates() const;

private:
    double tolerance_;
    std::size_t max_moves_, moves_ = 0;
    std::vector<feed::MergeDeviation> merged_;  // one per share
};

// Smooths one pass (see smooth_program) and, with options.metrics, measures
// it; `pass` is not modified. Every way of smoothing a program runs its
// passes through this function.
PassOutcome smooth_pass(const io::Pass& pass, const ProgramOptions& options);

// Where pass `a` ends and pass `b` begins at the same point, both written as
// polylines in the band (PassOutcome::polyline) with nothing between
// them, pulls both again as one polyline through that joint, its outer ends
// fixed (the corner between two passes cut inside R, as LinuxCNC's widest
// blend would), and measures both again. Taken (true) where the two then run
// faster together on the controller model.
// Axes constant over both passes stay.
bool pull_joint(const io::Pass& pass_a, PassOutcome& a, const io::Pass& pass_b, PassOutcome& b,
                const ProgramOptions& options);

// Throws InvalidArgument naming `input` when R swallows every pass (a
// tolerance in the wrong units), before anything is written. Needs the
// outcomes' `before` lengths (ProgramOptions::metrics).
void check_not_swallowed(const std::string& input, double tolerance, std::span<const PassOutcome> passes);


// Smooths every pass of `program` in place (paths replaced, everything else
// untouched) and returns one outcome per pass, in pass order. The band is
// around the programmed path: when the first result is not proven within R
// of it, the pass is smoothed again with R reduced by the interpolation's own
// deviation from the programmed polyline (triangle inequality); when nothing
// is left, the pass keeps its moves as programmed (Pass::programmed). Throws PassUnsupported (lowest pass index first)
// and Error for a bad tolerance.
std::vector<PassOutcome> smooth_program(io::Program& program, const ProgramOptions& options);

}  // namespace tpsmooth::smooth
