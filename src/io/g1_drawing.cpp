#include "io/g1_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace tpsmooth::io::detail {
namespace {

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (a + t * d)).norm();
}

// Whether every nonzero edge of the control polygon is within
// polyline_corner_deg / 2 of the chord. The tangent where two pieces meet
// is an edge of both (the last nonzero one of the first, the first of the
// second: the spline's tangent is continuous there), so the corner
// between their chords is at most half the bound on each side.
bool straight_enough(const Bezier& b, double deg = 0.5 * polyline_corner_deg) {
    const Vec3 chord = b.points.back() - b.points.front();
    const double cn = chord.norm();
    if (!(cn > 0)) return false;  // a closed loop: halved until its pieces have a chord
    const double cos_half = std::cos(deg * std::numbers::pi / 180.0);
    for (std::size_t k = 1; k < b.points.size(); ++k) {
        const Vec3 e = b.points[k] - b.points[k - 1];
        const double en = e.norm();
        if (en > 0 && e.dot(chord) < cos_half * en * cn) return false;
    }
    return true;
}

void halve(const Bezier& b, double chord, const std::function<void(const Bezier&)>& piece, int depth);

// The pieces at an end of a segment: straight within `deg` of their chord
// (so of the end tangent, the polygon's first or last edge) as well.
void halve_end(const Bezier& b, double chord, double start_deg, double end_deg,
               const std::function<void(const Bezier&)>& piece, int depth) {
    double extent = 0.0;
    for (const Vec3& q : b.points) extent = std::max(extent, (q - b.points.front()).norm());
    const bool ends_ok = extent < min_polyline_piece || depth >= 40 ||
                         ((start_deg <= 0 || straight_enough(b, start_deg)) && (end_deg <= 0 || straight_enough(b, end_deg)));
    if (ends_ok) {
        halve(b, chord, piece, depth);
        return;
    }
    const auto halves = b.split(0.5);
    halve_end(halves.first, chord, start_deg, 0.0, piece, depth + 1);
    halve_end(halves.second, chord, 0.0, end_deg, piece, depth + 1);
}

void halve(const Bezier& b, double chord, const std::function<void(const Bezier&)>& piece, int depth) {
    double d = 0.0, extent = 0.0;
    for (std::size_t k = 1; k + 1 < b.points.size(); ++k)
        d = std::max(d, segment_distance(b.points[k], b.points.front(), b.points.back()));
    for (const Vec3& q : b.points) extent = std::max(extent, (q - b.points.front()).norm());
    // A piece within min_polyline_piece of its start is taken whole
    // whatever its directions: one that does not move has none (halving
    // it would never change that: 2^40 pieces), and at a cusp the corner
    // rule would halve down to moves that the 10 decimals written cannot
    // orient. 2^-40 of a segment is below any machine resolution too.
    if ((d <= chord && (extent < min_polyline_piece || straight_enough(b))) || depth >= 40) {
        piece(b);
        return;
    }
    const auto halves = b.split(0.5);
    halve(halves.first, chord, piece, depth + 1);
    halve(halves.second, chord, piece, depth + 1);
}

}  // namespace

void g1_pieces(const Bezier& b, double chord, const std::function<void(const Bezier&)>& piece) {
    halve(b, chord, piece, 0);
}

void g1_pieces(const Bezier& b, double chord, double start_deg, double end_deg,
               const std::function<void(const Bezier&)>& piece) {
    halve_end(b, chord, start_deg, end_deg, piece, 0);
}

void g1_polyline(const BSpline& path, double chord, double min_move, const std::function<void(const Vec3&)>& vertex) {
    g1_polyline(path, chord, min_move, [&](const Vec3& p, double) { vertex(p); });
}

