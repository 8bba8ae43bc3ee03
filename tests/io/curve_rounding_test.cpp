// The writer's rounding of G5, G5.1 and G5.2 control points (io/curve_rounding):
// decimals and bounds by hand, which points stay exact, and the checks that
// keep a rounded pass reading back as the same pass.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "io/curve_rounding.hpp"

using namespace tpsmooth;
namespace cr = tpsmooth::io::detail;

namespace {

// A chain of cubic Bezier segments sharing their ends, cut back into segments.
std::vector<Bezier> segments_of(const std::vector<Vec3>& chain) {
    std::vector<Bezier> out;
    for (std::size_t k = 0; k + 3 < chain.size(); k += 3) out.push_back({{chain[k], chain[k + 1], chain[k + 2], chain[k + 3]}});
    return out;
}

// Two cubics of 3 mm meeting at (3, 0): the second leaves it turned by `turn_deg`.
std::vector<Vec3> two_cubics(double turn_deg) {
    const double a = turn_deg * std::numbers::pi / 180.0;
    const Vec3 d(std::cos(a), std::sin(a), 0.0);
    return {Vec3(0, 0, 0),          Vec3(1.00003, 0.20007, 0), Vec3(2.00004, 0, 0), Vec3(3, 0, 0),
            Vec3(3, 0, 0) + 1.00007 * d, Vec3(3, 0, 0) + 2.00001 * d + Vec3(0, 0.10003, 0),
            Vec3(3, 0, 0) + 3.0 * d};
}

}  // namespace

TEST(CurveRounding, DecimalsOfTheUnitWhereTheChordAllowsThem) {
    // Hand values: half a unit on two axes is sqrt(2)/2 10^-d (mm; 25.4 times it in
    // inches), and the usual decimals hold while that is within a twentieth of the chord.
    EXPECT_DOUBLE_EQ(cr::curve_rounding_bound(4, false), 0.5 * std::sqrt(2.0) * 1e-4);
    EXPECT_DOUBLE_EQ(cr::curve_rounding_bound(5, true), 0.5 * std::sqrt(2.0) * 25.4e-5);
    EXPECT_EQ(cr::curve_decimals(0.005, false), 4);  // 7.1e-5 <= 2.5e-4
    EXPECT_EQ(cr::curve_decimals(0.001, false), 5);  // 7.1e-5 > 5e-5
    EXPECT_EQ(cr::curve_decimals(0.001, true), 6);   // 1.8e-4, then 1.8e-5 <= 5e-5
    EXPECT_EQ(cr::curve_decimals(0.01, true), 5);    // 1.8e-4 <= 5e-4
    EXPECT_EQ(cr::curve_decimals(1e-6, false), 8);   // 7.1e-9 <= 5e-8 < 7.1e-8
}

TEST(CurveRounding, EndsAndTheirNeighboursStayExactUnlessFarOrOnTheGrid) {
    // Given 4 decimals in mm (10^4 units = 1 mm): the start is on the grid, the
    // end is not; the leg from the start is 1.3 mm (rounded), the leg to the end 0.5 mm (exact).
    const std::vector<Vec3> chain{Vec3(0, 0, 2), Vec3(1.23456, 0.5, 2), Vec3(2.00004, 1.99996, 2),
                                  Vec3(2.333333, 1.6, 2)};
    const cr::RoundedChain c = cr::rounded_chain(chain, 4, false);
    ASSERT_EQ(c.points.size(), 4u);
    EXPECT_FALSE(c.exact[0]);
    EXPECT_EQ(c.points[0], chain[0]);
    EXPECT_FALSE(c.exact[1]);
    EXPECT_NEAR(c.points[1].x(), 1.2346, 1e-12);
    EXPECT_NEAR(c.points[1].y(), 0.5, 1e-12);
    EXPECT_EQ(c.points[1].z(), 2.0);  // Z is not a G5 word: left as it was
    EXPECT_TRUE(c.exact[2]);
    EXPECT_EQ(c.points[2], chain[2]);
    EXPECT_TRUE(c.exact[3]);
    EXPECT_EQ(c.points[3], chain[3]);
    // Every point within the bound of its exact place.
    for (std::size_t k = 0; k < 4; ++k) EXPECT_LE((c.points[k] - chain[k]).norm(), cr::curve_rounding_bound(4, false));
}

TEST(CurveRounding, AJointNearTheBreakOrAShortLegKeepsMoreDecimals) {
    // Given a 20 degree joint, 4 decimals read back alike.
    {
        const std::vector<Vec3> chain = two_cubics(20.0);
        const auto exact = segments_of(chain);
        EXPECT_TRUE(cr::reads_back_alike(exact, segments_of(cr::rounded_chain(chain, 4, false).points), 4, false, 30.0));
    }
    // Given a joint a thousandth of a degree from the 30 degree break, no rounding does.
    {
        const std::vector<Vec3> chain = two_cubics(29.999);
        const auto exact = segments_of(chain);
        for (int d = 4; d < 10; ++d)
            EXPECT_FALSE(cr::reads_back_alike(exact, segments_of(cr::rounded_chain(chain, d, false).points), d, false, 30.0))
                << d;
    }
    // Given an inner leg of 0.005 mm along the first (50 units at 4 decimals, 500
    // at 5), 5 decimals are the fewest.
    {
        std::vector<Vec3> chain = two_cubics(20.0);
        chain[2] = chain[1] + 0.005 * (chain[1] - chain[0]).normalized();
        const auto exact = segments_of(chain);
        EXPECT_FALSE(cr::reads_back_alike(exact, segments_of(cr::rounded_chain(chain, 4, false).points), 4, false, 30.0));
        EXPECT_TRUE(cr::reads_back_alike(exact, segments_of(cr::rounded_chain(chain, 5, false).points), 5, false, 30.0));
    }
}

TEST(CurveRounding, ACurveRoundedOntoItsChordIsRefused) {
    // Given a cubic whose inner points are 3e-5 mm off its chord: at 4 decimals
    // they round onto it (LinuxCNC runs a G5 of collinear points off the path).
    const std::vector<Vec3> chain{Vec3(0, 0, 0), Vec3(1.5, 0.00003, 0), Vec3(3.5, -0.00003, 0), Vec3(5, 0, 0)};
    const auto exact = segments_of(chain);
    ASSERT_FALSE(cr::straight_segment(exact[0]));
    EXPECT_FALSE(cr::reads_back_alike(exact, segments_of(cr::rounded_chain(chain, 4, false).points), 4, false, 30.0));
    EXPECT_TRUE(cr::reads_back_alike(exact, segments_of(cr::rounded_chain(chain, 5, false).points), 5, false, 30.0));
}
