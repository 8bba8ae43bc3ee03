#pragma once
// The difference spline D = Q - P (eq. 2.5) and its certified max-norm
// bound (convex hull property, section 2.2): how tpsmooth proves a path
// stayed inside its tolerance band.

#include <utility>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth {

// D with control points Q_i - P_i. Throws InvalidSpline unless both have the
// same degree and knot vector.
BSpline difference(const BSpline& q, const BSpline& p);

// The two splines rewritten exactly on a common degree (the larger) and the
// union of their knot vectors (degree elevation + knot refinement), so that
// difference() applies. Both must have the same parameter range.
std::pair<BSpline, BSpline> common_basis(const BSpline& a, const BSpline& b);

struct DeviationBound {
    double certified = 0.0;  // >= max_t |D(t)|, proven by the convex hull property
    double sampled = 0.0;    // max |D(t)| over the samples taken: a lower bound
};

// Upper bound of max_t |D(t)|: the largest control point norm over D's Bezier
// segments, each subdivided (de Casteljau halving) while its hull bound
// exceeds the segment's sampled maximum by more than `slack` (relative), at
// most `max_depth` times. Always a proof; subdivision only makes it tighter.
// The default slack is 1e-9, not 1e-3: the optimizer's results touch R on
// many segments (its rows already hold D's hull within R), and a bound 1e-3
// R above them forced a back-off of up to 1e-3 of Delta and failed a check
// of an in-band path. The extra halvings happen only on the pieces near the
// maximum (branch and bound), ~15 more per touching segment.
DeviationBound max_norm_bound(const BSpline& d, double slack = 1e-9, int max_depth = 24);

// Same for two splines on any bases: common_basis, difference, bound.
DeviationBound deviation_bound(const BSpline& q, const BSpline& p, double slack = 1e-9,
                               int max_depth = 24);

}  // namespace tpsmooth
