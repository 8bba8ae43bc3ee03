// DXF entities -> splines: SPLINE (exact, closed ones clamped), LWPOLYLINE
// and POLYLINE (interpolated, or lines and arcs with bulges), chains of LINE
// and ARC entities, CIRCLE; extrusion directions and units applied.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "io/dxf/dxf_parts.hpp"
#include "tpsmooth/bspline/arc.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io::detail::dxf {
namespace {

// The object coordinate system of a planar entity with extrusion direction
// n (DXF reference, "Arbitrary Axis Algorithm"); columns are its axes.
Eigen::Matrix3d ocs_to_wcs(Vec3 n) {
    n.normalize();
    const double limit = 1.0 / 64.0;
    Vec3 ax = (std::abs(n.x()) < limit && std::abs(n.y()) < limit) ? Vec3::UnitY().cross(n) : Vec3::UnitZ().cross(n);
    ax.normalize();
    const Vec3 ay = n.cross(ax).normalized();
    Eigen::Matrix3d m;
    m.col(0) = ax;
    m.col(1) = ay;
    m.col(2) = n;
    return m;
}

int dimension_of(std::span<const Vec3> points) {
    return std::all_of(points.begin(), points.end(), [](const Vec3& p) { return p.z() == 0.0; }) ? 2 : 3;
}

BSpline transformed(const BSpline& s, const Eigen::Matrix3d& m) {
    std::vector<Vec3> pts;
    pts.reserve(s.size());
    for (const Vec3& p : s.control_points()) pts.push_back(m * p);
    const BSpline s3 = s.with_dimension(3).with_control_points(std::move(pts));
    return s3.with_dimension(dimension_of(s3.control_points()));
}

// The arc of a polyline segment from a to b with bulge = tan(sweep / 4)
// (DXF reference, LWPOLYLINE group code 42), in the plane z = a.z.
Arc bulge_arc(const Vec3& a, const Vec3& b, double bulge) {
    const double sweep = 4.0 * std::atan(bulge);
    const Eigen::Vector2d a2(a.x(), a.y()), b2(b.x(), b.y());
    const Eigen::Vector2d chord = b2 - a2;
    const double c = chord.norm();
    const Eigen::Vector2d left(-chord.y() / c, chord.x() / c);
    // The centre lies on the chord's bisector, (c/2)·cot(sweep/2) to the
    // left: negative (right) for clockwise or major arcs. With the bulge
    // b = tan(sweep/4), (c/2)·cot(sweep/2) = (c/4)(1/b - b) and the radius
    // (c/2)/|sin(sweep/2)| = (c/4)(|b| + 1/|b|): exact for any b, where the
    // trigonometric form loses the digits of a near-full circle (sweep/2 near pi).
    const Eigen::Vector2d centre = 0.5 * (a2 + b2) + left * (0.25 * c * (1.0 / bulge - bulge));
    Arc arc;
    arc.center = Vec3(centre.x(), centre.y(), 0.0);
    arc.radius = 0.25 * c * (std::abs(bulge) + 1.0 / std::abs(bulge));
    arc.start_angle = std::atan2(a.y() - centre.y(), a.x() - centre.x());
    arc.sweep = sweep;
    arc.z_start = a.z();
    arc.z_end = b.z();
    return arc;
}

// Turns an unclamped (closed or periodic) knot vector into the clamped one
// of the same curve over [u_p, u_n] by inserting u_p and u_n until each has
// multiplicity p (Boehm), then dropping the knots and control points outside
// that range. Exact: insertion does not move the curve.
bool clamp_in_place(int degree, std::vector<double>& knots, std::vector<Vec3>& points) {
    const auto p = static_cast<std::size_t>(degree);
    const std::size_t n = points.size();
    if (degree < min_degree || degree > max_degree || n < p + 1 || knots.size() != n + p + 1) return false;
    if (!std::is_sorted(knots.begin(), knots.end())) return false;
    const double u_start = knots[p];
    const double u_end = knots[n];
    if (!(u_start < u_end)) return false;

    const auto mult = [&](double u) { return static_cast<std::size_t>(std::count(knots.begin(), knots.end(), u)); };
    // Boehm: u once more, in span k (knots[k] <= u < knots[k+1]).
    const auto insert = [&](double u) {
        const auto k = static_cast<std::size_t>(std::upper_bound(knots.begin(), knots.end(), u) - knots.begin()) - 1;
        const std::size_t s = mult(u);
        std::vector<Vec3> q;
        q.reserve(points.size() + 1);
        for (std::size_t i = 0; i <= points.size(); ++i) {
            if (i + p <= k) {
                q.push_back(points[i]);
            } else if (i + s > k) {
                q.push_back(points[i - 1]);
            } else {
                const double alpha = (u - knots[i]) / (knots[i + p] - knots[i]);
                q.push_back(alpha * points[i] + (1.0 - alpha) * points[i - 1]);
            }
        }
        points = std::move(q);
        knots.insert(knots.begin() + static_cast<std::ptrdiff_t>(k + 1), u);
    };
    while (mult(u_start) < p) insert(u_start);
    while (mult(u_end) < p) insert(u_end);
    // c: last index of u_start, where C(u_start) = P[c - p]; d: first index
    // of u_end, where C(u_end) = P[d - 1].
    const auto c = static_cast<std::size_t>(std::upper_bound(knots.begin(), knots.end(), u_start) - knots.begin()) - 1;
    const auto d = static_cast<std::size_t>(std::lower_bound(knots.begin(), knots.end(), u_end) - knots.begin());
    if (c < p || d <= c || d > points.size()) return false;
    std::vector<double> k2(p + 1, u_start);
    k2.insert(k2.end(), knots.begin() + static_cast<std::ptrdiff_t>(c + 1), knots.begin() + static_cast<std::ptrdiff_t>(d));
    k2.insert(k2.end(), p + 1, u_end);
    std::vector<Vec3> p2(points.begin() + static_cast<std::ptrdiff_t>(c - p), points.begin() + static_cast<std::ptrdiff_t>(d));
    knots = std::move(k2);
    points = std::move(p2);
    return true;
}

std::string spline_message(const std::string& type, const Error& e) {
    return fmt::format("invalid {}: {}", type, e.what());
}

}  // namespace

