#pragma once
// Arc length of a B-spline (adaptive Gauss-Legendre per knot span) and the
// arc-length <-> parameter map.

#include <vector>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth {

// Length of the curve between parameters a <= b, relative error <= tol::arc_length_rel.
double arc_length(const BSpline& s, double a, double b);
// Whole length.
double arc_length(const BSpline& s);

// Cumulative arc length at every breakpoint, for fast s(t) and t(s) queries.
// Holds its own copy of the Bezier segments: it stays valid when the spline goes.
class ArcLengthMap {
public:
    explicit ArcLengthMap(const BSpline& s);
    double length() const { return cumulative_.back(); }
    // Arc length from t_min to t.
    double s_at(double t) const;
    // Parameter whose arc length from t_min is s (clamped to [0, length]);
    // Newton with bisection safeguard, |s(t) - s| <= tol::arc_length_inverse.
    double t_at(double s) const;

private:
    // Arc length from the start of segment k to t (inside that segment).
    double within(std::size_t k, double t) const;
    std::size_t segment_of(double t) const;

    std::vector<Bezier> segments_;    // the spline's Bezier segments
    std::vector<double> breaks_;      // breakpoints of the spline
    std::vector<double> cumulative_;  // arc length at each breakpoint
};

}  // namespace tpsmooth
