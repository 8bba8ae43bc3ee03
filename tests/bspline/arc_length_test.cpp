#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "tpsmooth/bspline/arc.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

using tpsmooth::Arc;
using tpsmooth::arc_length;
using tpsmooth::ArcLengthMap;
using tpsmooth::BSpline;
using tpsmooth::Vec3;

namespace {

constexpr double pi = std::numbers::pi;

// Composite Simpson on |r'| with `per_span` intervals in each span: a second,
// independent quadrature (error ~ h^4) used as the high-order reference.
double simpson_length(const BSpline& s, int per_span) {
    const auto br = s.breakpoints();
    double total = 0.0;
    for (std::size_t k = 0; k + 1 < br.size(); ++k) {
        const double h = (br[k + 1] - br[k]) / per_span;
        double sum = 0.0;
        for (int i = 0; i <= per_span; ++i) {
            const double w = (i == 0 || i == per_span) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
            sum += w * s.derivative_at(br[k] + i * h, 1).norm();
        }
        total += sum * h / 3.0;
    }
    return total;
}

// A 3-D helix-like cubic: control points on a helix, uneven knots (seeded).
BSpline wavy_3d() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> gap(0.2, 3.0);
    std::vector<double> interior;
    double u = 0.0;
    for (int i = 0; i < 8; ++i) interior.push_back(u += gap(rng));
    const double end = u + gap(rng);
    const auto knots = tpsmooth::clamped_knots(3, 0.0, end, interior);
    std::vector<Vec3> pts;
    for (std::size_t i = 0; i < interior.size() + 4; ++i) {
        const double a = 0.7 * static_cast<double>(i);
        pts.emplace_back(5 * std::cos(a), 5 * std::sin(a), 0.8 * static_cast<double>(i));
    }
    return BSpline(3, knots, pts, 3);
}

}  // namespace

TEST(ArcLength, StraightLineAnyDegreeAnySpeed) {
    // Given control points unevenly spaced along one line in order (so the speed varies
    // but never reverses), degrees 1..5 on uneven knots, then the length is the distance
    // between the ends (closed form).
    const Vec3 a(1, -2, 3);
    const Vec3 dir = Vec3(3, 4, 12) / 13.0;
    for (int p = 1; p <= 5; ++p) {
        const std::vector<double> interior{0.1, 0.15, 2.0, 5.5};
        const auto knots = tpsmooth::clamped_knots(p, 0.0, 7.0, interior);
        std::vector<Vec3> pts;
        double s = 0.0;
        for (std::size_t i = 0; i < interior.size() + static_cast<std::size_t>(p) + 1; ++i) {
            pts.push_back(a + s * dir);
            s += (i % 2 == 0) ? 0.3 : 4.0;
        }
        const BSpline line(p, knots, pts, 3);
        const double expected = (pts.back() - pts.front()).norm();
        EXPECT_NEAR(arc_length(line), expected, 1e-10 * expected) << "degree " << p;
        const ArcLengthMap map(line);
        EXPECT_NEAR(map.length(), expected, 1e-10 * expected);
        // Inside the range: the distance between the two curve points.
        EXPECT_NEAR(arc_length(line, 0.12, 3.3), (line.eval(3.3) - line.eval(0.12)).norm(), 1e-10 * expected);
    }
}

TEST(ArcLength, ParabolaClosedForm) {
    // Given y = x^2, x in [0, 2], as the quadratic Bezier (0,0), (1,0), (2,4), then its
    // length is (X/2) sqrt(1 + 4X^2) + asinh(2X)/4 at X = 2 (closed form), to 1e-9 relative;
    // split into 3 spans by knot insertion it is the same.
    const double X = 2.0;
    const double expected = 0.5 * X * std::sqrt(1 + 4 * X * X) + 0.25 * std::asinh(2 * X);
    const BSpline par(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 4, 0)});
    EXPECT_NEAR(arc_length(par), expected, 1e-9 * expected);
    const BSpline split = par.insert_knot(0.3).insert_knot(0.8);
    EXPECT_EQ(split.span_count(), 3u);
    EXPECT_NEAR(arc_length(split), expected, 1e-9 * expected);
    // Partial: x in [0, 1] is t in [0, 0.5]; closed form at X = 1.
    const double half = 0.5 * std::sqrt(5.0) + 0.25 * std::asinh(2.0);
    EXPECT_NEAR(arc_length(par, 0.0, 0.5), half, 1e-9 * half);
    EXPECT_NEAR(ArcLengthMap(split).s_at(0.5), half, 1e-9 * half);
}

