#include "io/curve_rounding.hpp"

#include <cmath>
#include <utility>

#include "io/g1_drawing.hpp"
#include "io/gcode/reader.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io::detail {

int curve_decimals(double chord, bool inch) { return grid_decimals(2, chord, inch); }

double curve_rounding_bound(int decimals, bool inch) { return grid_rounding_bound(2, decimals, inch); }

bool straight_segment(const Bezier& b) {
    const Vec3 a = b.points.front(), d = b.points.back() - a;
    const double len2 = d.squaredNorm();
    if (!(len2 > 0)) return false;
    for (const Vec3& q : b.points) {
        const double t = (q - a).dot(d) / len2;
        if (t < -1e-12 || t > 1.0 + 1e-12 || (q - (a + t * d)).norm() > tol::same_point) return false;
    }
    return true;
}

RoundedChain rounded_chain(const std::vector<Vec3>& points, int decimals, bool inch) {
    const double unit_mm = inch ? 25.4 : 1.0;
    const double per_unit = std::pow(10.0, decimals);
    const double far = 1e4 * unit_mm / per_unit;
    const std::size_t n = points.size();
    RoundedChain c{points, std::vector<bool>(n, false)};
    if (n == 0) return c;
    c.exact.front() = c.exact.back() = true;
    if (n > 2) {
        if (!((points[1] - points[0]).norm() > far)) c.exact[1] = true;
        if (!((points[n - 1] - points[n - 2]).norm() > far)) c.exact[n - 2] = true;
    }
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 q = points[i];
        for (int k = 0; k < 2; ++k) q[k] = std::round(q[k] / unit_mm * per_unit) / per_unit * unit_mm;
        // A point kept exact that is on the grid already (to tol::same_point) is a grid point.
        if (!c.exact[i] || (q - points[i]).norm() <= tol::same_point) c.points[i] = q, c.exact[i] = false;
    }
    return c;
}

namespace {

DrawnTurns turns_of(const Bezier& b, double break_deg) {
    const auto n = b.points.size();
    std::vector<double> knots(n, 0.0);
    knots.resize(2 * n, 1.0);
    Piece piece{.is_line = false, .start = b.points.front(), .end = b.points.back(),
                .spline = BSpline(b.degree(), std::move(knots), b.points, 3), .arc = false, .arc_geometry = std::nullopt};
    return drawn_turns(piece, break_deg);
}

}  // namespace

bool reads_back_alike(const std::vector<Bezier>& exact, const std::vector<Bezier>& rounded, int decimals, bool inch,
                      double break_deg) {
    if (exact.size() != rounded.size()) return false;
    constexpr double spare = 0.01;  // degrees
    // A move shorter than 100 units has a direction rounding can turn by over half a degree.
    const double min_leg = 100.0 * std::pow(10.0, -decimals) * (inch ? 25.4 : 1.0);
    const auto same_side = [&](double a, double b, double limit) {
        return std::abs(a - limit) > spare && std::abs(b - limit) > spare && (a > limit) == (b > limit);
    };
    Vec3 end_exact = Vec3::Zero(), end_rounded = Vec3::Zero();
    for (std::size_t k = 0; k < exact.size(); ++k) {
        const std::vector<Vec3>& e = exact[k].points;
        const std::vector<Vec3>& r = rounded[k].points;
        if (e.size() != r.size()) return false;
        Vec3 start_e, start_r, stop_e, stop_r;
        if (straight_segment(exact[k])) {  // a G1 between the rounded ends
            start_e = stop_e = e.back() - e.front();
            start_r = stop_r = r.back() - r.front();
            if (!(start_r.norm() > min_leg) && start_r != start_e) return false;
        } else {
            if (straight_segment(rounded[k])) return false;
            for (std::size_t i = 0; i + 1 < e.size(); ++i) {
                const Vec3 le = e[i + 1] - e[i], lr = r[i + 1] - r[i];
                if (lr == le) continue;  // both ends exact
                if (!(le.norm() > 0.0) || !(lr.norm() > min_leg)) return false;
            }
            // The reader's own reading of the piece: its end directions, and where it cuts it.
            if (!same_side(polygon_turning_deg(e), polygon_turning_deg(r), 90.0)) return false;
            const DrawnTurns te = turns_of(exact[k], break_deg), tr = turns_of(rounded[k], break_deg);
            if (te.cuts.size() != tr.cuts.size() || !te.start || !tr.start || !te.end || !tr.end) return false;
            start_e = *te.start, stop_e = *te.end, start_r = *tr.start, stop_r = *tr.end;
        }
        if (k > 0 &&
            !same_side(turning_angle_deg(end_exact, start_e), turning_angle_deg(end_rounded, start_r), break_deg))
            return false;
        end_exact = stop_e, end_rounded = stop_r;
    }
    return true;
}

}  // namespace tpsmooth::io::detail
