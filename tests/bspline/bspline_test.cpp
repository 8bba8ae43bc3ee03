// The BSpline value type: de Boor against hand values, and every exact
// transformation (insertion, refinement, Bezier decomposition, elevation,
// reversal, concatenation) keeps the curve; derivatives against differences.
#include <gtest/gtest.h>

#include "support/random_spline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;

namespace {

constexpr unsigned kSeed = 1234;
constexpr int kPerDegree = 25;  // random splines per degree (adjustable)

using tpsmooth::test::random_spline;

// Largest |a(t) - b(t)| over 201 parameter-uniform samples (and every knot).
double max_gap(const BSpline& a, const BSpline& b) {
    double m = 0.0;
    for (int i = 0; i <= 200; ++i) {
        const double t = a.t_min() + (a.t_max() - a.t_min()) * i / 200.0;
        m = std::max(m, (a.eval(t) - b.eval(t)).norm());
    }
    for (const double t : a.knots()) m = std::max(m, (a.eval(t) - b.eval(t)).norm());
    return m;
}

template <class F>
void for_random_splines(unsigned seed, int min_degree, F f) {
    std::mt19937 rng(seed);
    for (int degree = min_degree; degree <= 7; ++degree)
        for (int c = 0; c < kPerDegree; ++c) f(random_spline(rng, degree, c % 2 ? 3 : 2), rng);
}

}  // namespace

TEST(BSpline, LineEvaluatesToHandValues) {
    const BSpline s = BSpline::line(Vec3(0, 0, 0), Vec3(2, 4, 0));
    EXPECT_DOUBLE_EQ(s.eval(0.25).x(), 0.5);
    EXPECT_DOUBLE_EQ(s.eval(0.25).y(), 1.0);
}

TEST(BSpline, DeBoorMatchesHandComputedBasis) {
    // Quadratic, knots u0..u6 = [0,0,0,1,2,2,2], points (0,0),(1,2),(3,2),(4,0).
    // Cox-de Boor at t = 0.5 (span [u2, u3) = [0, 1)):
    //   N_{2,0} = 1;  N_{1,1} = (u3 - t)/(u3 - u2) = 0.5,  N_{2,1} = (t - u2)/(u3 - u2) = 0.5
    //   N_{0,2} = (u3 - t)/(u3 - u1) N_{1,1} = 0.5 * 0.5 = 0.25
    //   N_{1,2} = (t - u1)/(u3 - u1) N_{1,1} + (u4 - t)/(u4 - u2) N_{2,1} = 0.25 + 0.75 * 0.5 = 0.625
    //   N_{2,2} = (t - u2)/(u4 - u2) N_{2,1} = 0.25 * 0.5 = 0.125          (sum 1)
    //   C(0.5) = 0.25 (0,0) + 0.625 (1,2) + 0.125 (3,2) = (1, 1.5)
    // At t = 1.5 (span [1, 2)): N_{3,0} = 1; N_{2,1} = 0.5, N_{3,1} = 0.5;
    //   N_{1,2} = (u4 - t)/(u4 - u2) N_{2,1} = 0.125,
    //   N_{2,2} = (t - u2)/(u4 - u2) N_{2,1} + (u5 - t)/(u5 - u3) N_{3,1} = 0.375 + 0.25 = 0.625,
    //   N_{3,2} = (t - u3)/(u5 - u3) N_{3,1} = 0.25
    //   C(1.5) = 0.125 (1,2) + 0.625 (3,2) + 0.25 (4,0) = (3, 1.5)
    // At the knot t = 1: N_{2,1} = 1, so N_{1,2} = N_{2,2} = 0.5: C(1) = (2, 2).
    const BSpline s(2, {0, 0, 0, 1, 2, 2, 2}, {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 2, 0), Vec3(4, 0, 0)});
    const auto expect = [&](double t, double x, double y) {
        EXPECT_NEAR(s.eval(t).x(), x, 1e-15) << t;
        EXPECT_NEAR(s.eval(t).y(), y, 1e-15) << t;
    };
    expect(0.5, 1.0, 1.5);
    expect(1.5, 3.0, 1.5);
    expect(1.0, 2.0, 2.0);
    expect(0.0, 0.0, 0.0);  // clamped ends interpolate the end points
    expect(2.0, 4.0, 0.0);
    expect(-1.0, 0.0, 0.0);  // t is clamped to the range
    expect(3.0, 4.0, 0.0);
    EXPECT_EQ(s.span_count(), 2u);
    EXPECT_EQ(s.breakpoints(), (std::vector<double>{0, 1, 2}));
}

