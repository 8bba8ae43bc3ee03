#include "io/arc_drawing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io::detail {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr int max_halvings = 12;      // of one piece, while its bound is loose
constexpr double corner_rad = 1e-7;   // a spline joint turning more is a corner of the drawing
constexpr int search_steps = 7;       // bisections of the longest move that fits

double cross(const Vec3& a, const Vec3& b) { return a.x() * b.y() - a.y() * b.x(); }

Vec3 flat(const Vec3& v) { return {v.x(), v.y(), 0.0}; }

double binomial(int n, int k) {
    double r = 1.0;
    for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
    return r;
}

// A move as the bounds below measure a piece against it: an arc (a helix
// whose height is linear in the angle about its centre, where its ends
// differ in z) or a line (in space where they do), with what every piece
// shares computed once.
class Carrier {
public:
    Carrier(const Vec3& start, const ArcMove& m) : start_(start), m_(m), climbs_(m.end.z() != start.z()) {
        if (m.arc) {
            r_ = flat(start - m.center).norm();
            sign_ = m.ccw ? 1.0 : -1.0;
            half_ = 0.5 * m.sweep;
            if (r_ > 0.0) {
                const Vec3 u = flat(start - m.center) / r_, v(-u.y(), u.x(), 0.0);
                mid_ = std::cos(half_) * u + sign_ * std::sin(half_) * v;
            }
        } else {
            dir_ = climbs_ ? Vec3(m.end - start) : flat(m.end - start);
            dir_.normalize();
        }
    }

    bool climbs() const { return climbs_; }

    // The point of the carrier that p projects onto: radially onto the
    // circle (at the helix's height there), orthogonally onto the line;
    // nullopt at the centre.
    std::optional<Vec3> projection(const Vec3& p) const {
        if (!m_.arc) {
            if (climbs_) return start_ + dir_ * dir_.dot(p - start_);
            Vec3 q = start_ + dir_ * dir_.dot(flat(p - start_));
            q.z() = start_.z();
            return q;
        }
        const Vec3 u = flat(p - m_.center);
        const std::optional<double> psi = angle(p);
        if (!psi) return std::nullopt;
        Vec3 q = m_.center + u * (r_ / u.norm());
        q.z() = height(*psi);
        return q;
    }

    // Distance of p from its projection: what bound() bounds on a piece, so
    // a point of the piece farther than the target fails the piece at once.
    double seen(const Vec3& p) const {
        if (!m_.arc) {
            if (climbs_) return dir_.cross(p - start_).norm();
            return std::hypot(cross(dir_, flat(p - start_)), p.z() - start_.z());
        }
        const std::optional<double> psi = angle(p);
        return psi ? std::hypot(flat(p - m_.center).norm() - r_, p.z() - height(*psi)) : r_;
    }

    // Bound of the distance of every point of a piece from its projection.
    // In the plane: the radial distance (Bernstein coefficients of
    // |B(u) - c|^2 - r^2) or the cross product's, with the largest z offset.
    // In space: a line's largest control-point distance (the distance to a
    // line is convex); a helix's radial distance with height_bound.
    double bound(const Bezier& b) const {
        if (!m_.arc) {
            double d = 0.0;
            if (climbs_) {
                for (const Vec3& p : b.points) d = std::max(d, dir_.cross(p - start_).norm());
                return d;
            }
            for (const Vec3& p : b.points) d = std::max(d, std::abs(cross(dir_, flat(p - start_))));
            return std::hypot(d, z_offset(b));
        }
        return std::hypot(radial_bound(b), climbs_ ? height_bound(b) : z_offset(b));
    }

private:
    // Angle of p about the centre from the middle of the sweep, in the
    // direction of travel; nullopt at the centre.
    std::optional<double> angle(const Vec3& p) const {
        const Vec3 v = flat(p - m_.center);
        if (!(v.norm() > 0.0)) return std::nullopt;
        return std::atan2(sign_ * cross(mid_, v), mid_.dot(v));
    }
    // Height of the helix at that angle (extended beyond its ends).
    double height(double psi) const {
        return climbs_ ? start_.z() + (m_.end.z() - start_.z()) * (psi + half_) / (2.0 * half_) : start_.z();
    }

    double z_offset(const Bezier& b) const {
        double dz = 0.0;
        for (const Vec3& p : b.points) dz = std::max(dz, std::abs(p.z() - start_.z()));
        return dz;
    }