void Builder::spline(const Entity& e, SplineEvent ev) {
    flush_lines();
    const auto gs = groups_of(scan_, e);
    const int degree = static_cast<int>(integer_of(*find_group(gs, 71)));
    const Group* flag_group = find_group(gs, 70);
    const long long flags = flag_group ? integer_of(*flag_group) : 0;
    for (Vec3& p : ev.points) p *= scale_;
    const int dim = dimension_of(ev.points);
    try {
        add(e.line, e.end_line, BSpline(degree, ev.knots, ev.points, dim));
    } catch (const InvalidSpline& err) {
        // Closed (1) and periodic (2) splines may carry unclamped knots.
        if ((flags & 3) != 0 && clamp_in_place(degree, ev.knots, ev.points)) {
            try {
                add(e.line, e.end_line, BSpline(degree, ev.knots, ev.points, dim));
                return;
            } catch (const InvalidSpline&) {
            }
        }
        fail(file_, e.line, spline_message("SPLINE", err));
    }
}

void Builder::polyline(const Entity& e, const PolylineEvent& ev) {
    flush_lines();
    const auto gs = groups_of(scan_, e);
    const bool lw = e.type == "LWPOLYLINE";
    if (!lw && (ev.flags & (16 | 64)) != 0)
        fail(file_, e.line,
             fmt::format("POLYLINE is a polygon or polyface mesh (flags {}), expected a 2-D or 3-D polyline",
                         ev.flags));
    const bool is3d = !lw && (ev.flags & 8) != 0;
    const bool closed = (ev.flags & 1) != 0;
    const Group* elevation_group = find_group(gs, lw ? 38 : 30);
    const double elevation = elevation_group ? real_of(*elevation_group) : 0.0;
    Vec3 normal = Vec3::UnitZ();
    if (!is3d)
        for (int axis = 0; axis < 3; ++axis)
            if (const Group* g = find_group(gs, 210 + 10 * axis)) normal[axis] = real_of(*g);
    if (normal.norm() == 0.0)
        fail(file_, e.line, fmt::format("{} with a zero extrusion direction, expected a unit vector", e.type));

    std::vector<Vec3> pts;
    std::vector<double> bulges;
    for (const DL_VertexData& v : ev.vertices) {
        pts.emplace_back(v.x * scale_, v.y * scale_, (is3d ? v.z : elevation) * scale_);
        bulges.push_back(is3d ? 0.0 : v.bulge);
    }
    if (closed && !pts.empty()) pts.push_back(pts.front());
    const int end_line = e.end_line;
    const bool transform = normal != Vec3::UnitZ();
    const Eigen::Matrix3d m = ocs_to_wcs(normal);
    try {
        const bool arcs = std::any_of(bulges.begin(), bulges.end(), [](double b) { return b != 0.0; });
        if (!arcs) {
            std::vector<Vec3> w;
            for (const Vec3& p : pts) w.push_back(transform ? Vec3(m * p) : p);
            add(e.line, end_line, interpolate_cubic(w, dimension_of(w)));
            return;
        }
        // Bulges describe the path exactly (lines and arcs): keep it so
        // rather than interpolating through the vertices.
        std::vector<BSpline> pieces;
        for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
            const Vec3& a = pts[i];
            const Vec3& b = pts[i + 1];
            if ((b - a).norm() < tol::same_point) continue;
            if (bulges[i] == 0.0)
                pieces.push_back(BSpline::line(a, b, 3));
            else
                pieces.push_back(arc_to_cubic(bulge_arc(a, b, bulges[i]), tol::arc_to_cubic, 3));
        }
        if (pieces.empty())
            fail(file_, e.line,
                 fmt::format("{} with fewer than two distinct vertices, expected a path", e.type));
        add(e.line, end_line, transformed(concatenate(pieces), m));
    } catch (const ParseError&) {
        throw;
    } catch (const Error& err) {  // a bad spline or arc, or an arc too large for its pieces
        fail(file_, e.line, spline_message(std::string(e.type), err));
    }
}