TEST(BSpline, DerivativesMatchHandValues) {
    // Same quadratic; on [0,1) the derivative points (NURBS eq. 3.8)
    // Q_i = 2 (P_{i+1} - P_i) / (u_{i+3} - u_{i+1}): Q0 = 2(1,2)/1 = (2,4),
    // Q1 = 2(2,0)/2 = (2,0); the degree-1 derivative at 0.5 on knots [0,0,1,2,2]
    // is 0.5 Q0 + 0.5 Q1 = (2, 2). The second derivative on [0,1):
    // 1 * (Q1 - Q0) / (u3 - u2) = (0, -4).
    const BSpline s(2, {0, 0, 0, 1, 2, 2, 2}, {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 2, 0), Vec3(4, 0, 0)});
    const auto d = s.derivatives(0.5, 3);
    ASSERT_EQ(d.size(), 4u);
    EXPECT_NEAR((d[1] - Vec3(2, 2, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((d[2] - Vec3(0, -4, 0)).norm(), 0.0, 1e-15);
    EXPECT_EQ(d[3], Vec3::Zero());  // above the degree: zero
}

TEST(BSpline, DerivativesMatchCentralDifferences) {
    for_random_splines(kSeed, 1, [](const BSpline& s, std::mt19937& rng) {
        const auto bp = s.breakpoints();
        std::uniform_real_distribution<double> unit(0.1, 0.9);
        for (std::size_t i = 0; i + 1 < bp.size(); ++i) {
            // away from the knots: the middle 80 % of each span (>= 0.02 from a knot,
            // more than the widest stencil 2 * h3 = 2e-3)
            const double t = bp[i] + unit(rng) * (bp[i + 1] - bp[i]);
            const auto d = s.derivatives(t, 5);
            auto r = [&](double x) { return s.eval(x); };
            // max |r^(j)| on the span (21 samples; times 2 below for the gaps)
            std::array<double, 8> top{};
            for (int q = 0; q <= 20; ++q) {
                const auto dq = s.derivatives(bp[i] + (bp[i + 1] - bp[i]) * (0.05 + 0.9 * q / 20.0), 6);
                for (std::size_t j = 0; j < dq.size(); ++j) top[j] = std::max(top[j], dq[j].norm());
            }
            // Each stencil's error: truncation C h^2 |r^(k+2)| (Taylor: C = 1/6,
            // 1/12, 1/4 for orders 1, 2, 3; |r^(k+2)| taken as twice its sampled
            // maximum on the span) plus rounding
            // ~ 128 eps max|r| / h^k (de Boor of degree p rounds each point to
            // about p ulps of the span's size; the stencil sums up to 6 of them).
            const double eps = 2.2e-16;
            const double mag = 1.0 + top[0];
            const double h1 = 1e-5;
            const Vec3 fd1 = (r(t + h1) - r(t - h1)) / (2 * h1);
            EXPECT_LT((fd1 - d[1]).norm(), 2 * h1 * h1 / 6 * top[3] + 128 * eps * mag / h1 + 1e-12)
                << s.degree();
            const double h2 = 1e-4;
            const Vec3 fd2 = (r(t + h2) - 2 * r(t) + r(t - h2)) / (h2 * h2);
            EXPECT_LT((fd2 - d[2]).norm(), 2 * h2 * h2 / 12 * top[4] + 128 * eps * mag / (h2 * h2) + 1e-12)
                << s.degree();
            const double h3 = 1e-3;
            const Vec3 fd3 = (r(t + 2 * h3) - 2 * r(t + h3) + 2 * r(t - h3) - r(t - 2 * h3)) / (2 * h3 * h3 * h3);
            EXPECT_LT((fd3 - d[3]).norm(),
                      2 * h3 * h3 / 4 * top[5] + 128 * eps * mag / (h3 * h3 * h3) + 1e-12)
                << s.degree();
            // order k from the analytic order k-1 (one difference: tighter)
            for (int k = 1; k <= 3; ++k) {
                const Vec3 fd = (s.derivative_at(t + h1, k - 1) - s.derivative_at(t - h1, k - 1)) / (2 * h1);
                const double mk = 1.0 + top[static_cast<std::size_t>(k - 1)];
                EXPECT_LT((fd - d[static_cast<std::size_t>(k)]).norm(),
                          2 * h1 * h1 / 6 * top[static_cast<std::size_t>(k + 2)] + 128 * eps * mk / h1 + 1e-12)
                    << s.degree() << " k " << k;
            }
        }
    });
}

TEST(BSpline, DerivativeSplineMatchesDerivativesAtT) {
    for_random_splines(kSeed + 1, 2, [](const BSpline& s, std::mt19937& rng) {
        for (std::size_t i = static_cast<std::size_t>(s.degree()) + 1; i < s.size(); ++i)
            if (tpsmooth::multiplicity(s.knots(), s.knots()[i]) == s.degree()) return;  // C0: tested below
        const BSpline ds = s.derivative();
        EXPECT_EQ(ds.degree(), s.degree() - 1);
        std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
        for (int i = 0; i < 20; ++i) {
            const double t = at(rng);
            const Vec3 d1 = s.derivative_at(t, 1);
            EXPECT_LT((ds.eval(t) - d1).norm(), 1e-11 * (1 + d1.norm()));
        }
    });
    const BSpline line = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
    try {
        (void)line.derivative();
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidSpline& e) {
        EXPECT_STREQ(e.what(), "derivative of a degree 1 spline, expected degree >= 2");
    }
    // A C0 joint (multiplicity = degree): the derivative jumps there.
    const BSpline corner(2, {0, 0, 0, 1, 1, 2, 2, 2},
                         {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0), Vec3(4, 0, 0)});
    try {
        (void)corner.derivative();
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidSpline& e) {
        EXPECT_STREQ(e.what(), "derivative of a degree 2 spline across knot 1 of "
                               "multiplicity 2 (a C0 joint), expected interior multiplicities below the degree");
    }
}

TEST(BSpline, SingleKnotInsertionKeepsTheCurve) {
    for_random_splines(kSeed + 2, 1, [](const BSpline& s, std::mt19937& rng) {
        std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
        const double u = at(rng);
        if (tpsmooth::multiplicity(s.knots(), u) >= s.degree()) return;
        const BSpline r = s.insert_knot(u);
        EXPECT_EQ(r.size(), s.size() + 1);
        EXPECT_EQ(tpsmooth::multiplicity(r.knots(), u), tpsmooth::multiplicity(s.knots(), u) + 1);
        EXPECT_LT(max_gap(s, r), 1e-12);
    });
}

TEST(BSpline, MultipleKnotInsertionKeepsTheCurve) {
    for_random_splines(kSeed + 3, 2, [](const BSpline& s, std::mt19937& rng) {
        std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
        const double u = at(rng);
        const int times = s.degree();  // up to a C0 joint
        const BSpline r = s.insert_knot(u, times);
        EXPECT_EQ(tpsmooth::multiplicity(r.knots(), u), times);
        EXPECT_LT(max_gap(s, r), 1e-12);
    });
}

TEST(BSpline, InsertionAtAnExistingKnotKeepsTheCurve) {
    for_random_splines(kSeed + 4, 2, [](const BSpline& s, std::mt19937&) {
        const auto bp = s.breakpoints();
        if (bp.size() < 3) return;
        const double u = bp[1];
        const int m = tpsmooth::multiplicity(s.knots(), u);
        if (m >= s.degree()) return;
        const BSpline r = s.insert_knot(u, s.degree() - m);
        EXPECT_EQ(tpsmooth::multiplicity(r.knots(), u), s.degree());
        EXPECT_LT(max_gap(s, r), 1e-12);
    });
}

TEST(BSpline, SplitPiecesAreTheCurveOnTheirRanges) {
    for_random_splines(kSeed + 5, 1, [](const BSpline& s, std::mt19937& rng) {
        // Half the cuts at an existing breakpoint (where multiplicity may
        // already be the degree), half anywhere.
        const auto bp = s.breakpoints();
        std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
        const double u = bp.size() > 2 && rng() % 2 ? bp[1] : at(rng);
        if (!(u > s.t_min() && u < s.t_max())) return;
        const auto [left, right] = s.split_at(u);
        EXPECT_EQ(left.t_min(), s.t_min());
        EXPECT_EQ(left.t_max(), u);
        EXPECT_EQ(right.t_min(), u);
        EXPECT_EQ(right.t_max(), s.t_max());
        EXPECT_EQ(left.back(), right.front());
        for (int i = 0; i <= 100; ++i) {
            const double tl = s.t_min() + (u - s.t_min()) * i / 100.0;
            const double tr = u + (s.t_max() - u) * i / 100.0;
            EXPECT_LT((left.eval(tl) - s.eval(tl)).norm(), 1e-12);
            EXPECT_LT((right.eval(tr) - s.eval(tr)).norm(), 1e-12);
        }
        // Knots on either side of u are the original ones.
        for (double k : s.knots()) {
            const BSpline& side = k < u ? left : right;
            if (k == u) continue;
            EXPECT_EQ(tpsmooth::multiplicity(side.knots(), k), tpsmooth::multiplicity(s.knots(), k));
        }
    });
}

TEST(BSpline, SplitAtEachPiecesAreTheCurveBetweenTheirCuts) {
    // Several cuts per random spline, at breakpoints (where multiplicity may
    // already be the degree) and anywhere. Each piece spans [previous cut,
    // cut], is the curve there (checked by evaluation, not by the splitting
    // code), ends where the next starts, and keeps the other knots.
    for_random_splines(kSeed + 12, 1, [](const BSpline& s, std::mt19937& rng) {
        const auto bp = s.breakpoints();
        std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
        std::vector<double> cuts;
        for (std::size_t i = 1; i + 1 < bp.size(); ++i)
            if (rng() % 2) cuts.push_back(bp[i]);
        for (int i = 0; i < 3; ++i) cuts.push_back(at(rng));
        std::sort(cuts.begin(), cuts.end());
        cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
        std::erase_if(cuts, [&](double u) { return !(u > s.t_min() && u < s.t_max()); });
        const std::vector<BSpline> pieces = s.split_at_each(cuts);
        ASSERT_EQ(pieces.size(), cuts.size() + 1);
        for (std::size_t j = 0; j < pieces.size(); ++j) {
            const BSpline& piece = pieces[j];
            const double a = j == 0 ? s.t_min() : cuts[j - 1];
            const double b = j == cuts.size() ? s.t_max() : cuts[j];
            EXPECT_EQ(piece.t_min(), a);
            EXPECT_EQ(piece.t_max(), b);
            EXPECT_EQ(piece.degree(), s.degree());
            EXPECT_EQ(piece.dimension(), s.dimension());
            if (j > 0) {
                EXPECT_EQ(pieces[j - 1].back(), piece.front());
            }
            for (int i = 0; i <= 50; ++i) {
                const double t = a + (b - a) * i / 50.0;
                EXPECT_LT((piece.eval(t) - s.eval(t)).norm(), 1e-12);
            }
            for (double k : s.knots()) {
                if (k > a && k < b) {
                    EXPECT_EQ(tpsmooth::multiplicity(piece.knots(), k), tpsmooth::multiplicity(s.knots(), k));
                }
            }
        }
    });
}

TEST(BSpline, SplitAtEachOfTheCuspGivesTheHandComputedPieces) {
    // The hand-computed example below (split_at is split_at_each of one cut).
    const BSpline s(3, {0, 0, 0, 0, 1, 2, 2, 2, 2},
                    {Vec3(0, 0, 0), Vec3(3, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0), Vec3(4, 0, 0)});
    const std::vector<double> cut{1.0};
    const auto pieces = s.split_at_each(cut);
    ASSERT_EQ(pieces.size(), 2U);
    EXPECT_EQ(pieces[0].control_points(),
              (std::vector<Vec3>{Vec3(0, 0, 0), Vec3(3, 1, 0), Vec3(2.5, 0.5, 0), Vec3(2.5, 0.5, 0)}));
    EXPECT_EQ(pieces[1].control_points(),
              (std::vector<Vec3>{Vec3(2.5, 0.5, 0), Vec3(2.5, 0.5, 0), Vec3(3, 1, 0), Vec3(4, 0, 0)}));
    EXPECT_EQ(pieces[1].knots(), (std::vector<double>{1, 1, 1, 1, 2, 2, 2, 2}));
    EXPECT_EQ(s.split_at_each({}).front().control_points(), s.control_points());
    const std::vector<double> unsorted{1.5, 0.5}, repeated{1.0, 1.0}, outside{0.0};
    EXPECT_THROW((void)s.split_at_each(unsorted), tpsmooth::InvalidArgument);
    EXPECT_THROW((void)s.split_at_each(repeated), tpsmooth::InvalidArgument);
    EXPECT_THROW((void)s.split_at_each(outside), tpsmooth::InvalidArgument);
}

TEST(BSpline, SplitAtACuspGivesTheHandComputedBezierPieces) {
    // Cubic, knots 0 0 0 0 1 2 2 2 2, points (0,0) (3,1) (2,0) (3,1) (4,0).
    // Boehm at u = 1 (twice, alpha = 1/2 each time): the left piece is
    // (0,0) (3,1) (2.5,0.5) (2.5,0.5), the right (2.5,0.5) (2.5,0.5) (3,1) (4,0).
    const BSpline s(3, {0, 0, 0, 0, 1, 2, 2, 2, 2},
                    {Vec3(0, 0, 0), Vec3(3, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0), Vec3(4, 0, 0)});
    const auto [left, right] = s.split_at(1.0);
    const std::vector<Vec3> l{Vec3(0, 0, 0), Vec3(3, 1, 0), Vec3(2.5, 0.5, 0), Vec3(2.5, 0.5, 0)};
    const std::vector<Vec3> r{Vec3(2.5, 0.5, 0), Vec3(2.5, 0.5, 0), Vec3(3, 1, 0), Vec3(4, 0, 0)};
    EXPECT_EQ(left.control_points(), l);
    EXPECT_EQ(right.control_points(), r);
    EXPECT_EQ(left.knots(), (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1}));
    EXPECT_EQ(right.knots(), (std::vector<double>{1, 1, 1, 1, 2, 2, 2, 2}));
    EXPECT_THROW((void)s.split_at(0.0), tpsmooth::InvalidArgument);
    EXPECT_THROW((void)s.split_at(2.0), tpsmooth::InvalidArgument);
}

