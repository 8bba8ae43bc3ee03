#include "tpsmooth/bspline/bezier.hpp"

#include <algorithm>

#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {

Vec3 Bezier::eval(double u) const {
    std::vector<Vec3> d = points;
    const std::size_t n = d.size();
    for (std::size_t r = 1; r < n; ++r)
        for (std::size_t i = 0; i + r < n; ++i) d[i] = (1.0 - u) * d[i] + u * d[i + 1];
    return d[0];
}

std::pair<Bezier, Bezier> Bezier::split(double u) const {
    const std::size_t n = points.size();
    std::vector<Vec3> d = points;
    Bezier left, right;
    left.points.resize(n);
    right.points.resize(n);
    left.points[0] = d[0];
    right.points[n - 1] = d[n - 1];
    for (std::size_t r = 1; r < n; ++r) {
        for (std::size_t i = 0; i + r < n; ++i) d[i] = (1.0 - u) * d[i] + u * d[i + 1];
        left.points[r] = d[0];
        right.points[n - 1 - r] = d[n - 1 - r];
    }
    const double tm = t0 + u * (t1 - t0);
    left.t0 = t0;
    left.t1 = tm;
    right.t0 = tm;
    right.t1 = t1;
    return {std::move(left), std::move(right)};
}

Bezier Bezier::elevated() const {
    // Q_i = i/(n+1) P_{i-1} + (1 - i/(n+1)) P_i, i = 0..n+1 (n = degree).
    const std::size_t n = points.size() - 1;
    Bezier e;
    e.t0 = t0;
    e.t1 = t1;
    e.points.resize(n + 2);
    e.points[0] = points[0];
    e.points[n + 1] = points[n];
    const double denom = static_cast<double>(n + 1);
    for (std::size_t i = 1; i <= n; ++i) {
        const double a = static_cast<double>(i) / denom;
        e.points[i] = a * points[i - 1] + (1.0 - a) * points[i];
    }
    return e;
}

double Bezier::max_point_norm() const {
    double m = 0.0;
    for (const Vec3& p : points) m = std::max(m, p.norm());
    return m;
}

Vec3 polygon_direction(const std::vector<Vec3>& p, bool at_start) {
    const std::size_t n = p.size();
    for (std::size_t k = 1; k < n; ++k) {
        const Vec3 d = at_start ? Vec3(p[k] - p[0]) : Vec3(p[n - 1] - p[n - 1 - k]);
        if (d.norm() > tol::same_point) return d;
    }
    return Vec3::Zero();
}

}  // namespace tpsmooth
