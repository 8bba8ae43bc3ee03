// The paper's smoother end to end (section 3.2): the band holds (certified,
// and by an independent dense sampling), average curvature never goes up, the
// noisy line of section 4 is flattened, degenerate inputs are survived.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/smooth/paper.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;
using tpsmooth::smooth::PaperOptions;
using tpsmooth::smooth::smooth_paper;

namespace {

constexpr unsigned kSeed = 9212008;  // fixed: failures must reproduce
constexpr int kCases = 1000;         // random property cases (adjustable)
// Q(t) - P(t) from two separate de Boor evaluations carries rounding of a few
// ulps of the coordinates (|x| <= 100 mm here): 1e-11 mm covers it.
constexpr double kEvalRounding = 1e-11;

// Independent of the library's sampling: 50 parameter-uniform points per
// non-empty span, both ends included.
double dense_deviation(const BSpline& q, const BSpline& p) {
    double m = 0.0;
    const auto bp = p.breakpoints();
    for (std::size_t s = 0; s + 1 < bp.size(); ++s)
        for (int j = 0; j <= 50; ++j) {
            const double t = bp[s] + (bp[s + 1] - bp[s]) * j / 50.0;
            m = std::max(m, (q.eval(t) - p.eval(t)).norm());
        }
    return m;
}

// A random tool path: degree 2..5, x advancing 0.5..2 mm per control point,
// y a gentle wave plus random ripples (saw-tooth kicks on some points),
// random span lengths; a third of them 3-D with constant z.
struct RandomPath {
    BSpline spline;
    double rho;
};
RandomPath random_path(std::mt19937& rng) {
    std::uniform_int_distribution<int> deg(2, 5), extra(0, 20);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int p = deg(rng);
    const int n = p + 1 + extra(rng);
    const double wave = 2.0 * unit(rng), period = 2.0 + 10.0 * unit(rng);
    const double ripple = 0.3 * unit(rng), ripple_share = unit(rng);
    const bool three_d = unit(rng) < 0.33;
    std::vector<Vec3> pts;
    double x = 0.0;
    for (int i = 0; i < n; ++i) {
        x += 0.5 + 1.5 * unit(rng);
        double y = wave * std::sin(x / period);
        if (unit(rng) < ripple_share) y += (i % 2 ? 1.0 : -1.0) * ripple * unit(rng);
        pts.emplace_back(x, y, three_d ? 7.5 : 0.0);
    }
    std::vector<double> interior;
    double t = 0.0;
    for (int i = 0; i < n - p - 1; ++i) interior.push_back(t += 0.2 + unit(rng));
    const double t1 = t + 0.2 + unit(rng);
    const double rho = 0.005 * std::pow(60.0, unit(rng));  // 0.005 .. 0.3 mm, log-uniform
    return {BSpline(p, tpsmooth::clamped_knots(p, 0.0, t1, interior), pts, three_d ? 3 : 2), rho};
}

// Fig. 15 case 5 built like the paper's: a straight line interpolated through
// 40 points 2 mm apart, two of which (x = 24 and 54) are bumps of 0.3 mm.
BSpline noisy_line() {
    std::vector<Vec3> pts;
    for (int i = 0; i < 40; ++i) pts.emplace_back(2.0 * i, (i == 12 || i == 27) ? 0.3 : 0.0, 0.0);
    return tpsmooth::interpolate_cubic(pts);
}

}  // namespace