TEST(BSpline, InsertionErrorsAreNamed) {
    const BSpline s(2, {0, 0, 0, 1, 2, 2, 2}, {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 2, 0), Vec3(4, 0, 0)});
    try {
        (void)s.insert_knot(1.0, 2);
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidArgument& e) {
        EXPECT_STREQ(e.what(), "inserting knot 1 2 times onto multiplicity 1, expected a "
                               "resulting multiplicity <= degree 2");
    }
    try {
        (void)s.insert_knot(2.0);
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidArgument& e) {
        EXPECT_STREQ(e.what(), "knot insertion at 2, expected a value strictly inside (0, 2)");
    }
}

TEST(BSpline, RefinementKeepsTheCurve) {
    for_random_splines(kSeed + 5, 1, [](const BSpline& s, std::mt19937& rng) {
        // A mix of new values, one repeated, and an existing knot.
        std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
        std::vector<double> extra;
        for (int i = 0; i < 6; ++i) extra.push_back(at(rng));
        std::vector<double> extras_sorted = extra;
        std::sort(extras_sorted.begin(), extras_sorted.end());
        if (s.degree() >= 2) extras_sorted.insert(extras_sorted.begin() + 2, extras_sorted[2]);
        const auto bp = s.breakpoints();
        if (bp.size() >= 3 && tpsmooth::multiplicity(s.knots(), bp[1]) < s.degree()) {
            extras_sorted.push_back(bp[1]);
            std::sort(extras_sorted.begin(), extras_sorted.end());
        }
        const BSpline r = s.refine(extras_sorted);
        EXPECT_EQ(r.size(), s.size() + extras_sorted.size());
        // The knot vector is the merge of both.
        std::vector<double> merged = s.knots();
        merged.insert(merged.end(), extras_sorted.begin(), extras_sorted.end());
        std::sort(merged.begin(), merged.end());
        EXPECT_EQ(r.knots(), merged);
        EXPECT_LT(max_gap(s, r), 1e-12);
    });
}

