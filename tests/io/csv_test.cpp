// CSV point lists: interpolated, located errors, write -> read identity.
#include <gtest/gtest.h>

#include <sstream>

#include "tpsmooth/error.hpp"
#include "tpsmooth/io/csv.hpp"

#include "support/error_text.hpp"

using namespace tpsmooth;
using namespace tpsmooth::io;

namespace {
std::string expect_parse_error(const std::string& text) {
    try {
        read_csv(text, "in.csv");
    } catch (const ParseError& e) {
        return tpsmooth::test::located(e);
    }
    ADD_FAILURE() << "no ParseError for: " << text;
    return {};
}
}  // namespace

TEST(Csv, PointsWithHeaderBecomeASplineThroughThem) {
    const Program p = read_csv("x,y\n0,0\n1,2\n3,3\n6,2\n", "a.csv");
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    EXPECT_EQ(s.degree(), 3);
    EXPECT_EQ(s.dimension(), 2);
    // Passes through the points at its breakpoints (chord-length parameters).
    const auto b = s.breakpoints();
    ASSERT_EQ(b.size(), 4u);
    EXPECT_NEAR((s.eval(b[2]) - Vec3(3, 3, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(b[1], std::sqrt(5.0), 1e-12);  // |(1,2) - (0,0)|
}

TEST(Csv, ThreeColumnsAreThreeDAndBlankLinesSeparatePasses) {
    const Program p = read_csv("0,0,1\n1,0,1.5\n2,1,2\n\n5,5,0\n6,6,0\n", "a.csv");
    ASSERT_EQ(p.passes.size(), 2u);
    EXPECT_EQ(p.passes[0].path.dimension(), 3);
    EXPECT_EQ(p.passes[1].source_line, 5u);
}

TEST(Csv, WriteThenReadGivesTheSameSpline) {
    const Program p = read_csv("0,0\n1,2\n3,3\n6,2\n7,-1\n", "a.csv");
    std::ostringstream out;
    write_csv(out, p);
    const Program back = read_csv(out.str(), "b.csv");
    const BSpline& a = p.passes[0].path;
    const BSpline& b = back.passes[0].path;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_NEAR((a.control_points()[i] - b.control_points()[i]).norm(), 0.0, 1e-9);
    for (std::size_t i = 0; i < a.knots().size(); ++i) EXPECT_NEAR(a.knots()[i], b.knots()[i], 1e-9);
}

TEST(Csv, ErrorsNameLineColumnAndExpectation) {
    EXPECT_EQ(expect_parse_error(""), "in.csv:1:1: error: no points, expected lines of x,y or x,y,z");
    EXPECT_EQ(expect_parse_error("x,y\n0,0\n1,abc\n"),
              "in.csv:3:3: error: 'abc' is not a number, expected a decimal coordinate");
    EXPECT_EQ(expect_parse_error("0,0\n1,nan\n"), "in.csv:2:3: error: coordinate nan, expected a finite number");
    EXPECT_EQ(expect_parse_error("0,0\n1,1,1\n"), "in.csv:2:1: error: 3 fields, expected 2 like the first data line");
    EXPECT_EQ(expect_parse_error("0,0,0,0\n"), "in.csv:1:1: error: 4 fields, expected x,y or x,y,z");
    EXPECT_EQ(expect_parse_error("1,1\n1,1\n"),
              "in.csv:1:1: error: a path of 2 point(s) (1 distinct), expected at least two distinct points");
}

// Found by the csv fuzz target (tests/fuzz/regressions/csv): coordinates of
// 1e16 mm read, but the written breakpoints did not read back (distinct
// points whose chord-length parameters rounded to equal knots: NaN control
// points).
TEST(Csv, FuzzFoundCoordinatesBeyondMaxCoordinateAreAnError) {
    EXPECT_EQ(expect_parse_error("0,0\n1,12153797500000036\n"),
              "in.csv:2:3: error: coordinate 12153797500000036, expected at most 1e+06 mm in magnitude");
    EXPECT_EQ(expect_parse_error("0,0\n-1000000.001,1\n"),
              "in.csv:2:1: error: coordinate -1000000.001, expected at most 1e+06 mm in magnitude");
    EXPECT_EQ(read_csv("0,0\n1000000,-1000000\n", "a.csv").passes.size(), 1u);
}
