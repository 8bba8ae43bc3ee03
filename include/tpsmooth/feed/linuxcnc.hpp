#pragma once
// A model of LinuxCNC 2.9's trajectory planner (src/emc/tp): how long a
// program's moves take on the controller. Trapezoidal (no jerk limit), per
// segment:
//  - the interpreter's canon first merges runs of short G1 moves within G64 Q
//    into one line (its "naive CAM" detector; a G17 arc whose chord is within
//    Q becomes two such moves) and turns each G5/G5.2 into
//    biarcs (4 per control point), each arc a segment of its own;
//  - a segment's speed is at most its requested feed, the machine's maximum
//    along its direction (per axis, and [TRAJ]'s; its acceleration the axes'
//    alone), the arc's centripetal limit
//    sqrt(0.866 a r) and length / (1.02 servo period) (one segment a cycle);
//  - joints: nearly tangent ones (the acceleration step of turning at speed
//    below 10 % of the axes' limit) are run through, the axes' acceleration
//    reduced by that step; corners in G64 get a tangent blend arc within P
//    (or a quarter of the shorter segment when P is 0), at most half of
//    either segment, run at sqrt(0.866 a r_blend), wherever faster than the
//    kink (else a parabolic blend); G61 stops at corners,
//    G61.1 after every move, rapids and feed moves do not blend;
//  - arcs and blends accelerate along the path at half the limit;
//  - look-ahead as LinuxCNC runs it: each move entering the queue walks back
//    up to 50 segments (ARC_BLEND_OPTIMIZATION_DEPTH) so that the machine can
//    stop by the new tail, half of which counts; then a forward pass.
// What is left out: the parabolic blend's overlap in time (taken as a joint
// at half the parabolic blend speed), the servo period's rounding per
// segment, spindle-synchronised motion and feed override.

#include <memory>
#include <span>

#include "tpsmooth/feed/move.hpp"

namespace tpsmooth::feed {

// The limits LinuxCNC's INI file gives its planner (mm, s).
struct Machine {
    double max_velocity = 400.0;       // [TRAJ] MAX_LINEAR_VELOCITY
    double max_acceleration = 4000.0;  // [TRAJ] MAX_LINEAR_ACCELERATION
    Vec3 axis_velocity{400.0, 400.0, 400.0};        // [AXIS_X|Y|Z] MAX_VELOCITY
    Vec3 axis_acceleration{4000.0, 4000.0, 4000.0}; // [AXIS_X|Y|Z] MAX_ACCELERATION
    double servo_period = 0.001;       // [EMCMOT] SERVO_PERIOD
    int lookahead = 50;                // [TRAJ] ARC_BLEND_OPTIMIZATION_DEPTH
};

// Throws InvalidArgument unless every limit is positive and finite.
void validate(const Machine& machine);

struct ControllerTime {
    double motion = 0.0;  // s the machine moves
    double dwell = 0.0;   // s of G4 dwells
    std::size_t segments = 0;  // planner segments (after merging, biarcs and blends)
    double total() const { return motion + dwell; }
};

// The moves of a program one at a time, in order (a program need not be
// held whole: only the planner's segments are kept).
class LinuxcncTimer {
public:
    explicit LinuxcncTimer(const Machine& machine);  // throws InvalidArgument for bad limits
    ~LinuxcncTimer();
    LinuxcncTimer(const LinuxcncTimer&) = delete;
    LinuxcncTimer& operator=(const LinuxcncTimer&) = delete;

    void add(const Move& move);
    // The time of every move added; the timer is spent after it.
    ControllerTime finish();

private:
    struct State;
    std::unique_ptr<State> state_;
};

ControllerTime linuxcnc_time(std::span<const Move> moves, const Machine& machine);

// The largest distance between G1 moves, added in program order, and the
// lines canon merges them into in G64 with Q q (mm): each chain lies within
// its farthest point's distance of the moves it replaces. An arc canon runs
// as two lines (its chord within q) counts q and its bulge from them; a
// spline 2 q (its biarcs may be run so).
class MergeDeviation {
public:
    explicit MergeDeviation(double q);
    ~MergeDeviation();
    MergeDeviation(const MergeDeviation&) = delete;
    MergeDeviation& operator=(const MergeDeviation&) = delete;
    MergeDeviation(MergeDeviation&&) noexcept;
    MergeDeviation& operator=(MergeDeviation&&) noexcept;

    void add(const Move& move);
    double largest() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

// How far LinuxCNC may run `moves` from their programmed path in one G64 P p
// Q q (mm): p for the blends, each within p of the merged path, plus the
// merge deviation (MergeDeviation).
double blended_deviation_bound(std::span<const Move> moves, double p, double q);

}  // namespace tpsmooth::feed