TEST(BSpline, RefinementMatchesRepeatedInsertion) {
    // Second method: Boehm one knot at a time.
    std::mt19937 rng(kSeed + 6);
    const BSpline s = random_spline(rng, 3, 2);
    const std::vector<double> extra{s.t_min() + 0.05, s.t_min() + 0.1, s.t_min() + 0.1, s.t_max() - 0.05};
    BSpline step = s;
    for (const double u : extra) step = step.insert_knot(u);
    const BSpline r = s.refine(extra);
    ASSERT_EQ(r.knots(), step.knots());
    for (std::size_t i = 0; i < r.size(); ++i)
        EXPECT_LT((r.control_points()[i] - step.control_points()[i]).norm(), 1e-12);
}

TEST(BSpline, BezierDecompositionKeepsTheCurve) {
    for_random_splines(kSeed + 7, 1, [](const BSpline& s, std::mt19937&) {
        const auto segs = s.to_bezier();
        ASSERT_EQ(segs.size(), s.span_count());
        const auto bp = s.breakpoints();
        for (std::size_t i = 0; i < segs.size(); ++i) {
            // contiguous ranges on the breakpoints
            EXPECT_EQ(segs[i].t0, bp[i]);
            EXPECT_EQ(segs[i].t1, bp[i + 1]);
            EXPECT_EQ(segs[i].degree(), s.degree());
            for (int j = 0; j <= 20; ++j) {
                const double u = j / 20.0;
                const double t = segs[i].t0 + u * (segs[i].t1 - segs[i].t0);
                EXPECT_LT((segs[i].eval(u) - s.eval(t)).norm(), 1e-12);
            }
        }
        // and back: from_bezier rebuilds the same curve
        EXPECT_LT(max_gap(s, tpsmooth::from_bezier(segs, s.dimension())), 1e-12);
    });
}