    double radial_bound(const Bezier& b) const {
        const int n = b.degree();
        // |B(u) - c|^2 - r^2 in the Bernstein basis of degree 2n.
        double lo = inf, hi = -inf;
        for (int k = 0; k <= 2 * n; ++k) {
            double h = 0.0;
            for (int i = std::max(0, k - n); i <= std::min(n, k); ++i) {
                const Vec3 a = flat(b.points[static_cast<std::size_t>(i)] - m_.center);
                const Vec3 c = flat(b.points[static_cast<std::size_t>(k - i)] - m_.center);
                h += binomial(n, i) * binomial(n, k - i) * (a.dot(c) - r_ * r_);
            }
            h /= binomial(2 * n, k);
            lo = std::min(lo, h), hi = std::max(hi, h);
        }
        // |rho - r| = |g| / (rho + r) for rho^2 = r^2 + g.
        const auto off = [r = r_](double g) { return r * r + g < 0.0 ? r : std::abs(g) / (std::sqrt(r * r + g) + r); };
        return std::max(off(lo), off(hi));
    }

    // Bound of |z(u) - h(psi(u))| on a piece, for the helix's height h,
    // linear in the angle psi: with m the direction of the piece's middle
    // from the centre, s(u) and c(u) its point's coordinates across and
    // along m (polynomials), psi = psi_m + atan(s / c) where c > 0, which is
    // within eps = (s/c)^3 / 3 + |s| |1/c - 1/r| of the polynomial
    // psi_m + s / r; so the bound is the largest Bernstein coefficient of
    // z - h(psi_m + s / r) plus |dh/dpsi| eps, each range from the control
    // points. Infinity where the piece is not in front of the centre.
    double height_bound(const Bezier& b) const {
        const Vec3 middle = b.eval(0.5);
        const std::optional<double> psi_m = angle(middle);
        if (!psi_m) return inf;
        const Vec3 u = flat(middle - m_.center).normalized();
        const double slope = (m_.end.z() - start_.z()) / m_.sweep;  // dh / dpsi
        double s_max = 0.0, c_lo = inf, c_hi = -inf, coef = 0.0;
        for (const Vec3& p : b.points) {
            const Vec3 v = flat(p - m_.center);
            const double s = sign_ * cross(u, v), c = u.dot(v);
            s_max = std::max(s_max, std::abs(s));
            c_lo = std::min(c_lo, c), c_hi = std::max(c_hi, c);
            coef = std::max(coef, std::abs(p.z() - height(*psi_m + s / r_)));
        }
        if (!(c_lo > 0.0)) return inf;
        const double x = s_max / c_lo;
        const double eps =
            x * x * x / 3.0 + s_max * std::max(std::abs(1.0 / c_lo - 1.0 / r_), std::abs(1.0 / c_hi - 1.0 / r_));
        return coef + std::abs(slope) * eps;
    }

    Vec3 start_;
    const ArcMove& m_;
    bool climbs_;
    double r_ = 0.0, sign_ = 1.0, half_ = 0.0;  // arcs
    Vec3 mid_ = Vec3::Zero();                  // arcs: unit radial direction at half the sweep
    Vec3 dir_ = Vec3::Zero();                  // lines: unit direction (in XY where it does not climb)
};

// Bound of one piece's distance from the carrier, halving while it exceeds target.
double piece_bound(const Bezier& b, const Carrier& c, double target, int depth) {
    if (const double seen = c.seen(b.eval(0.5)); seen > target) return seen;
    const double bound = c.bound(b);
    if (bound <= target || depth >= max_halvings) return bound;
    const auto [left, right] = b.split(0.5);
    const double first = piece_bound(left, c, target, depth + 1);
    if (first > target) return first;
    return std::max(first, piece_bound(right, c, target, depth + 1));
}

// The spline as its Bezier segments, with evaluation and trimming by parameter.
class Segments {
public:
    explicit Segments(const BSpline& path) : segments_(path.to_bezier()) {}

    const std::vector<Bezier>& all() const { return segments_; }

    Vec3 point(double t) const {
        const Bezier& b = segments_[index(t, true)];
        return b.eval(local(b, t));
    }

    // Unit tangent in the XY plane at t (in space: `in_space`), from the
    // segment after t (ahead) or before it.
    Vec3 tangent(double t, bool ahead, bool in_space = false) const {
        const Bezier& b = segments_[index(t, ahead)];
        const double u = local(b, t);
        Vec3 d;
        if (u <= 0.0) {
            d = polygon_direction(b.points, true);
        } else if (u >= 1.0) {
            d = polygon_direction(b.points, false);
        } else {
            const auto [left, right] = b.split(u);
            d = polygon_direction(right.points, true);
        }
        if (!in_space) d = flat(d);
        const double len = d.norm();
        return len > 0.0 ? Vec3(d / len) : Vec3::Zero();
    }

