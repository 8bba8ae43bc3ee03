// The property suite's size (at least 10^4 seeded cases in total).
#include <gtest/gtest.h>

#include "properties/property_cases.hpp"

TEST(PropertySuite, PlansAtLeastTenThousandCases) {
    EXPECT_GE(tpsmooth::test::planned::total, 10000);
    std::printf("[cases] property suite total (unscaled): %d, scale %g\n", tpsmooth::test::planned::total,
                tpsmooth::test::property_scale());
}
