#include "tpsmooth/bspline/arc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {
namespace {

constexpr double pi = std::numbers::pi;
// Samples per knot span in the error check. The error of a cubic through
// equally spaced arc points is a smooth function with one bump per span; 16
// samples resolve its maximum to a few per cent, which the factor-2 margin
// below covers.
constexpr int samples_per_span = 16;
// Upper bound on the number of spans: a full circle of radius 10^6 mm within
// 1e-4 mm takes 721, a turn of radius 10 mm 41 (400 helix turns fit, 224 of
// radius 100 mm). The bound keeps one arc's work and memory to that of 16384
// moves: a helix of 10^5 turns (P100000) or a DXF bulge of 10^17 (radius
// ~10^18 mm) is refused at once instead of taking seconds and gigabytes.
constexpr long max_spans = 1L << 14;
// Spans per radian a cubic needs within tolerance tol of radius r are about
// 0.36 (r / tol)^(1/4) (measured from 1e-3 to 1e9 mm at 1e-4); 0.3 of it is a
// lower bound, so an arc over max_spans by this estimate is over it in fact.
// The first count tried is 0.37 (r / tol)^(1/4) per radian, which most arcs
// pass at once (before: from 45 degrees per span, two or three refinements).
constexpr double spans_per_radian_lower = 0.3;
constexpr double spans_per_radian_first = 0.37;

double angle_at(const Arc& arc, double fraction) { return arc.start_angle + fraction * arc.sweep; }

// Unit tangent of the arc in the direction of travel.
Vec3 tangent_at(const Arc& arc, double fraction) {
    const double a = angle_at(arc, fraction);
    const Vec3 d(-arc.radius * std::sin(a) * arc.sweep, arc.radius * std::cos(a) * arc.sweep,
                 arc.z_end - arc.z_start);
    return d.normalized();
}

// An upper bound of the distance from p to the arc: the distance to the arc
// point at the angle of p (unwrapped near the expected fraction, then clamped
// to the sweep). Radial and helical errors combine in it.
double distance_bound(const Arc& arc, const Vec3& p, double expected_fraction) {
    const double expected = angle_at(arc, expected_fraction);
    const double actual = std::atan2(p.y() - arc.center.y(), p.x() - arc.center.x());
    const double diff = std::remainder(actual - expected, 2.0 * pi);  // in [-pi, pi]
    const double fraction = std::clamp(expected_fraction + diff / arc.sweep, 0.0, 1.0);
    return (p - arc.point_at(fraction)).norm();
}

void validate(const Arc& arc, double tolerance, int dimension) {
    if (!(arc.radius > 0.0) || !std::isfinite(arc.radius))
        throw InvalidArgument(fmt::format("arc radius {}, expected a finite radius > 0", arc.radius));
    if (!std::isfinite(arc.sweep) || arc.sweep == 0.0)
        throw InvalidArgument(fmt::format("arc sweep {} rad, expected a finite non-zero sweep", arc.sweep));
    if (!std::isfinite(arc.start_angle) || !arc.center.allFinite() || !std::isfinite(arc.z_start) ||
        !std::isfinite(arc.z_end))
        throw InvalidArgument("arc centre, start angle or z is not finite, expected finite values");
    if (!(tolerance > 0.0) || !std::isfinite(tolerance))
        throw InvalidArgument(fmt::format("arc tolerance {}, expected a finite tolerance > 0", tolerance));
    if (dimension == 2 && (arc.z_start != 0.0 || arc.z_end != 0.0))
        throw InvalidArgument(fmt::format("helical arc (z {} to {}) in a 2-D path, expected z = 0", arc.z_start,
                                          arc.z_end));
    const double length = std::hypot(arc.radius * arc.sweep, arc.z_end - arc.z_start);
    if (length < tol::same_point)
        throw InvalidArgument(fmt::format("arc length {} mm, expected at least {} mm", length, tol::same_point));
}

std::string too_many_pieces(const Arc& arc, double tolerance, const std::string& count) {
    return fmt::format("arc of radius {:.6g} mm over {:.6g} turn(s) needs {} cubic pieces within {} mm, expected "
                       "at most {} (split it into shorter arcs)",
                       arc.radius, std::abs(arc.sweep) / (2.0 * pi), count, tolerance, max_spans);
}

}  // namespace

