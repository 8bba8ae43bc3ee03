#pragma once
// Curvature of a B-spline: the analytic formula and the paper's control
// polygon formula (eq. 3.3), plus the paper's "curvature average".

#include <vector>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth {

// kappa = |r' x r''| / |r'|^3 (1/mm); 0 where |r'| < tol::tiny_speed.
double curvature(const BSpline& s, double t);

// Eq. 3.3: split the Bezier segment containing t at t, take the first three
// control points P0, P1, P2 of the part after t (before t at t = t_max):
// kappa = ((n-1)/n) * h / a^2, a = |P1 - P0|, h = distance of P2 from line P0P1.
// (For t in the second half of its span the last three points of the part
// before t are used instead, read backwards: the same value, but the longer
// polygon keeps full precision.)
double curvature_control_polygon(const BSpline& s, double t);

// The sample parameters of the paper's 'precision': `precision` parameter-
// uniform points per non-empty knot span [a, b] (u = a + j(b-a)/p, j = 0..p-1),
// plus the final end point once: precision * spans + 1 values.
std::vector<double> precision_samples(const BSpline& s, int precision = 5);

struct CurvatureStats {
    double average = 0.0;  // mean of kappa over precision_samples
    double maximum = 0.0;  // max of kappa over a dense search (see curvature.cpp)
    double t_at_maximum = 0.0;
};
// Average over precision_samples(s, precision); maximum located by sampling
// every span densely and refining the best sample (golden-section search).
CurvatureStats curvature_stats(const BSpline& s, int precision = 5);
// curvature_stats(s, precision).average, bit for bit, without the search for
// the maximum (5 of its 38 curvature evaluations per span: the optimizer's
// report at 10^6 spans).
double curvature_average(const BSpline& s, int precision = 5);

}  // namespace tpsmooth
