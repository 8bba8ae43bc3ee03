#include <gtest/gtest.h>

#include "tpsmooth/bspline/bspline.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;

TEST(BSpline, LineEvaluatesToHandValues) {
    const BSpline s = BSpline::line(Vec3(0, 0, 0), Vec3(2, 4, 0));
    EXPECT_DOUBLE_EQ(s.eval(0.25).x(), 0.5);
    EXPECT_DOUBLE_EQ(s.eval(0.25).y(), 1.0);
}
