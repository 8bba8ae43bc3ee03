#pragma once
// How the G-code writer draws a spline as G1 moves (3-D passes, or
// --gcode-style g1), shared with the reader so that the two measure corners
// on the same drawing: a pass the reader takes as one is then written as a
// polyline that reads back as one pass. Internal to io.

#include <functional>
#include <vector>

#include "tpsmooth/bspline/bezier.hpp"
#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io::detail {

// The largest corner of a written G1 polyline inside a pass: a third of the
// reader's default break angle (30), so a pass reads back whole with any
// --break-angle of 10 degrees or more.
inline constexpr double polyline_corner_deg = 10.0;
// mm: pieces of a G1 polyline smaller than this are not halved for their
// corners (1 nm, 10^4 times the written resolution; a 5 um kink's pieces
// are 0.9 um). The finest chord is the same: a piece that small is within
// any allowed chord of its chord, so both rules stop there. A G1 move this
// short has no direction the reader measures corners with.
inline constexpr double min_polyline_piece = min_chord;

// Calls `piece` with each piece `b` is drawn with, in order: `b` halved until each
// piece's control points lie within `chord` of its chord and every edge of
// its control polygon within polyline_corner_deg / 2 of the chord, or until
// the piece is under min_polyline_piece across (or 40 halvings deep). The
// polyline through the pieces' end points is then within `chord` of `b`
// (convex hull property) and its corners are at most polyline_corner_deg
// except inside pieces under min_polyline_piece.
void g1_pieces(const Bezier& b, double chord, const std::function<void(const Bezier&)>& piece);

// The same with the piece at each end of `b` also halved until its chord is
// within start_deg (end_deg) of the end's tangent.
void g1_pieces(const Bezier& b, double chord, double start_deg, double end_deg,
               const std::function<void(const Bezier&)>& piece);

// How the writer draws a whole spline as G1 moves, each vertex after the
// first: g1_pieces of each Bezier segment within chord / 2 (within chord, and
// nothing merged, when min_move is 0; where two
// segments meet at a corner that the reader's default break angle would see
// differently once drawn, over break - polyline_corner_deg, the pieces
// beside it follow the tangents within a quarter of the corner's margin),
// then runs of those moves merged into one while every vertex between lies
// within chord / 2 of it and it turns at most polyline_corner_deg from the
// move before: the spline is within `chord` of the drawing (each point of
// it within chord / 2 of the fine polyline, which is within chord / 2 of the
// merged one). A move is merged only while it is shorter than `min_move`
// (mm; the length a controller needs to run it at the feed in one servo
// period: longer ones gain nothing there and turn more at each vertex).
// Real corners of the fine drawing (over polyline_corner_deg) and the moves
// beside them are kept.
void g1_polyline(const BSpline& path, double chord, double min_move, const std::function<void(const Vec3&)>& vertex);
// The same, each vertex with its parameter on `path`.
void g1_polyline(const BSpline& path, double chord, double min_move,
                 const std::function<void(const Vec3&, double)>& vertex);

// mm: how far rounding a point to `decimals` moves it, half a unit on each
// of `axes` axes.
double grid_rounding_bound(int axes, int decimals, bool inch);
// Decimals of a grid: the unit's usual ones (4 in mm, 5 in inches), more
// while rounding `axes` axes would take over a twentieth of `chord`.
int grid_decimals(int axes, double chord, bool inch);
// Decimals of a G1 drawing's coordinates (grid_decimals of three axes).
int g1_decimals(double chord, bool inch);
// mm: how far rounding to `decimals` moves a vertex (half a unit on each of
// three axes); the polyline between rounded vertices is within it of the
// exact one (convexity).
double g1_rounding_bound(int decimals, bool inch);
// The chord a G1 drawing is made within so that, rounded to g1_decimals,
// it stays within `chord`.
double g1_fit_tolerance(double chord, bool inch);

// How a G1 drawing's vertices are written: the fewest decimals, from
// `decimals` up to `exact`, at which the polyline from `start` through
// `vertices` keeps every move (none under 100 units) and sees each corner on
// the same side of `break_deg` as unrounded, with a hundredth of a degree to
// spare, so that it reads back as the same passes. The last vertex stays
// exact (the next line starts there); the first takes the decimals at which
// its move is over 10^4 units, so that rounding turns the joint with the
// move before (a tangent one, maybe) by under 1e-4 rad. `exact` where no
// fewer decimals do.
struct PolylineRounding {
    int decimals;
    int first_decimals;  // of the first vertex: `decimals` or more
};
PolylineRounding polyline_rounding(const Vec3& start, const std::vector<Vec3>& vertices, int decimals, int exact,
                                   bool inch, double break_deg);

}  // namespace tpsmooth::io::detail
