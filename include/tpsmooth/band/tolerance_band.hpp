#pragma once
// The tolerance band around a planar path (eq. 3.2): offset points +-rho
// along the unit normal (y', -x') / |r'|.

#include <utility>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth {

struct BandPoints {
    Vec3 plus;   // P + rho * n
    Vec3 minus;  // P - rho * n
};
// Eq. 3.2 at parameter t. Throws Unsupported for a non-planar 3-D spline
// (the normal of a space curve in a band is not defined by eq. 3.2).
BandPoints band_points(const BSpline& s, double t, double rho);

}  // namespace tpsmooth
