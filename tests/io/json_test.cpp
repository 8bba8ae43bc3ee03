// The tpsmooth-spline JSON format: exact round trips and located errors.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/json.hpp"
#include "support/error_text.hpp"
#include "support/random_spline.hpp"

using namespace tpsmooth;
using namespace tpsmooth::io;
using tpsmooth::test::random_spline;

namespace {


std::string expect_parse_error(const std::string& text) {
    try {
        read_json(text, "in.json");
    } catch (const ParseError& e) {
        return tpsmooth::test::located(e);
    }
    ADD_FAILURE() << "no ParseError for: " << text;
    return {};
}

}  // namespace

TEST(Json, WriteThenReadIsBitExactForEveryDegreeAndDimension) {
    std::mt19937 rng(42);
    for (int dim : {2, 3})
        for (int degree = 1; degree <= 7; ++degree) {
            Program p;
            p.passes.emplace_back(random_spline(rng, degree, dim));
            std::ostringstream out;
            write_json(out, p);
            const Program back = read_json(out.str(), "mem.json");
            ASSERT_EQ(back.passes.size(), 1u);
            const BSpline& a = p.passes[0].path;
            const BSpline& b = back.passes[0].path;
            EXPECT_EQ(a.degree(), b.degree());
            EXPECT_EQ(a.dimension(), b.dimension());
            EXPECT_EQ(a.knots(), b.knots());  // shortest round-trip text: exact
            ASSERT_EQ(a.size(), b.size());
            for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.control_points()[i], b.control_points()[i]);
        }
}

TEST(Json, SeveralPassesUseThePathsArray) {
    std::mt19937 rng(7);
    Program p;
    p.passes.emplace_back(random_spline(rng, 3, 2));
    p.passes.emplace_back(random_spline(rng, 2, 3));
    std::ostringstream out;
    write_json(out, p);
    EXPECT_NE(out.str().find("\"paths\""), std::string::npos);
    const Program back = read_json(out.str(), "mem.json");
    ASSERT_EQ(back.passes.size(), 2u);
    EXPECT_EQ(back.passes[1].path.degree(), 2);
    EXPECT_EQ(back.passes[1].path.dimension(), 3);
}

TEST(Json, HandWrittenFileGivesItsSpline) {
    // Given the issue's schema with a degree-1 spline from (0,0) to (2,4),
    // when read, then its midpoint is (1,2) (hand computation).
    const Program p = read_json(
        R"({"format":"tpsmooth-spline","version":1,"units":"mm","degree":1,"knots":[0,0,1,1],"control_points":[[0,0],[2,4]]})",
        "a.json");
    ASSERT_EQ(p.passes.size(), 1u);
    EXPECT_DOUBLE_EQ(p.passes[0].path.eval(0.5).x(), 1.0);
    EXPECT_DOUBLE_EQ(p.passes[0].path.eval(0.5).y(), 2.0);
}

TEST(Json, InchUnitsAreConvertedToMillimetres) {
    const Program p = read_json(
        R"({"format":"tpsmooth-spline","version":1,"units":"inch","degree":1,"knots":[0,0,1,1],"control_points":[[0,0],[1,2]]})",
        "a.json");
    EXPECT_DOUBLE_EQ(p.passes[0].path.back().y(), 50.8);
}

TEST(Json, ErrorsAreLocatedAndSayWhatWasExpected) {
    EXPECT_EQ(expect_parse_error(""), "in.json:1:1: error: empty file, expected a tpsmooth-spline JSON object");
    // NaN is no JSON literal: the parser stops at it (line 2, column 1).
    EXPECT_EQ(expect_parse_error("{\"format\":\"tpsmooth-spline\",\n NaN}").substr(0, 12), "in.json:2:2:");
    const std::string head = R"({"format":"tpsmooth-spline","version":1,"units":"mm",)";
    EXPECT_EQ(expect_parse_error(head + "\n\"degree\":3,\"knots\":[0,0,0,0,1,0.5,1,1,1],\"control_points\":[[0,0],[1,1],[2,0],[3,1],[4,0]]}"),
              "in.json:2:12: error: knot 5 (0.5) < knot 4 (1), expected non-decreasing knots");
    EXPECT_NE(expect_parse_error(head + R"("degree":2,"knots":[0,0,0,1,1],"control_points":[[0,0],[1,1],[2,0]]})")
                  .find("5 knots for 3 control points of degree 2, expected control points + degree + 1 = 6"),
              std::string::npos);
    EXPECT_NE(expect_parse_error(head + R"("degree":9,"knots":[0,1],"control_points":[[0,0]]})")
                  .find("degree 9, expected an integer from 1 to 7"),
              std::string::npos);
    EXPECT_NE(expect_parse_error(head + R"("degree":1,"knots":[0,0.5,1,1],"control_points":[[0,0],[1,1]]})")
                  .find("expected a clamped start"),
              std::string::npos);
    EXPECT_NE(expect_parse_error(head + R"("degree":1,"knots":[0,0,1,1],"control_points":[[0,0],[1,1,1]]})")
                  .find("control point 1 has 3 coordinates, expected 2"),
              std::string::npos);
    EXPECT_NE(expect_parse_error(head + R"("degree":1,"knots":[0,0,1,1],"control_points":[[0,0],[1,1e999]]})")
                  .find("expected a finite number"),
              std::string::npos);
    EXPECT_NE(expect_parse_error(R"({"format":"svg","version":1})").find("expected \"tpsmooth-spline\""),
              std::string::npos);
}

// Found by the smooth fuzz target: control points of 3e9 mm were read, and the
// evaluation of such a path rounds at 1e-7 mm, more than a tolerance of 3e-4
// mm can absorb in a sampled check. The bound of the other readers holds, in
// mm after the units (40 000 in = 1 016 000 mm).
TEST(Json, CoordinatesBeyondMaxCoordinateAreAnError) {
    const auto spline = [](const std::string& units, const std::string& x) {
        return "{\"format\":\"tpsmooth-spline\",\"version\":1,\"units\":\"" + units +
               "\",\"degree\":1,\"knots\":[0,0,1,1],\"control_points\":[[0,0],[" + x + ",1]]}";
    };
    EXPECT_EQ(read_json(spline("mm", "1000000"), "in.json").passes.size(), 1u);
    EXPECT_EQ(expect_parse_error(spline("mm", "3.2e9")),
              "in.json:1:83: error: control point 1 has a coordinate of 3.2e+09 mm, expected at most 1e+06 mm in "
              "magnitude");
    EXPECT_NE(expect_parse_error(spline("inch", "40000")).find("coordinate of 1.016e+06 mm"), std::string::npos);
}
