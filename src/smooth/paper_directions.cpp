// Section 3.3.1-3.3.3: direction vectors, eqs. 3.4-3.8.
#include <algorithm>
#include <cmath>

#include "tpsmooth/smooth/paper.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::smooth {
namespace {

Vec3 planar(const Vec3& v) { return Vec3(v.x(), v.y(), 0.0); }

// Unit vector, or zero when v has no length to speak of (coincident points).
Vec3 unit_or_zero(const Vec3& v) {
    const double len = std::hypot(v.x(), v.y());
    if (!(len > 0.0) || !std::isfinite(len)) return Vec3::Zero();
    return Vec3(v.x() / len, v.y() / len, 0.0);
}

// Eq. 3.5: normalized sum of the unit legs from Q_i to its two neighbours.
Vec3 bisector(std::span<const Vec3> q, std::size_t i) {
    const Vec3 a = unit_or_zero(q[i - 1] - q[i]);
    const Vec3 b = unit_or_zero(q[i + 1] - q[i]);
    const Vec3 sum = a + b;
    // |a + b| is about the turning angle: antiparallel legs (a straight
    // point) give no bisector, by the same test as a straight turn.
    if (!(std::hypot(sum.x(), sum.y()) > tol::straight_turn)) return Vec3::Zero();
    return unit_or_zero(sum);
}

// Eq. 3.4 at endpoint `e` whose tube leg is `leg`, heading for the line
// through `l1`, `l2` (the next two points).
Vec3 endpoint_direction(const Vec3& e, const Vec3& leg, const Vec3& l1, const Vec3& l2) {
    Vec3 dv = unit_or_zero(Vec3(leg.y(), -leg.x(), 0.0));
    const Vec3 line = unit_or_zero(l2 - l1);
    if (dv.isZero() || line.isZero()) return Vec3::Zero();
    // Signed distance of the line from e, measured along dv: the foot point
    // of e on the line, seen from e, projected on dv.
    const Vec3 rel = planar(e - l1);
    const Vec3 to_foot = line * rel.dot(line) - rel;
    const double along = to_foot.dot(dv);
    const double scale = std::max(rel.norm(), (l2 - l1).norm());
    if (!(std::abs(along) > tol::straight_turn * scale)) return Vec3::Zero();  // on the line
    return along < 0 ? Vec3(-dv) : dv;
}

}  // namespace

std::vector<Vec3> direction_vectors(std::span<const Vec3> points, const Categorization& categories,
                                    double alpha, bool fix_ends, const std::optional<EndLegs>& end_legs) {
    const std::size_t n = points.size();
    std::vector<Vec3> dv(n, Vec3::Zero());
    if (n < 3) return dv;  // two points: no line to head for (eq. 3.4 needs three)

    if (!fix_ends) {
        const Vec3 first_leg = end_legs ? end_legs->first : Vec3(points[1] - points[0]);
        const Vec3 last_leg = end_legs ? end_legs->last : Vec3(points[n - 2] - points[n - 1]);
        dv[0] = endpoint_direction(points[0], first_leg, points[1], points[2]);
        // The last leg runs backwards (Q_{n-2} - Q_{n-1}); (dY, -dX) of it
        // may point either way, the reversal test orients it.
        dv[n - 1] = endpoint_direction(points[n - 1], last_leg, points[n - 2], points[n - 3]);
    }

    for (std::size_t i = 1; i + 1 < n; ++i)
        if (categories.category[i] == Category::ripple) dv[i] = bisector(points, i);

    for (const SmoothGroup& g : categories.groups) {
        Vec3 apex_dv;
        if (g.apex1 == g.apex2) {
            apex_dv = bisector(points, g.apex1);  // single apex: as a ripple point
        } else {
            // Eq. 3.6: perpendicular to the line through both apexes,
            // reversed when the point after the second apex lies on its
            // negative side.
            const Vec3 d = points[g.apex2] - points[g.apex1];
            apex_dv = unit_or_zero(Vec3(-d.y(), d.x(), 0.0));
            const Vec3 after = planar(points[g.apex2 + 1] - points[g.apex1]);
            if (after.dot(apex_dv) < 0) apex_dv = -apex_dv;
        }
        for (std::size_t k = g.first; k <= g.last; ++k) {
            if (k == g.apex1 || k == g.apex2) {
                dv[k] = apex_dv;
                continue;
            }
            const Vec3 b = -bisector(points, k);  // preliminary B, reversed outwards
            const Vec3 c = alpha * apex_dv;       // eq. 3.7
            const Vec3 sum = b + c;               // eq. 3.8
            dv[k] = std::hypot(sum.x(), sum.y()) > tol::straight_turn ? unit_or_zero(sum) : Vec3::Zero();
        }
    }
    return dv;
}

}  // namespace tpsmooth::smooth
