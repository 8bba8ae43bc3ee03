// The geometry of the G-code reader's pieces: corners, turns, arc planes,
// and what a split line keeps (reader.hpp).
#include "io/gcode/reader.hpp"

namespace tpsmooth::io::detail {

// Turning angle in degrees from direction a to direction b; 180 when either
// is zero (no direction: treated as a reversal, the safe side of a break).
double turning_angle_deg(const Vec3& a, const Vec3& b) {
    if (!(a.norm() > 0 && b.norm() > 0)) return 180.0;
    const double c = std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0);
    return std::acos(c) * 180.0 / std::numbers::pi;
}

// A G5.2 block cut at its interior corners sharper than break_angle_deg:
// between two Bezier spans, with the directions the writer's G5 moves (one
// per span) give when read back, so that a written pass reads back as one.
// Spans that stay within tol::same_point of their start are skipped, as the
// reader absorbs such a G5 inside a pass.
std::vector<BSpline> cut_at_corners(const BSpline& s, double break_angle_deg) {
    const std::vector<Bezier> spans = s.to_bezier();
    const auto degenerate = [](const Bezier& b) {
        return std::all_of(b.points.begin(), b.points.end(),
                           [&](const Vec3& p) { return (p - b.points.front()).norm() < tol::same_point; });
    };
    std::vector<double> cuts;
    const Bezier* before = nullptr;  // the last span that moves
    for (const Bezier& span : spans) {
        if (degenerate(span)) continue;
        if (before != nullptr && turning_angle_deg(polygon_direction(before->points, false),
                                                   polygon_direction(span.points, true)) > break_angle_deg)
            cuts.push_back(before->t1);
        before = &span;
    }
    // One refinement for all cuts: a block of 12 000 cusps took 1.5 s
    // splitting at each in turn (the rest copied at every cut).
    return s.split_at_each(cuts);
}

double polygon_turning_deg(const std::vector<Vec3>& p) {
    double sum = 0.0;
    Vec3 before = Vec3::Zero();
    for (std::size_t k = 1; k < p.size(); ++k) {
        const Vec3 e = p[k] - p[k - 1];
        if (!(e.norm() > 0)) continue;
        if (before.norm() > 0) sum += turning_angle_deg(before, e);
        before = e;
    }
    return sum;
}

static double polygon_extent(const std::vector<Vec3>& p) {
    double extent = 0.0;
    for (const Vec3& q : p) extent = std::max(extent, (q - p.front()).norm());
    return extent;
}

DrawnTurns drawn_turns(const Piece& piece, double break_angle_deg) {
    DrawnTurns out;
    if (piece.is_line) {
        const Vec3 d = piece.end - piece.start;
        if (d.norm() >= detail::min_polyline_piece) out.start = out.end = d;
        return out;
    }
    const BSpline& s = *piece.spline;
    const std::vector<Vec3>& cp = s.control_points();
    // No concentrated turn without the polygon turning by 90 degrees at least
    // (a cusp reverses the tangent): the common case, answered without
    // splitting anything.
    const auto smooth = [](const std::vector<Vec3>& points) {
        return polygon_extent(points) >= detail::min_polyline_piece && polygon_turning_deg(points) < 90.0;
    };
    if (piece.arc || smooth(cp)) {
        out.start = polygon_direction(cp, true);
        out.end = polygon_direction(cp, false);
        return out;
    }
    bool skipped = false;
    double skipped_from = 0.0;
    auto element = [&](const std::vector<Vec3>& points, double t0) {
        if (polygon_extent(points) < detail::min_polyline_piece) {
            if (!skipped) skipped_from = t0;
            skipped = true;
            return;
        }
        const Vec3 ds = polygon_direction(points, true);
        if (!out.start) {
            out.start = ds;
        } else if (skipped && turning_angle_deg(*out.end, ds) > break_angle_deg) {
            out.cuts.push_back(skipped_from);
        }
        out.end = polygon_direction(points, false);
        skipped = false;
    };
    for (const Bezier& span : s.to_bezier()) {
        if (smooth(span.points)) {
            element(span.points, span.t0);
            continue;
        }
        detail::g1_pieces(span, std::numeric_limits<double>::infinity(),
                          [&](const Bezier& leaf) { element(leaf.points, leaf.t0); });
    }
    return out;
}

feed::Move motion(feed::MoveKind kind, const Vec3& start, const Vec3& end) {
    feed::Move m;
    m.kind = kind;
    m.start = start;
    m.end = end;
    return m;
}

// Moves the first and last control point onto `start` and `end` exactly and
// the others by the blend of both corrections: a spiral G2/G3 (radii differ
// within LinuxCNC's tolerance) ends where it was programmed.
BSpline pinned_ends(const BSpline& s, const Vec3& start, const Vec3& end) {
    std::vector<Vec3> p = s.control_points();
    const Vec3 d0 = start - p.front();
    const Vec3 d1 = end - p.back();
    const double last = static_cast<double>(p.size() - 1);
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double w = static_cast<double>(k) / last;
        p[k] += (1.0 - w) * d0 + w * d1;
    }
    p.front() = start;
    p.back() = end;
    return s.with_control_points(std::move(p));
}

ArcPlane arc_plane(int plane) {
    if (plane == 180) return {{2, 0, 1}, 'K', 'I', 'J', "XZ plane (G18)"};
    if (plane == 190) return {{1, 2, 0}, 'J', 'K', 'I', "YZ plane (G19)"};
    return {{0, 1, 2}, 'I', 'J', 'K', "XY plane (G17)"};
}

Vec3 to_plane(const ArcPlane& pl, const Vec3& p) { return {p[pl.axis[0]], p[pl.axis[1]], p[pl.axis[2]]}; }
Vec3 from_plane(const ArcPlane& pl, const Vec3& q) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[pl.axis[static_cast<std::size_t>(k)]] = q[k];
    return p;
}

// The line without the characters of `removed` words, spaces collapsed;
// empty when nothing but N numbers and inactive comments would remain.
std::string rest_of_line(std::string_view text, const LexedLine& line, const std::vector<const Word*>& removed) {
    std::vector<bool> drop(text.size(), false);
    bool keeps_word = false;
    for (const Word& w : line.words) {
        bool is_removed = false;
        for (const Word* r : removed) is_removed = is_removed || r == &w;
        if (is_removed) {
            for (std::size_t k = w.begin; k < w.end && k < text.size(); ++k) drop[k] = true;
        } else if (w.letter != 'N') {
            keeps_word = true;
        }
    }
    if (!keeps_word && !has_active_comment(line) && line.assignments.empty()) return {};
    std::string out;
    for (std::size_t k = 0; k < text.size(); ++k) {
        if (drop[k]) continue;
        const char c = text[k];
        const bool space = c == ' ' || c == '\t';
        if (space && (out.empty() || out.back() == ' ')) continue;
        out.push_back(space ? ' ' : c);
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

}  // namespace tpsmooth::io::detail
