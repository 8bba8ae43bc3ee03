#include "tpsmooth/bspline/interpolate.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include <fmt/core.h>

#include "bspline/basis.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {
namespace {

constexpr int cubic = 3;

// Gaussian elimination with partial pivoting on a tridiagonal system (the
// LAPACK dgtsv scheme): O(m), and stable even though the end-condition rows
// are not diagonally dominant. dl[i] = A(i+1, i), d[i] = A(i, i),
// du[i] = A(i, i+1); b is overwritten with the solution.
void solve_tridiagonal(std::vector<double>& dl, std::vector<double>& d, std::vector<double>& du,
                       std::vector<Vec3>& b) {
    const std::size_t m = d.size();
    for (std::size_t i = 0; i + 1 < m; ++i) {
        if (std::abs(d[i]) >= std::abs(dl[i])) {
            if (d[i] == 0.0)
                throw SolverFailure(fmt::format("interpolation system singular at row {}, expected distinct parameters", i));
            const double fact = dl[i] / d[i];
            d[i + 1] -= fact * du[i];
            b[i + 1] -= fact * b[i];
            dl[i] = 0.0;  // dl now holds the second superdiagonal
        } else {
            const double fact = d[i] / dl[i];
            d[i] = dl[i];
            const double temp = d[i + 1];
            d[i + 1] = du[i] - fact * temp;
            if (i + 2 < m) {
                dl[i] = du[i + 1];
                du[i + 1] = -fact * dl[i];
            } else {
                dl[i] = 0.0;
            }
            du[i] = temp;
            const Vec3 bt = b[i];
            b[i] = b[i + 1];
            b[i + 1] = bt - fact * b[i + 1];
        }
    }
    if (d[m - 1] == 0.0)
        throw SolverFailure(fmt::format("interpolation system singular at row {}, expected distinct parameters", m - 1));
    b[m - 1] /= d[m - 1];
    if (m >= 2) b[m - 2] = (b[m - 2] - du[m - 2] * b[m - 1]) / d[m - 2];
    for (std::size_t i = m - 2; i-- > 0;) b[i] = (b[i] - du[i] * b[i + 1] - dl[i] * b[i + 2]) / d[i];
}

void check_dimension(std::span<const Vec3> points, int dimension) {
    if (dimension != 2 && dimension != 3)
        throw InvalidArgument(fmt::format("dimension {}, expected 2 or 3", dimension));
    if (dimension == 2) {
        for (std::size_t i = 0; i < points.size(); ++i)
            if (points[i].z() != 0.0)
                throw InvalidArgument(fmt::format("point {} has z = {} in a 2-D point list, expected z = 0", i,
                                                  points[i].z()));
    }
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!points[i].allFinite())
            throw InvalidArgument(fmt::format("point {} is not finite, expected finite coordinates", i));
}

std::vector<Vec3> distinct_points(std::span<const Vec3> points, int dimension, const char* what) {
    check_dimension(points, dimension);
    std::vector<Vec3> q = without_repeated_points(points);
    if (q.size() < 2)
        throw InvalidArgument(fmt::format("{} through {} distinct point(s) ({} given), expected at least 2", what,
                                          q.size(), points.size()));
    return q;
}

Vec3 unit(const Vec3& v, const char* which) {
    const double n = v.norm();
    if (!(n > 0.0) || !std::isfinite(n))
        throw InvalidArgument(fmt::format("{} tangent ({}, {}, {}) has no direction, expected a non-zero finite vector",
                                          which, v.x(), v.y(), v.z()));
    return v / n;
}

}  // namespace

std::vector<double> chord_length_parameters(std::span<const Vec3> points) {
    std::vector<double> t;
    t.reserve(points.size());
    double sum = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (i > 0) sum += (points[i] - points[i - 1]).norm();
        t.push_back(sum);
    }
    return t;
}

std::vector<Vec3> without_repeated_points(std::span<const Vec3> points) {
    std::vector<Vec3> out;
    out.reserve(points.size());
    for (const Vec3& p : points) {
        if (out.empty() || (p - out.back()).norm() >= tol::same_point) {
            out.push_back(p);
        } else if (out.size() >= 2 && &p == &points.back()) {
            // The path must end exactly where it was programmed to end, so a
            // repeat at the very end replaces the point it repeats.
            out.back() = p;
        }
    }
    return out;
}

