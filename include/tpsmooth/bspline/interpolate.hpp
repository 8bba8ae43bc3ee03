#pragma once
// Cubic B-spline interpolation through points, the way CAM systems turn a
// point list into a spline path.

#include <optional>
#include <span>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth {

// Optional end conditions. A tangent is a direction (normalized here); the
// spline's first derivative at that end gets this direction and the length
// of the chord-length parameterization (|r'| = 1 per mm of chord). Without
// one, that end is natural (r'' = 0).
struct InterpolationEnds {
    std::optional<Vec3> start_tangent;
    std::optional<Vec3> end_tangent;
};

// Chord-length parameters: t_0 = 0, t_i = t_{i-1} + |Q_i - Q_{i-1}|.
std::vector<double> chord_length_parameters(std::span<const Vec3> points);

// Points with consecutive repeats (closer than tol::same_point) removed.
std::vector<Vec3> without_repeated_points(std::span<const Vec3> points);

// The cubic spline with a knot at every chord-length parameter that passes
// through every point (repeated points dropped first). n points give n + 2
// control points; two points give a straight line. Throws InvalidArgument for
// fewer than two distinct points. O(n): one tridiagonal solve.
BSpline interpolate_cubic(std::span<const Vec3> points, int dimension = 2,
                          const InterpolationEnds& ends = {});

// The degree-1 B-spline through the same points with the same chord-length
// parameters as interpolate_cubic: the path as programmed by G1 moves.
BSpline polyline(std::span<const Vec3> points, int dimension = 2);

}  // namespace tpsmooth
