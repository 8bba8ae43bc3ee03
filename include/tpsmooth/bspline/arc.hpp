#pragma once
// Circular (and helical) arcs as cubic B-splines.

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth {

// A circular arc in the XY plane, optionally helical (z moves linearly).
struct Arc {
    Vec3 center;         // z ignored
    double radius;       // mm, > 0
    double start_angle;  // radians, from +X, of the start point
    double sweep;        // radians, signed: > 0 counter-clockwise (G3), < 0 clockwise (G2)
    double z_start = 0.0;
    double z_end = 0.0;

    Vec3 point_at(double fraction) const;  // fraction in [0, 1] of the sweep
};

// A cubic spline within `tolerance` (mm, distance to the true arc, checked)
// of the arc, parameterized approximately by arc length, starting and ending
// exactly at the arc's end points with the arc's end tangents.
BSpline arc_to_cubic(const Arc& arc, double tolerance, int dimension = 2);

}  // namespace tpsmooth