TEST(BSpline, DegreeElevationKeepsTheCurve) {
    for_random_splines(kSeed + 8, 1, [](const BSpline& s, std::mt19937&) {
        if (s.degree() == 7) {
            EXPECT_THROW((void)s.elevate_degree(), tpsmooth::InvalidArgument);
            return;
        }
        const int times = std::min(2, 7 - s.degree());
        const BSpline e = s.elevate_degree(times);
        EXPECT_EQ(e.degree(), s.degree() + times);
        EXPECT_LT(max_gap(s, e), 1e-12);
    });
}

TEST(BSpline, ReversalTraversesBackwards) {
    for_random_splines(kSeed + 9, 1, [](const BSpline& s, std::mt19937& rng) {
        const BSpline r = s.reversed();
        EXPECT_EQ(r.t_min(), s.t_min());
        EXPECT_EQ(r.t_max(), s.t_max());
        std::uniform_real_distribution<double> at(s.t_min(), s.t_max());
        for (int i = 0; i < 20; ++i) {
            const double t = at(rng);
            EXPECT_LT((r.eval(s.t_min() + s.t_max() - t) - s.eval(t)).norm(), 1e-12);
        }
        // Reversing twice gives the original back.
        EXPECT_LT(max_gap(s, r.reversed()), 1e-12);
    });
}

