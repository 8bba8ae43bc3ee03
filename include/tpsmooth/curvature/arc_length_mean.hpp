#pragma once
// Curvature averaged over arc length: integral kappa ds / L. Unlike the
// paper's average (curvature_stats, a mean over parameter-uniform samples per
// knot span), it depends only on the shape, never on the knot vector, so it
// compares curves with different knots (tpsmooth against OpenCASCADE).

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth {

struct ArcLengthCurvature {
    double turning = 0.0;  // integral of kappa ds (radians): total turning of the tangent
    double length = 0.0;   // L (mm), from the same quadrature nodes
    double mean = 0.0;     // turning / length (1/mm); 0 for a zero-length curve
};

// Adaptive 10-point Gauss-Legendre on `pieces` equal parameter pieces of
// every non-empty knot span, each halved until both integrals settle
// (tol::turning_rel / turning_abs; arc length to tol::arc_length_rel).
// kappa |r'| = |r' x r''| / |r'|^2 has a kink at an inflection and a narrow
// peak at a near-cusp, which a fixed rule misses. Tangent jumps at C0 joints
// are not counted (kappa is not defined there). Throws InvalidArgument if pieces < 1.
ArcLengthCurvature arc_length_curvature(const BSpline& s, int pieces = 4);

}  // namespace tpsmooth
