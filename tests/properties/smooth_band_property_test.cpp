// Property: every method, every tolerance from 1e-4 to 1 mm (log-spaced, nine
// values), 2-D and 3-D: the certified deviation is <= R, and an independent
// dense sampling of |Q(t) - P(t)| never exceeds it (sampled <= certified <= R).
// The paper's method is planar only: a 3-D pass with varying Z is a clear
// Unsupported error, a 3-D pass at constant Z is smoothed like a 2-D one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "properties/band_check.hpp"
#include "properties/property_cases.hpp"
#include "support/random_spline.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace {

using namespace tpsmooth;
using tpsmooth::test::CaseCounter;
using tpsmooth::test::cases_for;
using tpsmooth::test::expect_in_band;

constexpr int tolerance_count = 9;  // 1e-4, 3.2e-4, 1e-3, ..., 1 mm
double tolerance(int k) { return std::pow(10.0, -4.0 + 0.5 * k); }

// Half the cases a random clamped spline of the test helper (degree 2..5,
// repeated knots, wild control polygons), half a CAM-like noisy line: a cubic
// through 5..30 points 1 mm apart with noise from 1e-4 to 1 mm.
BSpline random_path(std::mt19937& rng, int dim, int k) {
    if (k % 2 == 0) return tpsmooth::test::random_spline(rng, std::uniform_int_distribution<int>(2, 5)(rng), dim);
    const double amp = std::pow(10.0, std::uniform_real_distribution<double>(-4.0, 0.0)(rng));
    std::uniform_real_distribution<double> noise(-amp, amp);
    std::vector<Vec3> pts;
    for (int i = std::uniform_int_distribution<int>(5, 30)(rng); i > 0; --i)
        pts.emplace_back(static_cast<double>(pts.size()), noise(rng), dim == 3 ? noise(rng) : 0.0);
    return interpolate_cubic(pts, dim);
}

// The same path moved to constant Z = z (planar 3-D).
BSpline at_constant_z(const BSpline& s, double z) {
    std::vector<Vec3> pts = s.control_points();
    for (Vec3& p : pts) p.z() = z;
    return s.with_control_points(pts);
}

}  // namespace

TEST(PropertySmoothBand, EveryMethodToleranceAndDimensionStaysInTheBand) {
    const int per_cell = cases_for(tpsmooth::test::planned::smooth_band) / (2 * tolerance_count * 2);
    CaseCounter cases("smooth band (method x tolerance x dimension)");
    CaseCounter rejected("paper method rejects non-planar 3-D");
    std::mt19937 rng(20260813);
    int used_band[2] = {0, 0}, reverted[2] = {0, 0};  // [optimal, paper]
    for (const smooth::Method method : {smooth::Method::paper, smooth::Method::optimal}) {
        for (int k = 0; k < tolerance_count; ++k) {
            for (const int dim : {2, 3}) {
                for (int c = 0; c < per_cell; ++c) {
                    SCOPED_TRACE(::testing::Message() << smooth::method_name(method) << " dim " << dim << " case " << c);
                    const BSpline s = random_path(rng, dim, c);
                    std::optional<smooth::SmoothResult> r;
                    if (method == smooth::Method::paper && dim == 3) {
                        // Varying Z: a clear error naming the way out.
                        smooth::SmoothOptions o;
                        o.tolerance = tolerance(k);
                        try {
                            smooth::smooth_path(s, method, o);
                            ADD_FAILURE() << "non-planar 3-D pass accepted by the paper method";
                        } catch (const Unsupported& e) {
                            EXPECT_NE(std::string(e.what()).find("planar"), std::string::npos) << e.what();
                            EXPECT_NE(std::string(e.what()).find("--method optimal"), std::string::npos) << e.what();
                        }
                        ++rejected;
                        expect_in_band(at_constant_z(s, s.front().z()), method, tolerance(k), &r);
                    } else {
                        expect_in_band(s, method, tolerance(k), &r);
                    }
                    if (::testing::Test::HasFatalFailure()) return;
                    used_band[method == smooth::Method::paper] += r->deviation_certified > 0.5 * tolerance(k);
                    reverted[method == smooth::Method::paper] += r->reverted;
                    ++cases;
                }
            }
        }
    }
    EXPECT_EQ(cases.count(), per_cell * 2 * tolerance_count * 2);
    EXPECT_GE(rejected.count(), 1);
    // Not won by standing still: most results use more than half the band.
    EXPECT_GE(used_band[0], cases.count() / 2 / 2);
    EXPECT_GE(used_band[1], cases.count() / 2 / 3);
    std::printf("band used (> R/2): optimal %d, paper %d of %d each; reverted: optimal %d, paper %d\n", used_band[0],
                used_band[1], cases.count() / 2, reverted[0], reverted[1]);
}