TEST(BSpline, ReparameterizationMapsTheRange) {
    for_random_splines(kSeed + 10, 1, [](const BSpline& s, std::mt19937&) {
        const BSpline r = s.reparameterized(-1.0, 3.0);
        EXPECT_EQ(r.t_min(), -1.0);
        EXPECT_EQ(r.t_max(), 3.0);
        for (int i = 0; i <= 50; ++i) {
            const double t = s.t_min() + (s.t_max() - s.t_min()) * i / 50.0;
            EXPECT_LT((r.eval(-1.0 + 4.0 * i / 50.0) - s.eval(t)).norm(), 1e-12);
        }
    });
}

TEST(BSpline, ConcatenateJoinsPieces) {
    // Given a line (0,0)-(1,0) on [0,1] and a quadratic from (1,0) on [0,2]
    const BSpline a = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
    const BSpline b(2, {0, 0, 0, 2, 2, 2}, {Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(3, 0, 0)});
    const std::vector<BSpline> pieces{a, b};
    const BSpline c = tpsmooth::concatenate(pieces);
    // Then: degree 2, range [0, 3] (parameters continue), joint knot 1 twice
    EXPECT_EQ(c.degree(), 2);
    EXPECT_EQ(c.t_min(), 0.0);
    EXPECT_EQ(c.t_max(), 3.0);
    EXPECT_EQ(tpsmooth::multiplicity(c.knots(), 1.0), 2);
    for (int i = 0; i <= 20; ++i) {
        EXPECT_LT((c.eval(i / 20.0) - a.eval(i / 20.0)).norm(), 1e-12);
        EXPECT_LT((c.eval(1.0 + 2.0 * i / 20.0) - b.eval(2.0 * i / 20.0)).norm(), 1e-12);
    }
    EXPECT_THROW((void)tpsmooth::concatenate(std::vector<BSpline>{}), tpsmooth::InvalidArgument);
}