BSpline interpolate_cubic(std::span<const Vec3> points, int dimension, const InterpolationEnds& ends) {
    const std::vector<Vec3> q = distinct_points(points, dimension, "cubic interpolation");
    const std::vector<double> t = chord_length_parameters(q);
    const std::size_t n = q.size();
    const std::size_t m = n + 2;  // control points

    std::vector<double> knots;
    knots.reserve(m + cubic + 1);
    knots.insert(knots.end(), cubic + 1, t.front());
    for (std::size_t i = 1; i + 1 < n; ++i) knots.push_back(t[i]);
    knots.insert(knots.end(), cubic + 1, t.back());

    // Work relative to the first point so large coordinates do not cost digits.
    const Vec3 origin = q.front();
    std::vector<double> dl(m - 1, 0.0);
    std::vector<double> d(m, 0.0);
    std::vector<double> du(m - 1, 0.0);
    std::vector<Vec3> b(m, Vec3::Zero());

    // Row 0 and row m-1: the clamped ends interpolate the end points.
    d[0] = 1.0;
    b[0] = Vec3::Zero();
    d[m - 1] = 1.0;
    b[m - 1] = q.back() - origin;

    // Rows 1 .. n-2 + 1: C(t_i) = Q_i at the interior knots. At a simple knot
    // only N_i, N_{i+1}, N_{i+2} are non-zero (N_{i+3}(t_i) = 0).
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const auto nb = detail::basis_derivatives(knots, i + cubic, cubic, t[i], 0);
        const std::size_t row = i + 1;
        dl[row - 1] = nb[0];
        d[row] = nb[1];
        du[row] = nb[2];
        b[row] = q[i] - origin;
    }

    // End conditions. Each row is scaled to a largest entry of 1 so that the
    // pivot choice compares like with like (derivative rows scale with 1/h, 1/h^2).
    {
        const std::size_t k = ends.start_tangent ? 1 : 2;
        const auto r = detail::basis_derivatives(knots, cubic, cubic, t.front(), k);
        const Vec3 rhs = ends.start_tangent ? unit(*ends.start_tangent, "start") : Vec3::Zero();
        const double s = std::max({std::abs(r[0]), std::abs(r[1]), std::abs(r[2])});
        // r[0] multiplies P_0 = origin (0 here): it moves to the right-hand side as 0.
        dl[0] = r[0] / s;
        d[1] = r[1] / s;
        du[1] = r[2] / s;
        b[1] = rhs / s;
    }
    {
        const std::size_t last_span = m - 1;  // knots[m-1] < knots[m] = t_{n-1}
        const std::size_t k = ends.end_tangent ? 1 : 2;
        // P_{m-4} .. P_{m-1}; r[0] is 0 at the end
        const auto r = detail::basis_derivatives(knots, last_span, cubic, t.back(), k);
        const Vec3 rhs = ends.end_tangent ? unit(*ends.end_tangent, "end") : Vec3::Zero();
        const double s = std::max({std::abs(r[1]), std::abs(r[2]), std::abs(r[3])});
        const std::size_t row = m - 2;
        dl[row - 1] = r[1] / s;
        d[row] = r[2] / s;
        du[row] = r[3] / s;
        b[row] = rhs / s;
    }

    solve_tridiagonal(dl, d, du, b);
    for (Vec3& p : b) p += origin;
    // The solve reproduces the ends up to rounding; make them exact.
    b.front() = q.front();
    b.back() = q.back();
    if (dimension == 2)
        for (Vec3& p : b) p.z() = 0.0;
    return BSpline(cubic, std::move(knots), std::move(b), dimension);
}

BSpline polyline(std::span<const Vec3> points, int dimension) {
    std::vector<Vec3> q = distinct_points(points, dimension, "polyline");
    const std::vector<double> t = chord_length_parameters(q);
    std::vector<double> knots;
    knots.reserve(t.size() + 2);
    knots.push_back(t.front());
    knots.insert(knots.end(), t.begin(), t.end());
    knots.push_back(t.back());
    return BSpline(1, std::move(knots), std::move(q), dimension);
}

}  // namespace tpsmooth
