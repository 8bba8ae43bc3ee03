#pragma once
// Every numerical epsilon of tpsmooth, named and explained in one place.
// The README section "Tolerances" restates them.

namespace tpsmooth::tol {

// Target relative error of adaptive Gauss-Legendre arc length.
inline constexpr double arc_length_rel = 1e-10;

// Arc length to parameter inversion stops when |s(t) - s| is below this (mm).
inline constexpr double arc_length_inverse = 1e-11;

// Below this speed |r'| (mm per parameter unit) the tangent is undefined and
// curvature is reported as 0 (a cusp or a degenerate span).
inline constexpr double tiny_speed = 1e-14;

// Deviation allowed when arcs (G2/G3, DXF ARC/bulges) are turned into cubic
// splines (mm).
inline constexpr double arc_to_cubic = 1e-4;

// Points closer than this (mm) are the same point: repeated points in a point
// list are dropped before interpolation.
inline constexpr double same_point = 1e-9;

// A pass whose Z varies by less than this (mm) is planar.
inline constexpr double planar_z = 1e-9;

}  // namespace tpsmooth::tol