    // The pieces of the spline between t0 and t1, in order.
    std::vector<Bezier> between(double t0, double t1) const {
        std::vector<Bezier> out;
        for (std::size_t k = index(t0, true); k < segments_.size() && segments_[k].t0 < t1; ++k) {
            Bezier b = segments_[k];
            if (t1 < b.t1) b = b.split(local(b, t1)).first;
            if (t0 > b.t0) b = b.split(local(b, t0)).second;
            out.push_back(std::move(b));
        }
        return out;
    }

private:
    // The segment holding t: the one starting at t when `ahead`, else the one ending there.
    std::size_t index(double t, bool ahead) const {
        const auto it = ahead ? std::upper_bound(segments_.begin(), segments_.end(), t,
                                                 [](double v, const Bezier& b) { return v < b.t1; })
                              : std::lower_bound(segments_.begin(), segments_.end(), t,
                                                 [](const Bezier& b, double v) { return b.t1 < v; });
        const auto k = static_cast<std::size_t>(it - segments_.begin());
        return std::min(k, segments_.size() - 1);
    }
    static double local(const Bezier& b, double t) { return std::clamp((t - b.t0) / (b.t1 - b.t0), 0.0, 1.0); }

    std::vector<Bezier> segments_;
};

// The arc (or line) from a tangent T at `a` to `b`; nullopt when it would turn half a circle or more.
std::optional<ArcMove> arc_through(const Vec3& a, const Vec3& tangent, const Vec3& b) {
    const Vec3 chord = flat(b - a);
    const double len2 = chord.squaredNorm();
    if (!(len2 > 0.0)) return std::nullopt;
    const double side = cross(tangent, chord), along = tangent.dot(chord);
    if (!(along > 0.0)) return std::nullopt;
    ArcMove m;
    m.end = b;
    const double k = 2.0 * side / len2;  // signed curvature, counter-clockwise positive
    if (std::abs(k) * max_arc_radius <= 1.0) return m;
    m.arc = true;
    m.ccw = k > 0.0;
    m.center = a + Vec3(-tangent.y(), tangent.x(), 0.0) / k;
    m.center.z() = a.z();
    m.sweep = 2.0 * std::atan2(std::abs(side), along);
    return m;
}

class Drawing {
public:
    Drawing(const BSpline& path, double tolerance)
        : segments_(path), tolerance_(tolerance), z_(path.front().z()), climbs_(!path.is_planar()) {}

    void draw(const std::function<void(const ArcMove&)>& emit) {
        const auto& segs = segments_.all();
        if (segs.empty()) return;
        std::vector<double> breaks{segs.front().t0};
        for (std::size_t k = 0; k + 1 < segs.size(); ++k) {
            const double t = segs[k].t1;
            const Vec3 before = segments_.tangent(t, false, climbs_), after = segments_.tangent(t, true, climbs_);
            const double turn = climbs_ ? std::atan2(before.cross(after).norm(), before.dot(after))
                                        : std::atan2(cross(before, after), before.dot(after));
            if (std::abs(turn) > corner_rad) breaks.push_back(t);
        }
        breaks.push_back(segs.back().t1);
        for (std::size_t k = 0; k + 1 < breaks.size(); ++k) section(breaks[k], breaks[k + 1], emit);
    }

private:
    Vec3 at(double t) const {
        Vec3 p = segments_.point(t);
        if (!climbs_) p.z() = z_;
        return p;
    }

    // The moves from ta to tb (a biarc, or one line), each proven within the
    // tolerance; empty when not. A spline that climbs may also be drawn as
    // one line in space (where it runs along the normal, say).
    std::vector<ArcMove> fit(double ta, double tb) const {
        std::vector<ArcMove> moves = biarc(ta, tb);
        if (moves.empty() && climbs_) {
            ArcMove line;
            line.end = at(tb);
            line.t = tb;
            if (proven(at(ta), line, ta, tb)) moves.push_back(line);
        }
        return moves;
    }