Vec3 Arc::point_at(double fraction) const {
    const double a = angle_at(*this, fraction);
    return Vec3(center.x() + radius * std::cos(a), center.y() + radius * std::sin(a),
                z_start + fraction * (z_end - z_start));
}

BSpline arc_to_cubic(const Arc& arc, double tolerance, int dimension) {
    validate(arc, tolerance, dimension);
    const InterpolationEnds ends{tangent_at(arc, 0.0), tangent_at(arc, 1.0)};
    // |sweep| (r / tol)^(1/4): pieces are this times a per-radian constant.
    const double scale = std::abs(arc.sweep) * std::pow(arc.radius / tolerance, 0.25);
    const double needed = std::max(std::abs(arc.sweep) / (pi / 4.0), spans_per_radian_lower * scale);
    if (needed > static_cast<double>(max_spans))
        throw Unsupported(too_many_pieces(arc, tolerance, fmt::format("at least {:.0f}", std::ceil(needed))));
    // Start at the first estimate (and at most 45 degrees per span); grow
    // until the check passes.
    const double first = std::max(needed, spans_per_radian_first * scale);
    long spans = std::max(1L, std::min(max_spans, static_cast<long>(std::ceil(first))));
    double previous_worst = std::numeric_limits<double>::infinity();
    for (;;) {
        std::vector<Vec3> points;
        points.reserve(static_cast<std::size_t>(spans) + 1);
        for (long i = 0; i <= spans; ++i) points.push_back(arc.point_at(static_cast<double>(i) / spans));
        // Equal angles give equal chords, so the spline's parameter is
        // proportional to the fraction of the sweep at every knot.
        BSpline s = interpolate_cubic(points, dimension, ends);
        if (s.size() != static_cast<std::size_t>(spans) + 3)
            throw InvalidArgument(fmt::format("arc of {} mm split into {} pieces has repeated points, expected "
                                              "pieces longer than {} mm",
                                              arc.radius * std::abs(arc.sweep), spans, tol::same_point));
        // Error check: sample each span densely and bound the distance to the
        // true arc (distance_bound); require the sampled maximum to stay
        // within half the tolerance, the margin for the unsampled bump.
        double worst = 0.0;
        const double t0 = s.t_min();
        const double range = s.t_max() - t0;
        const long samples = spans * samples_per_span;
        for (long j = 1; j < samples; ++j) {
            const double f = static_cast<double>(j) / static_cast<double>(samples);
            worst = std::max(worst, distance_bound(arc, s.eval(t0 + f * range), f));
        }
        const double target = 0.5 * tolerance;
        if (worst <= target) return s;
        // Growing by half cuts the error about fivefold (spans^-4); when it no
        // longer halves, rounding of the coordinates dominates and more spans
        // cannot help.
        if (spans >= max_spans && worst <= 0.5 * previous_worst)
            throw Unsupported(too_many_pieces(arc, tolerance, fmt::format("more than {}", max_spans)));
        if (worst > 0.5 * previous_worst)
            throw Unsupported(fmt::format("arc tolerance {} mm is unreachable for radius {} mm (error {} mm with {} "
                                          "pieces), expected a larger tolerance",
                                          tolerance, arc.radius, worst, spans));
        previous_worst = worst;
        // Aim 10 % past the predicted count (fewer knots than plain doubling),
        // and grow by at least half.
        const double predicted = static_cast<double>(spans) * std::pow(worst / target, 0.25) * 1.1;
        const long at_least = spans + std::max(1L, spans / 2);
        // (clamped as a double: a hopeless first try predicts beyond any long)
        const auto aim = static_cast<long>(std::ceil(std::min(predicted, static_cast<double>(max_spans))));
        spans = std::min({std::max(aim, at_least), 16 * spans, max_spans});
    }
}

}  // namespace tpsmooth