TEST(ArcLength, CuspIsIntegrated) {
    // Given the quadratic x(t) = 2t(1 - t) + 0.3 t^2 (control x 0, 1, 0.3), which runs out
    // to x* = 1/1.7 at t* = 1/1.7 (x' = 2 - 3.4t = 0, off the span's midpoint, so no
    // halving lands on the kink of |r'|) and back to 0.3, then its length is
    // x* + (x* - 0.3) = 2/1.7 - 0.3 (hand computation).
    const BSpline back(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.3, 0, 0)});
    const double expected = 2.0 / 1.7 - 0.3;
    EXPECT_NEAR(arc_length(back), expected, 1e-9 * expected);
}

TEST(ArcLength, CubicArcMatchesRTheta) {
    // Given a quarter circle r = 10 as a cubic within 1e-4 mm, then its length is
    // r * pi / 2 within that tolerance (the cubic is within it of the circle).
    const double r = 10.0;
    const BSpline s = tpsmooth::arc_to_cubic(Arc{Vec3(0, 0, 0), r, 0.0, pi / 2}, 1e-4);
    EXPECT_NEAR(arc_length(s), r * pi / 2, 1e-4);
}

TEST(ArcLength, HelixLikeCurveMatchesSimpson) {
    // Given a 3-D cubic on uneven knots, then adaptive Gauss-Legendre agrees with
    // composite Simpson on 20000 intervals per span (error ~1e-15 relative) to 1e-10.
    const BSpline s = wavy_3d();
    const double ref = simpson_length(s, 20000);
    EXPECT_NEAR(arc_length(s), ref, 1e-10 * ref);
    EXPECT_NEAR(ArcLengthMap(s).length(), ref, 1e-10 * ref);
}

TEST(ArcLength, MapRoundTrips) {
    // Given the 3-D curve's map, then t_at(s_at(t)) = t, s_at(t_at(s)) = s, s_at is
    // increasing, s_at(t) equals arc_length(t_min, t), and the ends map to the ends.
    const BSpline s = wavy_3d();
    const ArcLengthMap map(s);
    EXPECT_DOUBLE_EQ(map.s_at(s.t_min()), 0.0);
    EXPECT_DOUBLE_EQ(map.s_at(s.t_max()), map.length());
    EXPECT_DOUBLE_EQ(map.t_at(0.0), s.t_min());
    EXPECT_DOUBLE_EQ(map.t_at(map.length()), s.t_max());
    EXPECT_DOUBLE_EQ(map.t_at(-1.0), s.t_min());
    EXPECT_DOUBLE_EQ(map.t_at(map.length() + 1.0), s.t_max());
    double prev = -1.0;
    for (int i = 0; i <= 500; ++i) {
        const double t = s.t_min() + (s.t_max() - s.t_min()) * i / 500.0;
        const double len = map.s_at(t);
        EXPECT_GT(len, prev);
        prev = len;
        EXPECT_NEAR(len, arc_length(s, s.t_min(), t), 1e-10 * map.length());
        // The speed is >= ~1 here, so |dt| <= |ds| / speed.
        EXPECT_NEAR(map.t_at(len), t, 1e-10) << t;
    }
    for (int i = 0; i <= 500; ++i) {
        const double target = map.length() * i / 500.0;
        EXPECT_NEAR(map.s_at(map.t_at(target)), target, tpsmooth::tol::arc_length_inverse) << target;
    }
}

TEST(ArcLength, OutOfRangeThrows) {
    const BSpline s = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
    EXPECT_THROW(arc_length(s, 0.5, 0.2), tpsmooth::InvalidArgument);
    EXPECT_THROW(arc_length(s, -0.1, 0.2), tpsmooth::InvalidArgument);
    EXPECT_DOUBLE_EQ(arc_length(s, 0.25, 0.75), 0.5);
}
