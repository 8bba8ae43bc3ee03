#pragma once
// A single Bezier segment, the piece a B-spline decomposes into.

#include <utility>
#include <vector>

#include "tpsmooth/geometry.hpp"

namespace tpsmooth {

struct Bezier {
    std::vector<Vec3> points;  // degree + 1 control points
    double t0 = 0.0;           // parameter range of the segment inside its spline
    double t1 = 1.0;

    int degree() const { return static_cast<int>(points.size()) - 1; }
    // Point at local parameter u in [0, 1] (de Casteljau).
    Vec3 eval(double u) const;
    // The two halves at local parameter u (de Casteljau); parameter ranges split too.
    std::pair<Bezier, Bezier> split(double u) const;
    // Same curve, one degree higher.
    Bezier elevated() const;
    // Largest |P_i|: by the convex hull property, a bound of |B(u)| for every u.
    double max_point_norm() const;
};

// The first direction longer than tol::same_point from an end of a control
// polygon: the end tangent of a Bezier or a clamped spline (P1 - P0 unless P1
// coincides with P0); zero when every point coincides.
Vec3 polygon_direction(const std::vector<Vec3>& points, bool at_start);

}  // namespace tpsmooth
