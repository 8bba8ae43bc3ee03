#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "tpsmooth/bspline/arc.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

using tpsmooth::Arc;
using tpsmooth::arc_to_cubic;
using tpsmooth::BSpline;
using tpsmooth::InvalidArgument;
using tpsmooth::Vec3;

namespace {

constexpr double pi = std::numbers::pi;

struct Deviation {
    double radial = 0.0;   // max | |p - c|_xy - r |
    double helical = 0.0;  // max |z - z(angle)|
    double outside = 0.0;  // how far (rad) the angle leaves the sweep
};

// Closed-form check, independent of the library's own error check: 400
// samples per span, the radius and height measured against the circle
// x^2 + y^2 = r^2 and z linear in the unwrapped angle.
Deviation deviation(const BSpline& s, const Arc& arc) {
    Deviation d;
    const auto br = s.breakpoints();
    double prev_angle = arc.start_angle;
    for (std::size_t k = 0; k + 1 < br.size(); ++k) {
        for (int j = 0; j <= 400; ++j) {
            const double t = br[k] + (br[k + 1] - br[k]) * j / 400.0;
            const Vec3 p = s.eval(t);
            const double dx = p.x() - arc.center.x();
            const double dy = p.y() - arc.center.y();
            d.radial = std::max(d.radial, std::abs(std::hypot(dx, dy) - arc.radius));
            double a = std::atan2(dy, dx);
            a = prev_angle + std::remainder(a - prev_angle, 2.0 * pi);  // unwrap: steps are small
            prev_angle = a;
            const double f = (a - arc.start_angle) / arc.sweep;
            d.outside = std::max({d.outside, -f * std::abs(arc.sweep), (f - 1.0) * std::abs(arc.sweep)});
            const double z = arc.z_start + std::clamp(f, 0.0, 1.0) * (arc.z_end - arc.z_start);
            d.helical = std::max(d.helical, std::abs(p.z() - z));
        }
    }
    return d;
}

Vec3 arc_tangent(const Arc& arc, double f) {
    const double a = arc.start_angle + f * arc.sweep;
    return Vec3(-std::sin(a) * arc.radius * arc.sweep, std::cos(a) * arc.radius * arc.sweep,
                arc.z_end - arc.z_start)
        .normalized();
}

}  // namespace