TEST(PaperSmooth, RandomPathsStayInTheBandAndNeverGainCurvature) {
    std::mt19937 rng(kSeed);
    int improved = 0, reverted = 0;
    for (int k = 0; k < kCases; ++k) {
        // Given a random rippled path and tolerance
        const auto [input, rho] = random_path(rng);
        SCOPED_TRACE(testing::Message() << "case " << k << " degree " << input.degree() << " n " << input.size()
                                        << " rho " << rho);
        // When smoothed by the paper's method
        const auto r = smooth_paper(input, PaperOptions{.tolerance = rho});
        // Then the certified bound holds, is a real bound of a fresh
        // max_norm_bound, and a dense sampling of its own agrees
        ASSERT_LE(r.deviation_certified, rho);
        ASSERT_LE(r.deviation_sampled, r.deviation_certified);
        ASSERT_LE(tpsmooth::max_norm_bound(tpsmooth::difference(r.path, input)).certified, rho);
        ASSERT_LE(dense_deviation(r.path, input), rho + kEvalRounding);
        // and the average curvature did not go up
        const double before = tpsmooth::curvature_stats(input).average;
        const double after = tpsmooth::curvature_stats(r.path).average;
        ASSERT_TRUE(std::isfinite(after));
        ASSERT_LE(after, before);
        EXPECT_EQ(r.curvature_avg_after, after);
        // z is kept, knots and degree too
        EXPECT_EQ(r.path.knots(), input.knots());
        for (const Vec3& q : r.path.control_points()) ASSERT_EQ(q.z(), input.front().z());
        if (after < before * (1 - 1e-6)) ++improved;
        if (r.reverted) {
            // the fall-back hands back the input itself and says so
            ++reverted;
            EXPECT_EQ(r.path.control_points(), input.control_points());
            EXPECT_NE(r.note.find("input returned"), std::string::npos) << r.note;
        }
    }
    // Most rippled paths get smoother: a method that returned its input
    // would pass every assertion above, not this one (measured: 995 of 1000).
    EXPECT_GE(improved, kCases * 95 / 100) << "reverted " << reverted;
    // With this seed a few cases (5) take the never-worse fall-back, so the
    // branch above is exercised.
    EXPECT_GT(reverted, 0);
}

TEST(PaperSmooth, NoisyLineIsFlattenedAtThePapersTolerances) {
    // Given the noisy line (it strays up to about 0.52 mm at its control
    // polygon, 0.3 mm at the curve)
    const BSpline input = noisy_line();
    const double before = tpsmooth::curvature_stats(input).average;
    // Reductions of this implementation (measured: 27.0 %, 71.5 %, 98.7 %;
    // the paper's own line, Table 1: 10.3 %, 49.9 %, 93.7 %): the asserted
    // floors sit a little below ours and above the paper's.
    const std::vector<std::pair<double, double>> floors{{0.025, 0.20}, {0.125, 0.60}, {0.25, 0.95}};
    double previous = 0.0;
    for (const auto& [rho, floor] : floors) {
        const auto r = smooth_paper(input, PaperOptions{.tolerance = rho});
        const double reduction = 1.0 - r.curvature_avg_after / before;
        EXPECT_FALSE(r.reverted) << r.note;
        EXPECT_LE(r.deviation_certified, rho);
        EXPECT_LE(dense_deviation(r.path, input), rho + kEvalRounding);
        EXPECT_GE(r.deviation_certified, 0.9 * rho) << "the band is used";
        EXPECT_GT(reduction, floor) << "rho " << rho << ": " << r.note;
        EXPECT_GT(reduction, previous) << "a wider band smooths more";
        EXPECT_LT(r.iterations, 1000) << r.note;
        previous = reduction;
    }
}

TEST(PaperSmooth, FixEndsKeepsTheEndControlPoints) {
    const BSpline input = noisy_line();
    const auto r = smooth_paper(input, PaperOptions{.tolerance = 0.25, .fix_ends = true});
    EXPECT_EQ(r.path.front(), input.front());
    EXPECT_EQ(r.path.back(), input.back());
    EXPECT_LE(r.deviation_certified, 0.25);
    EXPECT_LT(r.curvature_avg_after, 0.1 * r.curvature_avg_before);
}

TEST(PaperSmooth, EndpointsMoveAlongTheBandsEndNormal) {
    // Without fix_ends the first control point may move, but only
    // perpendicular to the input's first leg (section 3.3.1)
    const BSpline input = noisy_line();
    const auto r = smooth_paper(input, PaperOptions{.tolerance = 0.25});
    const Vec3 leg = input.control_points()[1] - input.control_points()[0];
    const Vec3 moved = r.path.front() - input.front();
    EXPECT_NEAR(moved.dot(leg.normalized()), 0.0, 1e-12);
}