void g1_polyline(const BSpline& path, double chord, double min_move,
                 const std::function<void(const Vec3&, double)>& vertex) {
    const std::vector<Bezier> segments = path.to_bezier();
    const double limit = ReadOptions{}.break_angle_deg;
    const auto turn_deg = [](const Vec3& u, const Vec3& v) {
        if (!(u.norm() > 0 && v.norm() > 0)) return 180.0;
        return std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    };
    // Degrees of the corner's margin each side may use (0: the usual rule).
    const auto margin = [&](const Bezier& a, const Bezier& b) {
        const double turn = turn_deg(polygon_direction(a.points, false), polygon_direction(b.points, true));
        if (turn <= limit - polyline_corner_deg || turn >= limit) return 0.0;
        return std::max(0.25 * (limit - turn), 1e-3);
    };
    // Without merging, the pieces are drawn within the whole chord: the
    // drawing the reader measures a G1 pass's corners on (gcode.cpp).
    const double piece_chord = min_move > 0.0 ? 0.5 * chord : chord;
    std::vector<Vec3> fine{path.front()};
    std::vector<double> fine_t{path.t_min()};
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const double start = k > 0 ? margin(segments[k - 1], segments[k]) : 0.0;
        const double end = k + 1 < segments.size() ? margin(segments[k], segments[k + 1]) : 0.0;
        g1_pieces(segments[k], piece_chord, start, end, [&](const Bezier& b) {
            fine.push_back(b.points.back());
            fine_t.push_back(b.t1);
        });
    }
    if (!(min_move > 0.0)) {
        for (std::size_t k = 1; k < fine.size(); ++k) vertex(fine[k], fine_t[k]);
        return;
    }
    // Vertices that stay: real corners of the fine drawing and their neighbours.
    const std::size_t n = fine.size();
    std::vector<char> keep(n, 0);
    keep.front() = keep.back() = 1;
    for (std::size_t k = 1; k + 1 < n; ++k) {
        if (turn_deg(fine[k] - fine[k - 1], fine[k + 1] - fine[k]) > polyline_corner_deg) {
            keep[k - 1] = keep[k] = keep[k + 1] = 1;
        }
    }
    const auto within = [&](std::size_t a, std::size_t c) {
        const Vec3 d = fine[c] - fine[a];
        const double len2 = d.squaredNorm();
        if (!(len2 > 0)) return false;
        for (std::size_t k = a + 1; k < c; ++k) {
            const double t = std::clamp((fine[k] - fine[a]).dot(d) / len2, 0.0, 1.0);
            if ((fine[k] - (fine[a] + t * d)).norm() > 0.5 * chord) return false;
        }
        return true;
    };
    constexpr std::size_t max_merged = 64;  // bounds the work per move
    std::optional<Vec3> last_direction;
    for (std::size_t a = 0; a + 1 < n;) {
        std::size_t b = a + 1;
        while (!keep[b] && b + 1 < n && b + 1 - a <= max_merged && (fine[b] - fine[a]).norm() < min_move &&
               within(a, b + 1) &&
               (!last_direction || turn_deg(*last_direction, fine[b + 1] - fine[a]) <= polyline_corner_deg))
            ++b;
        vertex(fine[b], fine_t[b]);
        last_direction = fine[b] - fine[a];
        a = b;
    }
}

double grid_rounding_bound(int axes, int decimals, bool inch) {
    return 0.5 * std::sqrt(static_cast<double>(axes)) * std::pow(10.0, -decimals) * (inch ? 25.4 : 1.0);
}

int grid_decimals(int axes, double chord, bool inch) {
    int d = inch ? 5 : 4;
    while (d < 9 && grid_rounding_bound(axes, d, inch) > chord / 20.0) ++d;
    return d;
}

int g1_decimals(double chord, bool inch) { return grid_decimals(3, chord, inch); }

double g1_rounding_bound(int decimals, bool inch) { return grid_rounding_bound(3, decimals, inch); }

double g1_fit_tolerance(double chord, bool inch) {
    return chord - g1_rounding_bound(g1_decimals(chord, inch), inch);
}

PolylineRounding polyline_rounding(const Vec3& start, const std::vector<Vec3>& vertices, int decimals, int exact,
                                   bool inch, double break_deg) {
    const double unit_mm = inch ? 25.4 : 1.0;
    const auto turn_deg = [](const Vec3& u, const Vec3& v) {
        return std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    };
    const auto rounded = [&](const Vec3& p, int d) {
        const double per_unit = std::pow(10.0, d);
        Vec3 q;
        for (int k = 0; k < 3; ++k) q[k] = std::round(p[k] / unit_mm * per_unit) / per_unit * unit_mm;
        if (p.z() == start.z()) q.z() = p.z();  // a pass at one depth stays at it, exactly
        return q;
    };
    for (int d = decimals; d < exact; ++d) {
        // The first move over 10^4 units of its vertex's decimals: rounding
        // turns the joint with the move before by under 1e-4 rad.
        int first = d;
        const double first_move = vertices.empty() ? 0.0 : (vertices.front() - start).norm();
        while (first < exact && !(first_move > 1e4 * unit_mm / std::pow(10.0, first))) ++first;
        bool same = true;
        Vec3 at = start, at_exact = start, before = Vec3::Zero(), before_exact = Vec3::Zero();
        for (std::size_t k = 0; k < vertices.size() && same; ++k) {
            const int places = k == 0 ? first : d;
            const Vec3 to = k + 1 == vertices.size() || places >= exact ? vertices[k] : rounded(vertices[k], places);
            const Vec3 move = to - at, move_exact = vertices[k] - at_exact;
            // A move shorter than 100 units has a direction rounding can turn by over half a degree.
            if (!(move.norm() > 100.0 * unit_mm / std::pow(10.0, places)) || !(move_exact.norm() > 0.0)) same = false;
            if (same && k > 0) {
                const double exact_turn = turn_deg(before_exact, move_exact), turn = turn_deg(before, move);
                same = exact_turn > break_deg ? turn > break_deg + 0.01 : turn < break_deg - 0.01;
            }
            before = move, before_exact = move_exact, at = to, at_exact = vertices[k];
        }
        if (same) return {d, first};
    }
    return {exact, exact};
}

}  // namespace tpsmooth::io::detail
