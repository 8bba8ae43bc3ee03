#pragma once
// Every numerical epsilon of tpsmooth, named and explained in one place.
// The README section "Tolerances" restates them.

namespace tpsmooth::tol {

// Target relative error of adaptive Gauss-Legendre arc length.
inline constexpr double arc_length_rel = 1e-10;

// Arc-length mean of curvature (curvature/arc_length_mean.hpp): a piece of
// the adaptive quadrature is accepted when halving it changes integral
// kappa ds by at most this relative amount, plus turning_abs (radians) times
// its share of the span, so that straight spans, whose turning is rounding
// noise, stop at once.
inline constexpr double turning_rel = 1e-10;
inline constexpr double turning_abs = 1e-13;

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
// Largest coordinate magnitude (mm; in G-code, program units, for the words
// X Y Z I J K P Q R) the CSV and G-code readers accept: beyond it a
// double no longer resolves same_point, and chord-length parameters of
// distinct points can round to equal knots.
inline constexpr double max_coordinate = 1e6;

// A pass whose Z varies by less than this (mm) is planar.
inline constexpr double planar_z = 1e-9;

// G2/G3 whose end radius differs from its start radius: LinuxCNC 2.9
// (interp_arc.cc, arc_data_ijk) rejects the arc when the difference exceeds
// 100 x this, or exceeds this while the relative difference exceeds
// gcode_arc_radius_rel. 2*0.01*sqrt(2) mm (CENTER_ARC_RADIUS_TOLERANCE_MM);
// in G20 programs 2*0.001*sqrt(2) inch is used, compared in inches.
inline constexpr double gcode_arc_radius_mm = 2 * 0.01 * 1.4142135623730951;
inline constexpr double gcode_arc_radius_inch = 2 * 0.001 * 1.4142135623730951;
inline constexpr double gcode_arc_radius_rel = 0.001;

// G2/G3 R form: a radius shorter than half the chord by at most this is
// taken as half the chord (LinuxCNC RADIUS_TOLERANCE_INCH = 0.00005 inch,
// 0.00127 mm); shorter still is an error.
inline constexpr double gcode_r_form_mm = 0.00005 * 25.4;
inline constexpr double gcode_r_form_inch = 0.00005;

// The paper's smoother: a control polygon turns at a point only when
// |a x b| > this * |a| |b| for its two legs a, b (the sine of the turning
// angle); below it the point is straight (collinear within rounding).
inline constexpr double straight_turn = 1e-9;

// Feed planning: a curvature peak between vlim samples is located to this
// width in the local parameter of its Bezier span (golden-section search).
inline constexpr double feed_peak_u = 1e-10;

// Feed planning: the planned speed may exceed vlim at a sample by this
// relative amount (rounding of the closed-form S-curves), no more.
inline constexpr double feed_vlim_rel = 1e-12;

}  // namespace tpsmooth::tol