    std::vector<ArcMove> biarc(double ta, double tb) const {
        const Vec3 p0 = at(ta), p1 = at(tb);
        const Vec3 t0 = segments_.tangent(ta, true), t1 = segments_.tangent(tb, false);
        if (t0.isZero() || t1.isZero()) return {};
        // The biarc whose two tangent lengths are equal (d): the joint is the
        // middle of the segment between p0 + d t0 and p1 - d t1, of length 2d.
        const Vec3 v = flat(p1 - p0), s = t0 + t1;
        const double b = v.dot(s), c = v.dot(v), a = 2.0 * (t0.dot(t1) - 1.0);
        const double root = b * b - a * c;
        if (!(root >= 0.0) || !(b + std::sqrt(root) > 0.0)) return {};
        const double d = c / (b + std::sqrt(root));
        const Vec3 q0 = p0 + d * t0, q1 = p1 - d * t1;
        Vec3 joint = 0.5 * (q0 + q1);
        const Vec3 joint_tangent = (q1 - q0).norm() > 0.0 ? Vec3((q1 - q0).normalized()) : t0;
        const std::optional<ArcMove> first = arc_through(p0, t0, joint);
        std::optional<ArcMove> second = arc_through(p1, -t1, joint);  // drawn backwards from p1
        if (!first || !second) return {};
        second->end = p1;
        second->ccw = !second->ccw;
        // Where the spline crosses the normal at the joint: the first move's part of it ends there.
        const auto side = [&](double t) { return flat(segments_.point(t) - joint).dot(joint_tangent); };
        double lo = ta, hi = tb;
        if (!(side(lo) < 0.0 && side(hi) > 0.0)) return {};
        for (int i = 0; i < 80 && hi - lo > 0.0; ++i) {
            const double mid = 0.5 * (lo + hi);
            if (mid <= lo || mid >= hi) break;
            (side(mid) < 0.0 ? lo : hi) = mid;
        }
        const double tj = 0.5 * (lo + hi);
        // A climbing drawing rises along each arc from one point of the spline to the next.
        if (climbs_) joint.z() = segments_.point(tj).z();
        std::vector<ArcMove> moves{*first, *second};
        moves[0].end = joint;
        moves[0].t = tj, moves[1].t = tb;
        // Both straight: one line, if it is as close.
        if (!moves[0].arc && !moves[1].arc) {
            ArcMove line = moves[1];
            if (proven(p0, line, ta, tb)) return {line};
        }
        if (!proven(p0, moves[0], ta, tj) || !proven(joint, moves[1], tj, tb)) return {};
        return moves;
    }

    bool proven(const Vec3& start, const ArcMove& m, double t0, double t1) const {
        const std::vector<Bezier> pieces = segments_.between(t0, t1);
        if (pieces.empty()) return false;
        return move_to_spline_bound(start, m, pieces, tolerance_) <= tolerance_;
    }

    // The moves from a to b: from each end reached, the longest fit, found by
    // growing from the last length while it fits, shrinking while it does
    // not, then bisecting between.
    void section(double a, double b, const std::function<void(const ArcMove&)>& emit) {
        double ta = a;
        while (ta < b) {
            double cand = std::min(b, ta + guess_);
            std::vector<ArcMove> best = fit(ta, cand);
            double ok = ta, bad = b;
            if (!best.empty()) {
                ok = cand;
                while (ok < b) {
                    cand = std::min(b, ta + 2.0 * (ok - ta));
                    std::vector<ArcMove> m = fit(ta, cand);
                    if (m.empty()) {
                        bad = cand;
                        break;
                    }
                    ok = cand, best = std::move(m);
                }
            } else {
                bad = cand;
                for (int i = 0; i < 200 && best.empty(); ++i) {
                    cand = ta + 0.5 * (bad - ta);
                    if (!(cand > ta)) break;
                    std::vector<ArcMove> m = fit(ta, cand);
                    if (m.empty()) bad = cand;
                    else ok = cand, best = std::move(m);
                }
                if (best.empty()) throw SolverFailure("no arc or line fits the spline within the chord");
            }
            for (int i = 0; i < search_steps && ok < b; ++i) {
                cand = 0.5 * (ok + bad);
                std::vector<ArcMove> m = fit(ta, cand);
                if (m.empty()) bad = cand;
                else ok = cand, best = std::move(m);
            }
            guess_ = ok - ta;
            for (const ArcMove& m : best) emit(m);
            ta = ok;
        }
    }

    Segments segments_;
    double tolerance_;
    double z_;
    bool climbs_;  // not in one plane: arcs are helices, lines go through space
    double guess_ = inf;
};

}  // namespace

