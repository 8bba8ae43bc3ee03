#include "tpsmooth/band/tolerance_band.hpp"

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {

BandPoints band_points(const BSpline& s, double t, double rho) {
    if (s.dimension() == 3 && !s.is_planar())
        throw Unsupported(fmt::format(
            "tolerance band of a non-planar 3-D spline (z from {} to {}), expected a planar path (eq. 3.2 "
            "needs the plane's normal)",
            s.front().z(), s.back().z()));
    // At a zero-speed point (a cusp or a stationary end) the tangent is the
    // direction of the first non-vanishing derivative.
    const auto d = s.derivatives(t, s.degree());
    Vec3 tangent = Vec3::Zero();
    for (std::size_t k = 1; k < d.size(); ++k) {
        const Vec3 v(d[k].x(), d[k].y(), 0.0);
        if (v.norm() >= tol::tiny_speed) {
            tangent = v;
            break;
        }
    }
    if (tangent.isZero())
        throw Unsupported(fmt::format(
            "tolerance band at t = {} where every derivative vanishes, expected a curve with a tangent", t));
    // eq. 3.2: n = (y', -x') / |r'| (to the right of the direction of travel).
    const Vec3 n = Vec3(tangent.y(), -tangent.x(), 0.0) / tangent.norm();
    const Vec3 p = d[0];
    return {p + rho * n, p - rho * n};
}

}  // namespace tpsmooth
