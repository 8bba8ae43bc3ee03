#pragma once
// One motion of a program as the controller's planner receives it (what
// LinuxCNC's interpreter sends as STRAIGHT_TRAVERSE, STRAIGHT_FEED, ARC_FEED,
// NURBS_FEED and DWELL), with the path-control mode in force: the input of the
// controller time model (feed/linuxcnc.hpp). Units mm, s, rad.

#include <cstddef>
#include <vector>

#include "tpsmooth/geometry.hpp"

namespace tpsmooth::feed {

// G64 (blend within P), G61 (exact stop at corners), G61.1 (stop after every move).
enum class PathMode { blend, exact_stop, exact_path };

// G64 P p Q q: corners blended within p, runs of G1 moves merged within q (mm).
struct BlendTolerance {
    double p = 0.0;
    double q = 0.0;
    bool operator==(const BlendTolerance&) const = default;
};

enum class MoveKind {
    rapid,   // G0: at the machine's maximum velocity
    line,    // G1
    arc,     // G2/G3, helical when the axis travel is not zero
    spline,  // G5, G5.1, G5.2 (control_points)
    dwell,   // G4: standing still for `seconds`
    stop,    // the planner's queue runs empty (tool change, spindle, coolant, program stop)
};

struct Move {
    MoveKind kind = MoveKind::line;
    Vec3 start = Vec3::Zero();
    Vec3 end = Vec3::Zero();
    // Arcs: the centre (in the plane of `start`), the unit axis about which
    // the arc turns counter-clockwise (G17 G3: +Z, G2: -Z) and the sweep (> 0).
    Vec3 center = Vec3::Zero();
    Vec3 axis = Vec3::UnitZ();
    double sweep = 0.0;
    // Splines: every control point, the start included, of a clamped B-spline
    // of `degree` on uniform knots (G5: 3 with 4 points, G5.1: 2 with 3).
    std::vector<Vec3> control_points;
    int degree = 3;
    double feed = 0.0;     // requested feed, mm/s (feed moves)
    double seconds = 0.0;  // dwell time
    PathMode mode = PathMode::blend;
    double p = 0.0;  // G64 P: blend tolerance, mm (0: none given)
    double q = 0.0;  // G64 Q: tolerance of merging short G1 moves into one, mm (0: no merging)
    std::size_t line = 0;  // program line, 1-based (0: none)
};

}  // namespace tpsmooth::feed