double move_to_spline_bound(const Vec3& start, const ArcMove& move, std::span<const Bezier> pieces, double target) {
    if (pieces.empty()) return inf;
    // Points of the move between its end and the projection of the pieces'
    // end onto its circle (line) are within the gap between the two plus
    // the distance of that end from its projection.
    const Carrier carrier(start, move);
    const auto gap = [&](const Vec3& end, const Vec3& p) {
        const std::optional<Vec3> q = carrier.projection(p);
        return q ? (end - *q).norm() + (p - *q).norm() : inf;
    };
    const double slop = std::max(gap(start, pieces.front().points.front()), gap(move.end, pieces.back().points.back()));
    if (slop > target) return inf;
    if (move.arc) {
        // Shorter than a turn less the sweep at radius r - target: the
        // pieces cannot wind around the centre, so their projection covers
        // the arc and nothing else.
        const double r = (start - move.center).head<2>().norm();
        if (!(r > 2.0 * target)) return inf;
        double length = 0.0;
        for (const Bezier& b : pieces)
            for (std::size_t k = 1; k < b.points.size(); ++k) length += flat(b.points[k] - b.points[k - 1]).norm();
        if (!(length < (r - target) * (2.0 * std::numbers::pi - move.sweep))) return inf;
    } else if (!((carrier.climbs() ? move.end - start : flat(move.end - start)).norm() > 0.0)) {
        return inf;
    }
    double bound = slop;
    for (const Bezier& b : pieces) {
        bound = std::max(bound, piece_bound(b, carrier, target, 0));
        if (bound > target) return inf;
    }
    return bound;
}

int arc_plane(const BSpline& path) {
    if (path.is_planar()) return 170;
    const auto constant = [&](int k) {
        const double v = path.control_points().front()[k];
        return std::all_of(path.control_points().begin(), path.control_points().end(),
                           [&](const Vec3& p) { return std::abs(p[k] - v) <= tol::planar_z; });
    };
    if (constant(1)) return 180;
    if (constant(0)) return 190;
    return 0;
}

void arc_drawing(const BSpline& path, int plane, double tolerance, const std::function<void(const ArcMove&)>& move) {
    if (plane == 170) {
        Drawing(path, tolerance).draw(move);
        return;
    }
    // The plane's first axis, second axis and normal as x, y, z.
    const bool g18 = plane == 180;
    const auto in = [g18](const Vec3& p) { return g18 ? Vec3(p.z(), p.x(), p.y()) : Vec3(p.y(), p.z(), p.x()); };
    const auto out = [g18](const Vec3& q) { return g18 ? Vec3(q.y(), q.z(), q.x()) : Vec3(q.z(), q.x(), q.y()); };
    std::vector<Vec3> points;
    points.reserve(path.size());
    for (const Vec3& p : path.control_points()) points.push_back(in(p));
    const BSpline flat_path(path.degree(), path.knots(), std::move(points), 3);
    Drawing(flat_path, tolerance).draw([&](const ArcMove& m) {
        ArcMove o = m;
        o.end = out(m.end);
        o.center = out(m.center);
        move(o);
    });
}

std::optional<std::vector<ArcMove>> arc_moves(const BSpline& path, double tolerance) {
    const int plane = arc_plane(path);
    std::vector<ArcMove> moves;
    const auto keep = [&](const ArcMove& m) { moves.push_back(m); };
    if (plane != 0) {
        arc_drawing(path, plane, tolerance, keep);
        return moves;
    }
    try {
        Drawing(path, tolerance).draw(keep);
    } catch (const SolverFailure&) {
        return std::nullopt;
    }
    return moves;
}

int arc_decimals(double chord, bool inch, bool climbs) {
    int d = inch ? 5 : 4;
    while (d < 9 && arc_rounding_bound(d, inch, climbs) > 0.25 * chord) ++d;
    return d;
}

double arc_fit_tolerance(double chord, bool inch, bool climbs) {
    return chord - arc_rounding_bound(arc_decimals(chord, inch, climbs), inch, climbs);
}

double arc_rounding_bound(int decimals, bool inch, bool climbs) {
    const double unit = std::pow(10.0, -decimals) * (inch ? 25.4 : 1.0);
    const double delta = unit / std::numbers::sqrt2;
    // A climbing move's height at any angle is between its rounded ends': within half a unit.
    return 5.0 * delta + (climbs ? 0.5 * unit : 0.0);
}

}  // namespace tpsmooth::io::detail
