#pragma once
// Smoothing a whole program: every feed pass inside a band around the path
// as programmed (G1 polyline, arcs, G5), passes in parallel, the same result
// for any number of threads.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "tpsmooth/error.hpp"
#include "tpsmooth/io/program.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace tpsmooth::smooth {

struct ProgramOptions {
    Method method = Method::optimal;  // keeps end points: joints between passes stay put
    SmoothOptions smooth;             // smooth.tolerance = R (mm); fix_ends defaults to true here
    // Chord error (mm) of the G1 polylines the writer will make of a smoothed
    // spline; it counts against R for every pass written as G1: non-planar
    // passes always, planar ones too when `chord_everywhere` (--gcode-style g1).
    double chord = 0.0;
    bool chord_everywhere = false;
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
    double allowance = 0.0;       // chord + programmed_error spent before smoothing, mm
    double tolerance_used = 0.0;  // R handed to the smoother, mm (0 when unchanged)
    bool unchanged = false;       // no tolerance left: the pass keeps its programmed moves
    std::string note;             // why the tolerance was reduced or the pass kept
};

// A pass the method cannot take; pass() is its index in Program::passes.
class PassUnsupported : public Unsupported {
public:
    PassUnsupported(std::size_t pass, const std::string& message);
    std::size_t pass() const { return pass_; }

private:
    std::size_t pass_;
};

// Runs fn(i) for every i in [0, n) on up to `jobs` threads (0: hardware
// threads). When calls throw, the exception of the lowest i is rethrown after
// every thread has stopped.
void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn);

// Smooths one pass (see smooth_program); `pass` is not modified.
PassOutcome smooth_pass(const io::Pass& pass, const ProgramOptions& options);

// Smooths every pass of `program` in place (paths replaced, everything else
// untouched) and returns one outcome per pass, in pass order. The band is
// around the programmed path: when the first result is not proven within R
// of it, the pass is smoothed again with R reduced by the interpolation's own
// deviation from the programmed polyline (triangle inequality); when nothing
// is left, the pass keeps its moves as programmed (Pass::programmed). Throws PassUnsupported (lowest pass index first)
// and Error for a bad tolerance.
std::vector<PassOutcome> smooth_program(io::Program& program, const ProgramOptions& options);

}  // namespace tpsmooth::smooth