void Builder::line(const Entity& e, const LineEvent& ev) {
    const Vec3 a = ev.a * scale_;
    const Vec3 b = ev.b * scale_;
    if (!chain_.empty() && (a - chain_.back().b).norm() > tol::same_point) flush_lines();
    append(e, ChainPiece{a, b, std::nullopt});
}

// ARC (counter-clockwise from angle 50 to angle 51, degrees, about the
// extrusion 210/220/230) joins the chain at either end: CAD files do not
// orient arcs along a contour. CIRCLE is a pass of its own, from angle 0.
void Builder::arc(const Entity& e) {
    const bool circle = e.type == "CIRCLE";
    if (circle) flush_lines();
    const auto gs = groups_of(scan_, e);
    const auto value = [&](int code) {
        const Group* g = find_group(gs, code);
        return g ? real_of(*g) : 0.0;
    };
    if (!find_group(gs, 40) || !(value(40) > 0.0))
        fail(file_, e.line, fmt::format("{} with radius {}, expected a radius > 0 (group 40)", e.type, value(40)));
    Vec3 normal(value(210), value(220), find_group(gs, 230) ? value(230) : 1.0);
    if (normal.norm() == 0.0)
        fail(file_, e.line, fmt::format("{} with a zero extrusion direction, expected a unit vector", e.type));
    constexpr double degree = std::numbers::pi / 180.0;
    double sweep = 360.0;
    if (!circle) {
        sweep = std::fmod(value(51) - value(50), 360.0);
        if (sweep <= 0.0) sweep += 360.0;  // equal angles: the full circle
    }
    const Vec3 centre = Vec3(value(10), value(20), value(30)) * scale_;
    if (centre.cwiseAbs().maxCoeff() > tol::max_coordinate)  // before the work of a far-out arc
        fail(file_, e.line,
             fmt::format("{} centre at a coordinate of {:.6g} mm, expected at most {:g} mm in magnitude", e.type,
                         centre.cwiseAbs().maxCoeff(), tol::max_coordinate));
    Arc a;
    a.center = Vec3(centre.x(), centre.y(), 0.0);
    a.radius = value(40) * scale_;
    a.start_angle = circle ? 0.0 : value(50) * degree;
    a.sweep = sweep * degree;
    a.z_start = a.z_end = centre.z();
    BSpline s = [&] {
        try {
            const BSpline ocs = arc_to_cubic(a, tol::arc_to_cubic, 3);
            return normal == Vec3::UnitZ() ? ocs.with_dimension(dimension_of(ocs.control_points()))
                                           : transformed(ocs, ocs_to_wcs(normal));
        } catch (const Error& err) {  // a bad arc, or one too large for its pieces
            fail(file_, e.line, spline_message(std::string(e.type), err));
        }
    }();
    if (circle) {
        add(e.line, e.end_line, std::move(s));
        return;
    }
    if (!chain_.empty() && (s.front() - chain_.back().b).norm() > tol::same_point) {
        if ((s.back() - chain_.back().b).norm() <= tol::same_point) {
            s = s.reversed();
        } else {
            flush_lines();
        }
    }
    const Vec3 from = s.front(), to = s.back();
    append(e, ChainPiece{from, to, std::move(s)});
}

