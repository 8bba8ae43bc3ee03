#pragma once
// How the G-code writer rounds a planar pass written as curves (G5 and G5.1,
// one per Bezier segment, or G5.2 blocks): every control point onto the grid
// of the decimals below, so that a G5's I J and P Q, offsets between grid
// points, need no more decimals than its X Y. The rounded curve is within
// curve_rounding_bound of the exact one (the difference is a curve whose
// control points are the rounding errors: convex hull), which the smoother
// counts inside R. Internal to io.

#include <vector>

#include "tpsmooth/bspline/bezier.hpp"

namespace tpsmooth::io::detail {

// Decimals of a pass's curves: the unit's usual ones (4 in mm, 5 in inches),
// more while rounding would take over a twentieth of `chord`.
int curve_decimals(double chord, bool inch);
// mm: how far rounding to `decimals` moves an XY control point (half a unit
// on each axis), and so the curve.
double curve_rounding_bound(int decimals, bool inch);

// Every control point within tol::same_point of the chord: the piece is the
// line between its ends, written as a G1 (LinuxCNC 2.9 runs a G5 of
// collinear control points off the path).
bool straight_segment(const Bezier& b);

// A chain of control points (a pass's Bezier segments end to end, or a
// spline's control points), mm, rounded to `decimals` in the program's unit:
// its first and last point stay exact (the lines beside the pass meet them),
// and so do their neighbours unless 10^4 units away (the pass's end
// directions then turn by under 1e-4 rad), except where they lie on the grid
// already (to tol::same_point).
struct RoundedChain {
    std::vector<Vec3> points;
    std::vector<bool> exact;  // left unrounded: an offset from or to it is written exactly
};
RoundedChain rounded_chain(const std::vector<Vec3>& points, int decimals, bool inch);

// Whether a pass of `rounded` segments reads back as the same pass as
// `exact` (their rounding to `decimals`): no moving control leg under 100
// units or made from none, no curve made straight, each curve read as the
// reader reads it (io/gcode: its end directions, cut as often), its
// polygon's turning on the same side of 90 degrees and each joint's turn on
// the same side of `break_deg` as unrounded, both with a hundredth of a
// degree to spare.
bool reads_back_alike(const std::vector<Bezier>& exact, const std::vector<Bezier>& rounded, int decimals, bool inch,
                      double break_deg);

}  // namespace tpsmooth::io::detail