TEST(Arc, PointAtHandValues) {
    // Quarter circle r = 2 about (1, 1) from 0 rad, CCW: fraction 0.5 is at 45 degrees.
    const Arc arc{Vec3(1, 1, 0), 2.0, 0.0, pi / 2, 0.0, 4.0};
    EXPECT_NEAR((arc.point_at(0.0) - Vec3(3, 1, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((arc.point_at(1.0) - Vec3(1, 3, 4)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((arc.point_at(0.5) - Vec3(1 + std::sqrt(2.0), 1 + std::sqrt(2.0), 2)).norm(), 0.0, 1e-15);
}

TEST(Arc, WithinToleranceEndsExactCcwAndCw) {
    // Given arcs CCW and CW, large and small, when turned into cubics at the G-code
    // tolerance, then the closed-form deviation is <= tolerance, the ends are exact
    // and the end tangents are the arc's.
    const double tol = tpsmooth::tol::arc_to_cubic;
    const std::vector<Arc> arcs{
        {Vec3(0, 0, 0), 10.0, 0.3, 2.0, 0, 0},        // CCW (G3)
        {Vec3(5, -2, 0), 250.0, 1.0, -2.5, 0, 0},     // CW (G2), large radius
        {Vec3(0, 0, 0), 0.5, -1.0, 0.2, 0, 0},        // small
        {Vec3(1, 2, 0), 3.0, pi, -pi / 2, 0, 0},      // quarter CW
    };
    for (const Arc& arc : arcs) {
        const BSpline s = arc_to_cubic(arc, tol);
        EXPECT_EQ(s.degree(), 3);
        EXPECT_EQ(s.dimension(), 2);
        EXPECT_EQ(s.front(), arc.point_at(0.0));
        EXPECT_EQ(s.back(), arc.point_at(1.0));
        const Deviation d = deviation(s, arc);
        EXPECT_LE(d.radial, tol) << arc.radius;
        EXPECT_LE(d.outside, 1e-12);
        const Vec3 t0 = s.derivative_at(s.t_min(), 1).normalized();
        const Vec3 t1 = s.derivative_at(s.t_max(), 1).normalized();
        EXPECT_LE((t0 - arc_tangent(arc, 0.0)).norm(), 1e-12);
        EXPECT_LE((t1 - arc_tangent(arc, 1.0)).norm(), 1e-12);
        // Direction of travel: (p - c) x r' has the sign of the sweep.
        const Vec3 mid = s.eval(0.5 * (s.t_min() + s.t_max()));
        const Vec3 turn = (mid - arc.center).cross(s.derivative_at(0.5 * (s.t_min() + s.t_max()), 1));
        EXPECT_GT(turn.z() * arc.sweep, 0.0);
    }
}

TEST(Arc, TighterToleranceIsMet) {
    // Given tolerances from 1e-2 to 1e-7 mm on r = 50, then each is met.
    const Arc arc{Vec3(0, 0, 0), 50.0, 0.0, 3.0, 0, 0};
    for (double tol : {1e-2, 1e-4, 1e-7}) {
        const BSpline s = arc_to_cubic(arc, tol);
        EXPECT_LE(deviation(s, arc).radial, tol) << tol;
    }
}

TEST(Arc, FullCircle) {
    // Given a full CCW circle, then it is within tolerance and returns to its start
    // (up to the rounding of cos/sin at start + 2 pi).
    const Arc arc{Vec3(2, 3, 0), 7.0, 0.25, 2 * pi, 0, 0};
    const BSpline s = arc_to_cubic(arc, 1e-4);
    EXPECT_LE((s.back() - s.front()).norm(), 1e-13);
    const Deviation d = deviation(s, arc);
    EXPECT_LE(d.radial, 1e-4);
    EXPECT_LE(d.outside, 1e-12);
}

TEST(Arc, HelixZIsLinearInTheAngle) {
    // Given a helix (1.5 turns CW, z from 1 to -2), then z follows the angle linearly
    // within tolerance, and the 3-D end tangents are the helix's.
    const Arc arc{Vec3(0, 0, 0), 4.0, 0.0, -3 * pi, 1.0, -2.0};
    const BSpline s = arc_to_cubic(arc, 1e-4, 3);
    EXPECT_EQ(s.dimension(), 3);
    const Deviation d = deviation(s, arc);
    EXPECT_LE(std::hypot(d.radial, d.helical), 1e-4);
    EXPECT_EQ(s.back(), arc.point_at(1.0));
    EXPECT_LE((s.derivative_at(s.t_min(), 1).normalized() - arc_tangent(arc, 0.0)).norm(), 1e-12);
    EXPECT_LE((s.derivative_at(s.t_max(), 1).normalized() - arc_tangent(arc, 1.0)).norm(), 1e-12);
    EXPECT_GT(std::abs(arc_tangent(arc, 0.0).z()), 0.01);  // the tangent really is 3-D
}

TEST(Arc, TinyArc) {
    // Given an arc of length 1e-7 mm (r = 1e-3, sweep 1e-4), then one span suffices and
    // it is within tolerance.
    const Arc arc{Vec3(0, 0, 0), 1e-3, 0.5, 1e-4, 0, 0};
    const BSpline s = arc_to_cubic(arc, 1e-4);
    EXPECT_EQ(s.span_count(), 1u);
    EXPECT_EQ(s.back(), arc.point_at(1.0));
    EXPECT_LE(deviation(s, arc).radial, 1e-12);
}

TEST(Arc, BadArcsThrow) {
    EXPECT_THROW(arc_to_cubic(Arc{Vec3(0, 0, 0), 0.0, 0.0, 1.0}, 1e-4), InvalidArgument);
    EXPECT_THROW(arc_to_cubic(Arc{Vec3(0, 0, 0), 1.0, 0.0, 0.0}, 1e-4), InvalidArgument);
    EXPECT_THROW(arc_to_cubic(Arc{Vec3(0, 0, 0), 1.0, 0.0, 1.0}, 0.0), InvalidArgument);
    EXPECT_THROW(arc_to_cubic(Arc{Vec3(0, 0, 0), 1.0, 0.0, 1.0, 0.0, 1.0}, 1e-4, 2), InvalidArgument);
}

TEST(Arc, UnreachableToleranceThrows) {
    // Given 1e-14 mm on r = 1000 mm (below the rounding of the coordinates, ~1e-13),
    // then Unsupported rather than an endless refinement.
    EXPECT_THROW(arc_to_cubic(Arc{Vec3(0, 0, 0), 1000.0, 0.0, 3.0}, 1e-14), tpsmooth::Unsupported);
}

TEST(Arc, ArcsOverTheirPieceBoundAreRefusedWithTheirCount) {
    const auto refusal = [](double radius, double turns) -> std::string {
        try {
            (void)arc_to_cubic(Arc{Vec3(0, 0, 0), radius, 0.0, turns * 2 * pi}, 1e-4);
        } catch (const tpsmooth::Unsupported& e) {
            return e.what();
        }
        return "no throw";
    };
    // A full circle of radius 1e9 mm takes about 4100 pieces within 1e-4 mm
    // (see the measurement in arc.cpp), so 20 turns take 82000 > 16384:
    // refused at once by the lower estimate 0.3 (r / tol)^(1/4) per radian:
    // 0.3 * 40 pi * 10^(13/4) = 67039.4.
    EXPECT_EQ(refusal(1e9, 20), "arc of radius 1e+09 mm over 20 turn(s) needs at least 67040 cubic pieces "
                                "within 0.0001 mm, expected at most 16384 (split it into shorter arcs)");
    // 2049 turns of a tiny circle need 8 pieces each (45 degrees): 16392.
    EXPECT_NE(refusal(1e-3, 2049), "no throw");
    // 4.5 turns at 1e9 mm pass the estimate (15084) and reach the bound while
    // refining (4 turns just fit: 16384 pieces).
    EXPECT_EQ(refusal(1e9, 4.5), "arc of radius 1e+09 mm over 4.5 turn(s) needs more than 16384 cubic pieces "
                                 "within 0.0001 mm, expected at most 16384 (split it into shorter arcs)");
    // 3 turns (12403 pieces) fit.
    const BSpline s = arc_to_cubic(Arc{Vec3(0, 0, 0), 1e9, 0.0, 3 * 2 * pi}, 1e-4);
    EXPECT_LE(s.span_count(), 16384u);
    EXPECT_GE(s.span_count(), 3u * 3600u);
}

TEST(Arc, HopelessRoundingIsRefusedWithoutOverflow) {
    // Fuzz finding: a centre at 1e100 mm leaves the points nothing but
    // rounding (ulp ~1e84), so the first try (16 pieces: 0.37 pi (3e4)^(1/4)
    // = 15.3) predicted ~1e23 pieces, beyond a long (undefined behaviour
    // before the clamp; on x86 it became LONG_MIN and the second try had 24
    // pieces). Clamped, the second try grows by the 16x cap: 256 pieces.
    try {
        (void)arc_to_cubic(Arc{Vec3(1e100, 5, 0), 3.0, -pi / 2, pi}, 1e-4);
        FAIL() << "no throw";
    } catch (const tpsmooth::Unsupported& e) {
        EXPECT_NE(std::string(e.what()).find("mm with 256 pieces), expected a larger tolerance"), std::string::npos)
            << e.what();
    }
}
