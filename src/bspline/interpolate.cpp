#include "tpsmooth/bspline/interpolate.hpp"

#include "tpsmooth/error.hpp"

namespace tpsmooth {
// Placeholder until interpolation lands.
std::vector<double> chord_length_parameters(std::span<const Vec3>) { throw Unsupported("not implemented yet"); }
std::vector<Vec3> without_repeated_points(std::span<const Vec3>) { throw Unsupported("not implemented yet"); }
BSpline interpolate_cubic(std::span<const Vec3>, int, const InterpolationEnds&) { throw Unsupported("not implemented yet"); }
BSpline polyline(std::span<const Vec3>, int) { throw Unsupported("not implemented yet"); }
}  // namespace tpsmooth