// A chain of LINEs alone is interpolated through its vertices; with an
// ARC in it, it is kept exactly, line and arc pieces end to end (as an
// LWPOLYLINE with bulges is).
void Builder::flush_lines() {
    if (chain_.empty()) return;
    std::vector<ChainPiece> chain;
    std::swap(chain, chain_);
    const bool arcs = std::any_of(chain.begin(), chain.end(), [](const ChainPiece& p) { return p.arc.has_value(); });
    try {
        if (!arcs) {
            std::vector<Vec3> pts{chain.front().a};
            for (const ChainPiece& p : chain) pts.push_back(p.b);
            add(chain_line_, chain_end_line_, interpolate_cubic(pts, dimension_of(pts)));
            return;
        }
        std::vector<BSpline> pieces;
        for (const ChainPiece& p : chain) {
            if (p.arc) {
                pieces.push_back(*p.arc);
            } else if ((p.b - p.a).norm() >= tol::same_point) {
                pieces.push_back(BSpline::line(p.a, p.b, 3));
            }
        }
        BSpline joined = concatenate(pieces);
        add(chain_line_, chain_end_line_, joined.with_dimension(dimension_of(joined.control_points())));
    } catch (const ParseError&) {
        throw;
    } catch (const Error& err) {  // a bad spline, or an interpolation that fails
        fail(file_, chain_line_, spline_message(arcs ? "LINE and ARC chain" : "LINE chain", err));
    }
}

std::vector<Pass> Builder::take() {
    flush_lines();
    return std::move(passes_);
}

void Builder::add(int line, int end_line, BSpline s) {
    // The same bound as the G-code and CSV readers, in mm after $INSUNITS
    // and the extrusion transform (what the writers must handle).
    const double far = s.max_coordinate_magnitude();
    if (far > tol::max_coordinate)
        fail(file_, line,
             fmt::format("entity reaches a coordinate of {:.6g} mm, expected at most {:g} mm in magnitude", far,
                         tol::max_coordinate));
    Pass p(std::move(s), static_cast<std::size_t>(line));
    p.source_line_end = static_cast<std::size_t>(end_line);
    passes_.push_back(std::move(p));
}

void Builder::append(const Entity& e, ChainPiece piece) {
    if (chain_.empty()) chain_line_ = e.line;
    chain_.push_back(std::move(piece));
    chain_end_line_ = e.end_line;
}

}  // namespace tpsmooth::io::detail::dxf