TEST(PaperSmooth, StraightAndTinyPathsAreLeftAlone) {
    // A 2-point degree-1 path: no direction at all
    const BSpline seg = BSpline::line(Vec3(0, 0, 0), Vec3(10, 0, 0));
    const auto a = smooth_paper(seg, PaperOptions{.tolerance = 0.1});
    EXPECT_EQ(a.path.control_points(), seg.control_points());
    EXPECT_EQ(a.iterations, 0);
    EXPECT_EQ(a.deviation_certified, 0.0);
    // A straight cubic (collinear control points): already flat
    const BSpline flat(3, {0, 0, 0, 0, 1, 2, 2, 2, 2},
                       {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 2, 0), Vec3(3, 3, 0), Vec3(4, 4, 0)});
    const auto b = smooth_paper(flat, PaperOptions{.tolerance = 0.1});
    EXPECT_EQ(b.path.control_points(), flat.control_points());
    EXPECT_FALSE(b.reverted);
    // Coincident control points
    const BSpline dup(3, {0, 0, 0, 0, 1, 2, 2, 2, 2},
                      {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 0), Vec3(3, 0, 0), Vec3(4, 1, 0)});
    const auto c = smooth_paper(dup, PaperOptions{.tolerance = 0.1});
    EXPECT_LE(c.deviation_certified, 0.1);
    for (const Vec3& q : c.path.control_points()) EXPECT_TRUE(q.allFinite());
}

TEST(PaperSmooth, HugeAndTinyTolerancesStayFiniteAndInBand) {
    const BSpline input = noisy_line();
    for (const double rho : {1e-12, 1e-6, 1e3, 1e9}) {
        const auto r = smooth_paper(input, PaperOptions{.tolerance = rho});
        SCOPED_TRACE(rho);
        EXPECT_LE(r.deviation_certified, rho);
        for (const Vec3& q : r.path.control_points()) EXPECT_TRUE(q.allFinite());
        EXPECT_LE(r.curvature_avg_after, r.curvature_avg_before);
    }
}

TEST(PaperSmooth, ZeroIterationsReturnsTheInput) {
    const BSpline input = noisy_line();
    const auto r = smooth_paper(input, PaperOptions{.tolerance = 0.1, .max_iterations = 0});
    EXPECT_EQ(r.path.control_points(), input.control_points());
    EXPECT_EQ(r.iterations, 0);
}

TEST(PaperSmooth, ConstantZIsPlanarOtherThreeDIsRejected) {
    // Given the noisy line lifted to z = 3: smoothed like the flat one, z kept
    const BSpline flat = noisy_line();
    std::vector<Vec3> lifted = flat.control_points();
    for (Vec3& v : lifted) v.z() = 3.0;
    const BSpline up(flat.degree(), flat.knots(), lifted, 3);
    const auto a = smooth_paper(flat, PaperOptions{.tolerance = 0.125});
    const auto b = smooth_paper(up, PaperOptions{.tolerance = 0.125});
    ASSERT_EQ(a.path.size(), b.path.size());
    for (std::size_t i = 0; i < a.path.size(); ++i) {
        EXPECT_EQ(b.path.control_points()[i].z(), 3.0);
        EXPECT_NEAR(b.path.control_points()[i].x(), a.path.control_points()[i].x(), 1e-12);
        EXPECT_NEAR(b.path.control_points()[i].y(), a.path.control_points()[i].y(), 1e-12);
    }
    // Given a helix-like rise in z: the paper's method does not apply
    lifted[5].z() = 4.0;
    const BSpline space(flat.degree(), flat.knots(), lifted, 3);
    try {
        (void)smooth_paper(space, PaperOptions{.tolerance = 0.125});
        FAIL() << "no throw";
    } catch (const tpsmooth::Unsupported& e) {
        EXPECT_NE(std::string(e.what()).find("the paper's method works on planar paths"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("--method optimal"), std::string::npos);
    }
}

TEST(PaperSmooth, BadOptionsAreRejected) {
    const BSpline input = noisy_line();
    auto message = [&](PaperOptions o) {
        try {
            (void)smooth_paper(input, o);
        } catch (const tpsmooth::Error& e) {
            return std::string(e.what());
        }
        return std::string("no throw");
    };
    EXPECT_EQ(message({.tolerance = 0.0}), "tolerance 0 mm, expected a positive finite number");
    EXPECT_EQ(message({.tolerance = -1.0}), "tolerance -1 mm, expected a positive finite number");
    EXPECT_EQ(message({.tolerance = NAN}), "tolerance nan mm, expected a positive finite number");
    EXPECT_EQ(message({.tolerance = 0.1, .alpha = -1}), "alpha -1, expected a finite number >= 0");
    EXPECT_EQ(message({.tolerance = 0.1, .accuracy = -0.5}), "accuracy -0.5, expected a finite number >= 0");
    EXPECT_EQ(message({.tolerance = 0.1, .max_iterations = -1}), "max iterations -1, expected >= 0");
    EXPECT_EQ(message({.tolerance = 0.1, .precision = 0}),
              "precision 0, expected at least 1 sample per span");
}
