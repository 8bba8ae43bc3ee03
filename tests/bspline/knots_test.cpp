// Knot vector validation (each rule with its message) and knot queries.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"

using tpsmooth::BSpline;
using tpsmooth::Vec3;

namespace {

// The message of the InvalidSpline thrown by validate_knots, or "" if none.
std::string knot_error(std::vector<double> knots, int degree, std::size_t points) {
    try {
        tpsmooth::validate_knots(knots, degree, points);
    } catch (const tpsmooth::InvalidSpline& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Knots, ValidClampedVectorsPass) {
    EXPECT_EQ(knot_error({0, 0, 0, 1, 2, 2, 2}, 2, 4), "");
    EXPECT_EQ(knot_error({0, 0, 0, 1, 1, 2, 2, 2}, 2, 5), "");  // interior multiplicity = degree
    EXPECT_EQ(knot_error({0, 0, 1, 1}, 1, 2), "");
}

TEST(Knots, DecreasingKnotIsNamed) {
    EXPECT_EQ(knot_error({0, 0, 0, 1, 0.5, 2, 2, 2}, 2, 5),
              "knot 4 (0.5) < knot 3 (1), expected non-decreasing knots");
}

TEST(Knots, UnclampedStartAndEndAreNamed) {
    EXPECT_EQ(knot_error({0, 0, 0.5, 1, 2, 2, 2}, 2, 4),
              "knot 2 (0.5) differs from knot 0 (0), expected a clamped start (first 3 "
              "knots equal)");
    EXPECT_EQ(knot_error({0, 0, 0, 1, 1.5, 2, 2}, 2, 4),
              "knot 4 (1.5) differs from the last knot (2), expected a clamped end (last 3 "
              "knots equal)");
    EXPECT_EQ(knot_error({0, 0, 0, 0, 2, 2, 2}, 2, 4),
              "start knot 0 repeated more than degree + 1 = 3 times, expected end "
              "multiplicity degree + 1");
    EXPECT_EQ(knot_error({0, 0, 0, 2, 2, 2, 2}, 2, 4),
              "end knot 2 repeated more than degree + 1 = 3 times, expected end "
              "multiplicity degree + 1");
}

TEST(Knots, InteriorMultiplicityAboveDegreeIsNamed) {
    EXPECT_EQ(knot_error({0, 0, 0, 1, 1, 1, 2, 2, 2}, 2, 6),
              "interior knot 1 (index 3) has multiplicity 3, expected at most the degree 2");
}

TEST(Knots, WrongSizeIsNamed) {
    EXPECT_EQ(knot_error({0, 0, 0, 2, 2, 2}, 2, 4),
              "6 knots for 4 control points of degree 2, expected control points + degree "
              "+ 1 = 7");
    EXPECT_EQ(knot_error({0, 0, 0, 1, 1, 1}, 2, 2),
              "2 control points for degree 2, expected at least degree + 1 = 3");
}

TEST(Knots, DegreeOutOfRangeIsNamed) {
    EXPECT_EQ(knot_error({0, 1}, 0, 1), "degree 0, expected a degree from 1 to 7");
    EXPECT_EQ(knot_error(std::vector<double>(18, 0.0), 8, 9),
              "degree 8, expected a degree from 1 to 7");
}

TEST(Knots, NonFiniteKnotIsNamed) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(knot_error({0, 0, 0, nan, 2, 2, 2}, 2, 4),
              "knot 3 is nan, expected a finite number");
    EXPECT_EQ(knot_error({0, 0, 0, 1, inf, inf, inf}, 2, 4),
              "knot 4 is inf, expected a finite number");
}

TEST(Knots, EmptyRangeIsNamed) {
    EXPECT_EQ(knot_error({1, 1, 1, 1, 1, 1}, 2, 3),
              "all knots equal 1, expected a parameter range of positive length");
}

TEST(Knots, ConstructorChecksKnotsPointsAndDimension) {
    const std::vector<double> k{0, 0, 0, 1, 1, 1};
    const std::vector<Vec3> ok{Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)};
    EXPECT_THROW(BSpline(2, {0, 0, 0, 1, 0.5, 1, 1}, {ok[0], ok[1], ok[2], ok[0]}), tpsmooth::InvalidSpline);
    try {
        BSpline(2, k, {Vec3(0, 0, 0), Vec3(1, 1, 0.5), Vec3(2, 0, 0)});
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidSpline& e) {
        EXPECT_STREQ(e.what(), "control point 1 has z = 0.5 in a 2-D spline, expected z = 0");
    }
    try {
        BSpline(2, k, {Vec3(0, 0, 0), Vec3(std::nan(""), 1, 0), Vec3(2, 0, 0)});
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidSpline& e) {
        EXPECT_STREQ(e.what(),
                     "control point 1 (nan, 1, 0) is not finite, expected finite coordinates");
    }
    try {
        BSpline(2, k, ok, 4);
        FAIL() << "no throw";
    } catch (const tpsmooth::InvalidSpline& e) {
        EXPECT_STREQ(e.what(), "dimension 4, expected 2 or 3");
    }
}

TEST(Knots, FindSpanMapsEachParameterToItsSpan) {
    // knots [0,0,0,1,1,2,3,3,3] (degree 2, 6 points): spans [0,1) at index 2,
    // [1,2) at index 4 (the empty span [1,1] is index 3), [2,3] at index 5.
    const std::vector<double> k{0, 0, 0, 1, 1, 2, 3, 3, 3};
    EXPECT_EQ(tpsmooth::find_span(k, 2, 0.0), 2u);
    EXPECT_EQ(tpsmooth::find_span(k, 2, 0.99), 2u);
    EXPECT_EQ(tpsmooth::find_span(k, 2, 1.0), 4u);
    EXPECT_EQ(tpsmooth::find_span(k, 2, 1.5), 4u);
    EXPECT_EQ(tpsmooth::find_span(k, 2, 2.0), 5u);
    EXPECT_EQ(tpsmooth::find_span(k, 2, 3.0), 5u);   // the end: last non-empty span
    EXPECT_EQ(tpsmooth::find_span(k, 2, 7.0), 5u);   // clamped
    EXPECT_EQ(tpsmooth::find_span(k, 2, -1.0), 2u);  // clamped
}

TEST(Knots, BreakpointsMultiplicityAndClampedKnots) {
    const std::vector<double> k{0, 0, 0, 1, 1, 2, 3, 3, 3};
    EXPECT_EQ(tpsmooth::breakpoints(k, 2), (std::vector<double>{0, 1, 2, 3}));
    EXPECT_EQ(tpsmooth::multiplicity(k, 1.0), 2);
    EXPECT_EQ(tpsmooth::multiplicity(k, 3.0), 3);
    EXPECT_EQ(tpsmooth::multiplicity(k, 0.5), 0);
    const std::vector<double> interior{1, 2};
    EXPECT_EQ(tpsmooth::clamped_knots(2, 0, 3, interior, 2), (std::vector<double>{0, 0, 0, 1, 1, 2, 2, 3, 3, 3}));
}
