// The optimizer's benchmark path: what its header promises, point by point.
#include <gtest/gtest.h>

#include <cmath>

#include "tpsmooth/cases/noisy_meander.hpp"

namespace {

using tpsmooth::cases::noisy_meander;

TEST(NoisyMeander, ControlPointsFollowTheMeanderWithinTheNoise) {
    // Given 500 points; then point i sits at x = i, within 0.05 mm of
    // 5 sin(i / 50) in y, on z = 0, and the noise is not zero (it spans
    // most of +-0.05).
    const auto s = noisy_meander(500);
    ASSERT_EQ(s.size(), 500u);
    EXPECT_EQ(s.degree(), 3);
    double lo = 0.0, hi = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto& p = s.control_points()[i];
        EXPECT_EQ(p.x(), static_cast<double>(i));
        const double e = p.y() - 5.0 * std::sin(static_cast<double>(i) / 50.0);
        EXPECT_LE(std::abs(e), 0.05);
        EXPECT_EQ(p.z(), 0.0);
        lo = std::min(lo, e), hi = std::max(hi, e);
    }
    EXPECT_LT(lo, -0.045);
    EXPECT_GT(hi, 0.045);
    // Uniform knots 1 apart on [0, n - 3]: n - 3 spans.
    EXPECT_EQ(s.breakpoints().size(), 498u);
    EXPECT_DOUBLE_EQ(s.breakpoints().back(), 497.0);
}

TEST(NoisyMeander, SameSeedSameBitsOtherSeedOtherPath) {
    EXPECT_EQ(noisy_meander(200).control_points(), noisy_meander(200).control_points());
    EXPECT_NE(noisy_meander(200, 1).control_points(), noisy_meander(200, 2).control_points());
}

}  // namespace
