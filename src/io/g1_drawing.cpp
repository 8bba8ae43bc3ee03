#include "tpsmooth/io/detail/g1_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
bool straight_enough(const Bezier& b) {
    const Vec3 chord = b.points.back() - b.points.front();
    const double cn = chord.norm();
    if (!(cn > 0)) return false;  // a closed loop: halved until its pieces have a chord
    const double cos_half = std::cos(0.5 * polyline_corner_deg * std::numbers::pi / 180.0);
    for (std::size_t k = 1; k < b.points.size(); ++k) {
        const Vec3 e = b.points[k] - b.points[k - 1];
        const double en = e.norm();
        if (en > 0 && e.dot(chord) < cos_half * en * cn) return false;
    }
    return true;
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

}  // namespace tpsmooth::io::detail