TEST(BSpline, ConcatenateRandomPiecesKeepsEachShape) {
    std::mt19937 rng(kSeed + 11);
    std::uniform_int_distribution<int> deg(1, 7);
    for (int c = 0; c < 30; ++c) {
        std::vector<BSpline> pieces;
        Vec3 start = Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
            BSpline s = random_spline(rng, deg(rng), 2);
            // move it so that it starts where the previous one ended
            std::vector<Vec3> pts = s.control_points();
            const Vec3 shift = start - pts.front();
            for (auto& p : pts) p += shift;
            s = s.with_control_points(pts);
            start = s.back();
            pieces.push_back(s);
        }
        const BSpline joined = tpsmooth::concatenate(pieces);
        double t0 = pieces.front().t_min();
        for (const BSpline& p : pieces) {
            const double len = p.t_max() - p.t_min();
            for (int i = 0; i <= 20; ++i)
                EXPECT_LT((joined.eval(t0 + len * i / 20.0) - p.eval(p.t_min() + len * i / 20.0)).norm(), 1e-12);
            t0 += len;
        }
    }
}

TEST(BSpline, ThreeDimensionalAndPlanarQueries) {
    const BSpline flat(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 2), Vec3(1, 1, 2), Vec3(2, 0, 2)}, 3);
    EXPECT_TRUE(flat.is_planar());
    const BSpline rising(2, {0, 0, 0, 1, 1, 1}, {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 0, 2)}, 3);
    EXPECT_FALSE(rising.is_planar());
    // The quadratic's midpoint by hand: 0.25 P0 + 0.5 P1 + 0.25 P2 = (1, 0.5, 1)
    EXPECT_LT((rising.eval(0.5) - Vec3(1, 0.5, 1)).norm(), 1e-15);
    EXPECT_EQ(flat.with_dimension(3).dimension(), 3);
    EXPECT_THROW((void)rising.with_dimension(2), tpsmooth::InvalidSpline);
}

TEST(BSpline, MaxCoordinateMagnitudeIsTheLargestAbsoluteControlCoordinate) {
    // Control points (1, -2, 0), (-7.5, 3, 0.5), (4, 0, -6): the largest |coordinate| is 7.5.
    const BSpline s(2, {0, 0, 0, 1, 1, 1}, {Vec3(1, -2, 0), Vec3(-7.5, 3, 0.5), Vec3(4, 0, -6)}, 3);
    EXPECT_EQ(s.max_coordinate_magnitude(), 7.5);
    // and every sample of the curve stays within it.
    for (int i = 0; i <= 100; ++i) EXPECT_LE(s.eval(i / 100.0).cwiseAbs().maxCoeff(), 7.5);
}

TEST(BSpline, CopiesOfShortAndLongSplinesAreEqualAndIndependent) {
    // 250 000 control points (6 MB): the copy takes the huge-page path.
    for (const std::size_t n : {std::size_t{8}, std::size_t{250'000}}) {
        std::vector<Vec3> pts(n);
        for (std::size_t i = 0; i < n; ++i) pts[i] = Vec3(static_cast<double>(i), std::sin(0.1 * static_cast<double>(i)), 0.0);
        std::vector<double> interior;
        for (std::size_t i = 1; i + 3 < n; ++i) interior.push_back(static_cast<double>(i));
        const BSpline s(3, tpsmooth::clamped_knots(3, 0.0, static_cast<double>(n - 3), interior), pts);
        BSpline c(s);
        EXPECT_EQ(c.knots(), s.knots());
        EXPECT_EQ(c.control_points(), s.control_points());
        EXPECT_EQ(c.degree(), 3);
        const double t = 0.37 * static_cast<double>(n - 3);
        EXPECT_EQ(c.eval(t), s.eval(t));
        BSpline a = BSpline::line(Vec3(0, 0, 0), Vec3(1, 0, 0));
        a = s;
        EXPECT_EQ(a.control_points(), s.control_points());
        const BSpline& same = a;
        a = same;  // self-assignment keeps the spline
        EXPECT_EQ(a.knots(), s.knots());
        c = BSpline::line(Vec3(0, 0, 0), Vec3(2, 0, 0));  // the copy is independent of s
        EXPECT_EQ(s.size(), n);
        EXPECT_EQ(c.size(), 2u);
    }
}
