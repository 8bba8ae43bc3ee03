// The Bezier segment: de Casteljau evaluation, splitting, elevation, hull bound.
#include <gtest/gtest.h>

#include <random>

#include "tpsmooth/bspline/bezier.hpp"

using tpsmooth::Bezier;
using tpsmooth::Vec3;

namespace {

Bezier random_bezier(std::mt19937& rng, int degree) {
    std::uniform_real_distribution<double> coord(-10.0, 10.0);
    Bezier b;
    for (int i = 0; i <= degree; ++i) b.points.emplace_back(coord(rng), coord(rng), coord(rng));
    b.t0 = 2.0;
    b.t1 = 5.0;
    return b;
}

// Bernstein form, a second method: sum C(n,i) u^i (1-u)^(n-i) P_i.
Vec3 bernstein(const Bezier& b, double u) {
    const int n = b.degree();
    Vec3 s = Vec3::Zero();
    double binom = 1.0;
    for (int i = 0; i <= n; ++i) {
        s += binom * std::pow(u, i) * std::pow(1 - u, n - i) * b.points[static_cast<std::size_t>(i)];
        binom = binom * (n - i) / (i + 1);
    }
    return s;
}

}  // namespace

TEST(Bezier, QuadraticByHand) {
    // (0,0), (1,2), (2,0) at u = 0.5: 0.25 P0 + 0.5 P1 + 0.25 P2 = (1, 1)
    const Bezier b{{Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(2, 0, 0)}};
    EXPECT_DOUBLE_EQ(b.eval(0.5).x(), 1.0);
    EXPECT_DOUBLE_EQ(b.eval(0.5).y(), 1.0);
    EXPECT_EQ(b.eval(0.0), b.points.front());
    EXPECT_EQ(b.eval(1.0), b.points.back());
    EXPECT_EQ(b.degree(), 2);
}

TEST(Bezier, DeCasteljauMatchesBernsteinForm) {
    std::mt19937 rng(7);
    for (int degree = 1; degree <= 7; ++degree) {
        const Bezier b = random_bezier(rng, degree);
        for (int i = 0; i <= 20; ++i)
            EXPECT_LT((b.eval(i / 20.0) - bernstein(b, i / 20.0)).norm(), 1e-12) << degree;
    }
}

TEST(Bezier, SplitHalvesKeepTheCurveAndTheRanges) {
    std::mt19937 rng(8);
    for (int degree = 1; degree <= 7; ++degree) {
        const Bezier b = random_bezier(rng, degree);
        const double s = 0.3;
        const auto [left, right] = b.split(s);
        EXPECT_DOUBLE_EQ(left.t0, 2.0);
        EXPECT_DOUBLE_EQ(left.t1, 2.9);  // 2 + 0.3 * 3
        EXPECT_DOUBLE_EQ(right.t0, 2.9);
        EXPECT_DOUBLE_EQ(right.t1, 5.0);
        for (int i = 0; i <= 20; ++i) {
            const double u = i / 20.0;
            EXPECT_LT((left.eval(u) - b.eval(s * u)).norm(), 1e-12);
            EXPECT_LT((right.eval(u) - b.eval(s + (1 - s) * u)).norm(), 1e-12);
        }
    }
}

TEST(Bezier, ElevationKeepsTheCurve) {
    std::mt19937 rng(9);
    for (int degree = 1; degree <= 6; ++degree) {
        const Bezier b = random_bezier(rng, degree);
        const Bezier e = b.elevated();
        EXPECT_EQ(e.degree(), degree + 1);
        for (int i = 0; i <= 20; ++i) EXPECT_LT((e.eval(i / 20.0) - b.eval(i / 20.0)).norm(), 1e-12);
    }
    // By hand: line (0,0)-(2,0) elevated gets its midpoint (1,0) as middle point
    const Bezier line{{Vec3(0, 0, 0), Vec3(2, 0, 0)}};
    EXPECT_EQ(line.elevated().points[1], Vec3(1, 0, 0));
}

TEST(Bezier, MaxPointNormBoundsTheCurve) {
    // By hand: (3,4) has norm 5, the largest of the three
    const Bezier b{{Vec3(0, 0, 0), Vec3(3, 4, 0), Vec3(1, 0, 0)}};
    EXPECT_DOUBLE_EQ(b.max_point_norm(), 5.0);
    std::mt19937 rng(10);
    for (int degree = 1; degree <= 7; ++degree) {
        const Bezier r = random_bezier(rng, degree);
        for (int i = 0; i <= 100; ++i) EXPECT_LE(r.eval(i / 100.0).norm(), r.max_point_norm() + 1e-12);
    }
}
