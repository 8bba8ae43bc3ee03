#pragma once
// How the G-code writer draws a planar spline as G2/G3 arcs and G1 lines
// (--gcode-style arcs): tangent biarcs fitted to the spline, each proven
// within a tolerance of it. Internal to io.

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "tpsmooth/bspline/bezier.hpp"
#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth::io::detail {

// One move of an arc drawing in the XY plane, from where the move before it
// ended (the spline's start for the first): at the spline's z where it is
// planar, else rising linearly in the angle (a helix) or along the line.
struct ArcMove {
    Vec3 end = Vec3::Zero();
    bool arc = false;             // false: a line
    Vec3 center = Vec3::Zero();   // arcs
    bool ccw = true;              // arcs: counter-clockwise seen from the plane's normal (G3), else G2
    double sweep = 0.0;           // arcs: radians, in (0, pi)
    double t = 0.0;               // parameter of the spline where the move ends
};

// Arcs of a larger radius (mm) are drawn as lines.
inline constexpr double max_arc_radius = 5000.0;

// An upper bound (mm) of the distance from any point of `move` (from
// `start`) to the part of the spline made of `pieces` (in parameter order,
// consecutive), proven: the distance of the pieces from the move's circle
// (or line) bounded by the Bernstein coefficients of |B(u) - c|^2 (of the
// cross product for a line), halving where the bound is loose; every point
// of the move is the radial projection of a point of the pieces, since they
// run from within `slop` of its start to within `slop` of its end without
// winding around the centre (their control polygons are shorter than a
// turn). A move that climbs (ends at another z) is a helix, the height of a
// piece against the helix's at the same angle bounded through a polynomial
// within a known margin of the angle; or a line in space, bounded by the
// control points' distances from it. Infinity when that cannot be shown
// within `target`.
double move_to_spline_bound(const Vec3& start, const ArcMove& move, std::span<const Bezier> pieces, double target);

// The plane an arc drawing of `path` lies in: 170 (G17) where z is
// constant (BSpline::is_planar), else 180 (G18) where y is, 190 (G19)
// where x is, 0 for none.
int arc_plane(const BSpline& path);

// Draws a spline that lies in `plane` (arc_plane) as arcs and lines, each
// within `tolerance` of the spline (move_to_spline_bound), calling `move`
// with each in order: tangent biarcs between points of the spline, each as
// long as the bound allows; tangent discontinuities of the spline are ends
// of moves, so the drawing turns only where the spline does. G18 draws in
// (Z, X), G19 in (Y, Z): right-handed about the normal, as G2/G3 turn.
void arc_drawing(const BSpline& path, int plane, double tolerance, const std::function<void(const ArcMove&)>& move);

// The moves of `path` drawn within `tolerance`: in its plane (arc_plane), or
// where it lies in none, in XY as helices and lines in space (G17);
// nullopt when no such move fits somewhere along it (then it is G1).
std::optional<std::vector<ArcMove>> arc_moves(const BSpline& path, double tolerance);

// Decimals an arc drawing is written with: 4 in mm, 5 in inches, more while
// rounding (arc_rounding_bound) would take over a quarter of `chord` (mm).
int arc_decimals(double chord, bool inch, bool climbs = false);
// How far rounding every coordinate of an arc drawing (ends and centres) to
// `decimals` moves the path the controller runs, mm: each end within
// delta = 10^-decimals / sqrt(2) (in program units) of its value and each
// centre too, so an arc's radius from the written centre varies by at most
// 2 delta, its points lie within 3 delta of the exact circle, and its ends
// within 2 delta beyond the exact arc's: 5 delta; a drawing that climbs
// adds half a unit of the last decimal for the heights.
double arc_rounding_bound(int decimals, bool inch, bool climbs = false);
// What of `chord` (mm) is left for the drawing itself once rounding to
// arc_decimals is counted.
double arc_fit_tolerance(double chord, bool inch, bool climbs = false);

}  // namespace tpsmooth::io::detail
