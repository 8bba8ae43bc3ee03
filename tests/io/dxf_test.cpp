// DXF through dxflib: SPLINE entities exactly, polylines and LINE chains
// interpolated, $INSUNITS, SPLINE writing, and every bad input located by
// the line of its group code. Inputs: tests/data/dxf (hand-written).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/dxf.hpp"
#include "tpsmooth/tolerances.hpp"

#include "support/error_text.hpp"

using namespace tpsmooth;
using namespace tpsmooth::io;
namespace fs = std::filesystem;

namespace {

std::string data(const std::string& name) { return std::string(TPSMOOTH_TEST_DATA) + "/dxf/" + name; }

// A fresh folder per test, removed at the end.
class TempDir {
public:
    TempDir() {
        std::random_device rd;
        path_ = fs::temp_directory_path() / ("tpsmooth-dxf-" + std::to_string(rd()) + std::to_string(rd()));
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    fs::path path_;
};

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Knots with interior multiplicities 1..degree, so the round trip sees
// repeated knots (C0 joints for multiplicity = degree).
BSpline random_spline(std::mt19937& rng, int degree, int dimension) {
    std::uniform_real_distribution<double> coord(-500.0, 500.0);
    std::vector<double> interior;
    double u = 0.0;
    for (int m = 1; m <= degree; ++m) {
        u += std::uniform_real_distribution<double>(0.01, 3.0)(rng);
        for (int r = 0; r < m; ++r) interior.push_back(u);
    }
    const double end = u + 1.0 / 3.0;
    std::vector<double> knots(static_cast<std::size_t>(degree) + 1, -0.1);
    knots.insert(knots.end(), interior.begin(), interior.end());
    knots.insert(knots.end(), static_cast<std::size_t>(degree) + 1, end);
    const std::size_t n = knots.size() - static_cast<std::size_t>(degree) - 1;
    std::vector<Vec3> pts;
    for (std::size_t i = 0; i < n; ++i) pts.emplace_back(coord(rng), coord(rng), dimension == 3 ? coord(rng) : 0.0);
    return BSpline(degree, knots, pts, dimension);
}

void expect_same_spline(const BSpline& a, const BSpline& b, double tolerance) {
    EXPECT_EQ(a.degree(), b.degree());
    EXPECT_EQ(a.dimension(), b.dimension());
    ASSERT_EQ(a.knots().size(), b.knots().size());
    for (std::size_t i = 0; i < a.knots().size(); ++i) EXPECT_NEAR(a.knots()[i], b.knots()[i], tolerance) << "knot " << i;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_LE((a.control_points()[i] - b.control_points()[i]).norm(), tolerance) << "control point " << i;
}

}  // namespace

// ------------------------------------------------------------------ writer

TEST(Dxf, WriteThenReadKeepsDegreeKnotsAndControlPointsOfEveryDegreeAndDimension) {
    // Given one pass per degree 1..7 and dimension, with interior knot
    // multiplicities 1..degree.
    std::mt19937 rng(2008);
    Program p;
    for (int dim : {2, 3})
        for (int degree = 1; degree <= 7; ++degree) p.passes.emplace_back(random_spline(rng, degree, dim));
    TempDir dir;
    const std::string path = dir.file("round.dxf");

    // When written and read back.
    write_dxf(path, p);
    const Program back = read_dxf(path);

    // Then every pass is the same spline, in order. Numbers are written as the
    // shortest text that reads back as the same double, so the trip is exact
    // (the issue asks for 1e-9).
    ASSERT_EQ(back.passes.size(), p.passes.size());
    for (std::size_t i = 0; i < p.passes.size(); ++i) {
        SCOPED_TRACE("pass " + std::to_string(i));
        expect_same_spline(p.passes[i].path, back.passes[i].path, 0.0);
    }
    EXPECT_TRUE(back.items.empty());
    EXPECT_EQ(back.units, "mm");
}

TEST(Dxf, WriteKeepsTinyAndLargeCoordinatesThatDxflibsRealFormatWouldLose) {
    // Given coordinates dxflib's "%.16f" turns into 0 (1e-20) or rounds
    // (17 significant digits at the largest magnitude the readers accept,
    // tol::max_coordinate; beyond it reading is an error, tested below).
    const BSpline s(1, {0, 0, 1, 1}, {Vec3(1.2345678901234567e-20, -3e-17, 0), Vec3(9.8765432109876543e5, 0.1, 0)});
    Program p;
    p.passes.emplace_back(s);
    TempDir dir;
    write_dxf(dir.file("x.dxf"), p);
    // Then they read back bit for bit.
    expect_same_spline(s, read_dxf(dir.file("x.dxf")).passes.at(0).path, 0.0);
}

TEST(Dxf, WrittenFileIsAnR2000DxfWithOneSplineEntityPerPassAndPlanarFlag) {
    std::mt19937 rng(5);
    Program p;
    p.passes.emplace_back(random_spline(rng, 3, 2));
    p.passes.emplace_back(random_spline(rng, 2, 3));
    TempDir dir;
    write_dxf(dir.file("a.dxf"), p);
    const std::string text = read_text(dir.file("a.dxf"));
    EXPECT_NE(text.find("AC1015"), std::string::npos);
    EXPECT_NE(text.find("$INSUNITS\n 70\n4\n"), std::string::npos);
    // dxflib writes group code 70 (flags) right before 71 (degree): 8 = planar.
    EXPECT_NE(text.find(" 70\n8\n 71\n3\n"), std::string::npos);
    EXPECT_NE(text.find(" 70\n0\n 71\n2\n"), std::string::npos);
    std::size_t splines = 0;
    for (std::size_t at = text.find("\nSPLINE\n"); at != std::string::npos; at = text.find("\nSPLINE\n", at + 1)) ++splines;
    EXPECT_EQ(splines, 2u);
    EXPECT_TRUE(text.ends_with("EOF\n"));
}

TEST(Dxf, WriteReplacesTheTargetAndLeavesNoTemporaryFile) {
    TempDir dir;
    const std::string path = dir.file("out.dxf");
    write_text(path, "old content");
    Program p;
    p.passes.emplace_back(BSpline::line(Vec3(0, 0, 0), Vec3(1, 2, 0)));
    write_dxf(path, p);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.dxf"});
    EXPECT_NE(read_text(path), "old content");
}

TEST(Dxf, WriteIntoAMissingFolderThrowsIoErrorAndCreatesNothing) {
    TempDir dir;
    Program p;
    p.passes.emplace_back(BSpline::line(Vec3(0, 0, 0), Vec3(1, 2, 0)));
    EXPECT_THROW(write_dxf(dir.file("missing/out.dxf"), p), IoError);
    EXPECT_TRUE(dir.entries().empty());
}

// ------------------------------------------------------------------ reader

TEST(Dxf, HandWrittenSplineGivesTheSplineOfItsGroupCodes) {
    // Given spline_2d.dxf: a planar cubic SPLINE, weights all 1, normal (0,0,1).
    const Program p = read_dxf(data("spline_2d.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    // Then the spline is exactly the numbers of the file.
    const BSpline expected(3, {0, 0, 0, 0, 0.5, 1, 1, 1, 1},
                           {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 3, 0), Vec3(5, 1, 0), Vec3(6, 0, 0)}, 2);
    expect_same_spline(p.passes[0].path, expected, 0.0);
    EXPECT_EQ(p.passes[0].source_line, 5u);  // the group code 0 before "SPLINE"
    EXPECT_EQ(p.passes[0].source_line_end, 80u);  // last value line before "0 ENDSEC" on line 81
}

TEST(Dxf, WindowsLineEndsReadTheSameAsUnixOnes) {
    std::string text = read_text(data("spline_2d.dxf"));
    std::string crlf;
    for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    TempDir dir;
    write_text(dir.file("crlf.dxf"), crlf);
    expect_same_spline(read_dxf(dir.file("crlf.dxf")).passes.at(0).path,
                       read_dxf(data("spline_2d.dxf")).passes.at(0).path, 0.0);
}

TEST(Dxf, InsunitsInchConvertsControlPointsToMillimetresAndKeepsKnots) {
    // Given spline_3d_inch.dxf: $INSUNITS 1, a 3-D quadratic with control
    // points (0,0,0) (1,0,1) (1,1,2) (0,1,3) inches.
    const Program p = read_dxf(data("spline_3d_inch.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    // Then the points are 25.4 times larger (1 in = 25.4 mm exactly), the knots unchanged.
    const double in = 25.4;
    const BSpline expected(2, {0, 0, 0, 1, 2, 2, 2},
                           {Vec3(0, 0, 0), Vec3(in, 0, in), Vec3(in, in, 2 * in), Vec3(0, in, 3 * in)}, 3);
    expect_same_spline(p.passes[0].path, expected, 1e-12);
    EXPECT_EQ(p.units, "inch");
}

TEST(Dxf, LwpolylineIsInterpolatedThroughItsVertices) {
    const std::vector<Vec3> vertices{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(20, 5, 0), Vec3(30, 5, 0)};
    const Program p = read_dxf(data("lwpolyline.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    // Then it is the chord-length cubic through the vertices...
    expect_same_spline(s, interpolate_cubic(vertices, 2), 0.0);
    // ...which passes through each vertex at its chord-length parameter.
    const auto t = chord_length_parameters(vertices);
    for (std::size_t i = 0; i < vertices.size(); ++i) EXPECT_LE((s.eval(s.t_min() + t[i]) - vertices[i]).norm(), 1e-9);
}

TEST(Dxf, ConnectedLinesChainIntoOnePassAndADisconnectedLineStartsAnother) {
    // Given lines.dxf: (0,0)-(10,0), (10,0)-(20,5), (20,5)-(30,5), then (50,50,1)-(60,50,2).
    const Program p = read_dxf(data("lines.dxf"));
    ASSERT_EQ(p.passes.size(), 2u);
    const std::vector<Vec3> chain{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(20, 5, 0), Vec3(30, 5, 0)};
    expect_same_spline(p.passes[0].path, interpolate_cubic(chain, 2), 0.0);
    EXPECT_EQ(p.passes[0].source_line, 5u);  // 16 lines per LINE: lines 5-20, 21-36, 37-52
    EXPECT_EQ(p.passes[0].source_line_end, 52u);
    const BSpline& second = p.passes[1].path;
    EXPECT_EQ(second.dimension(), 3);
    EXPECT_LE((second.front() - Vec3(50, 50, 1)).norm(), 1e-12);
    EXPECT_LE((second.back() - Vec3(60, 50, 2)).norm(), 1e-12);
    EXPECT_EQ(p.passes[1].source_line, 53u);
}

TEST(Dxf, ThreeDimensionalPolylineWithVerticesIsInterpolatedThroughThem) {
    const std::vector<Vec3> vertices{Vec3(0, 0, 0), Vec3(10, 0, 1), Vec3(10, 10, 2)};
    const Program p = read_dxf(data("polyline_3d.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    expect_same_spline(p.passes[0].path, interpolate_cubic(vertices, 3), 0.0);
    EXPECT_EQ(p.passes[0].source_line, 5u);
    EXPECT_EQ(p.passes[0].source_line_end, 58u);  // the SEQEND entity's last line
}

TEST(Dxf, LwpolylineWithMirroredExtrusionIsMappedFromItsObjectCoordinates) {
    // Given extrusion (0,0,-1) and elevation 2.5: the arbitrary axis
    // algorithm gives Ax = Wy x N = (-1,0,0), Ay = N x Ax = (0,1,0), so an
    // object point (x, y, elevation) is (-x, y, -elevation) in world coordinates.
    const Program p = read_dxf(data("lwpolyline_ocs_mirrored.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    const std::vector<Vec3> world{Vec3(-1, 0, -2.5), Vec3(-2, 0, -2.5), Vec3(-3, 1, -2.5)};
    expect_same_spline(p.passes[0].path, interpolate_cubic(world, 3), 1e-12);
}

TEST(Dxf, ClosedLwpolylineRepeatsItsFirstVertex) {
    TempDir dir;
    write_text(dir.file("c.dxf"),
               "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n90\n3\n70\n1\n10\n0\n20\n0\n10\n10\n20\n0\n10\n5\n20\n8\n"
               "0\nENDSEC\n0\nEOF\n");
    const Program p = read_dxf(dir.file("c.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    const std::vector<Vec3> loop{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(5, 8, 0), Vec3(0, 0, 0)};
    expect_same_spline(p.passes[0].path, interpolate_cubic(loop, 2), 0.0);
}

TEST(Dxf, BulgeOfOneBecomesASemicircleWithinTheArcTolerance) {
    // Given bulge.dxf: a line (-10,0)-(0,0), then bulge 1 to (10,0): sweep
    // 4·atan(1) = 180° counter-clockwise, so the centre is (5,0), radius 5,
    // and the arc runs below the chord through (5,-5).
    const Program p = read_dxf(data("bulge.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    EXPECT_LE((s.front() - Vec3(-10, 0, 0)).norm(), 1e-12);
    EXPECT_LE((s.back() - Vec3(10, 0, 0)).norm(), 1e-12);
    double lowest = 0.0;
    for (int i = 0; i <= 2000; ++i) {
        const Vec3 q = s.eval(s.t_min() + (s.t_max() - s.t_min()) * i / 2000.0);
        lowest = std::min(lowest, q.y());
        if (q.x() <= 0.0) {
            EXPECT_NEAR(q.y(), 0.0, 1e-12) << "line part at x = " << q.x();
        } else {
            EXPECT_NEAR((q - Vec3(5, 0, 0)).norm(), 5.0, tol::arc_to_cubic) << "arc part at x = " << q.x();
            EXPECT_LE(q.y(), 1e-12);
        }
    }
    EXPECT_NEAR(lowest, -5.0, tol::arc_to_cubic);
}

TEST(Dxf, ClosedPeriodicSplineWithUnclampedKnotsIsClampedExactly) {
    // Given a uniform periodic cubic: knots 0..9, six control points, flags
    // 1 | 2 | 8 (closed, periodic, planar). Its curve is the range [3, 6].
    const std::vector<Vec3> P{Vec3(0, 0, 0), Vec3(4, -1, 0), Vec3(7, 3, 0), Vec3(4, 8, 0), Vec3(-1, 6, 0), Vec3(-3, 2, 0)};
    std::string text = "0\nSECTION\n2\nENTITIES\n0\nSPLINE\n70\n11\n71\n3\n72\n10\n73\n6\n";
    for (int k = 0; k <= 9; ++k) text += "40\n" + std::to_string(k) + "\n";
    for (const Vec3& q : P) text += "10\n" + std::to_string(q.x()) + "\n20\n" + std::to_string(q.y()) + "\n30\n0\n";
    text += "0\nENDSEC\n0\nEOF\n";
    TempDir dir;
    write_text(dir.file("periodic.dxf"), text);

    const Program p = read_dxf(dir.file("periodic.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    EXPECT_EQ(s.knots(), (std::vector<double>{3, 3, 3, 3, 4, 5, 6, 6, 6, 6}));
    // Then it matches the closed form of the uniform cubic B-spline on every
    // span [j, j+1): C = sum of b_r(u) P[j-3+r] with the uniform basis.
    for (int i = 0; i <= 60; ++i) {
        const double t = 3.0 + 3.0 * i / 60.0;
        const int j = std::min(5, static_cast<int>(std::floor(t)));
        const double u = t - j;
        const double b[4] = {std::pow(1 - u, 3) / 6, (3 * u * u * u - 6 * u * u + 4) / 6,
                             (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6, u * u * u / 6};
        Vec3 c = Vec3::Zero();
        for (int r = 0; r < 4; ++r) c += b[r] * P[static_cast<std::size_t>(j - 3 + r)];
        EXPECT_LE((s.eval(t) - c).norm(), 1e-12) << "t = " << t;
    }
}

TEST(Dxf, EntitiesInsideBlocksAreNotPasses) {
    TempDir dir;
    write_text(dir.file("b.dxf"),
               "0\nSECTION\n2\nBLOCKS\n0\nBLOCK\n2\nb\n0\nLINE\n10\n0\n20\n0\n11\n1\n21\n1\n0\nENDBLK\n0\nENDSEC\n"
               "0\nSECTION\n2\nENTITIES\n0\nLINE\n10\n5\n20\n5\n11\n6\n21\n5\n0\nENDSEC\n0\nEOF\n");
    const Program p = read_dxf(dir.file("b.dxf"));
    ASSERT_EQ(p.passes.size(), 1u);
    EXPECT_LE((p.passes[0].path.front() - Vec3(5, 5, 0)).norm(), 1e-12);
    EXPECT_EQ(p.passes[0].source_line, 27u);  // the group code 0 of the LINE in ENTITIES
}

TEST(Dxf, MissingFileIsAnIoError) { EXPECT_THROW(read_dxf(data("does_not_exist.dxf")), IoError); }

// --------------------------------------------------------------- bad input

struct BadCase {
    const char* file;
    int line;  // of the offending group code
    const char* message;
};

TEST(Dxf, EveryBadInputGivesItsMessageAtTheLineOfItsGroupCode) {
    const BadCase cases[] = {
        {"empty.dxf", 1, "empty file, expected DXF group code / value pairs ending with 0 EOF"},
        {"truncated_mid_entity.dxf", 5,
         "truncated file: it ends inside this SPLINE entity, expected the rest of the entity, 0 ENDSEC and 0 EOF"},
        {"odd_lines.dxf", 41,
         "truncated file: group code 10 has no value line, expected a value after every group code"},
        {"no_eof.dxf", 65, "truncated file: no EOF marker, expected 0 EOF at the end"},
        {"not_a_number.dxf", 41, "value 'abc' of group code 10 is not a number, expected a number"},
        {"nan.dxf", 43, "value 'nan' of group code 20 is not finite, expected a finite number"},
        {"inf.dxf", 25, "value 'inf' of group code 40 is not finite, expected a finite number"},
        {"bad_group_code.dxf", 1,
         "group code 'xx' is not a group code, expected an integer from 0 to 1071 (DXF alternates group code "
         "lines and value lines)"},
        {"rational.dxf", 49, "rational spline (weight 2.5 at control point 1), expected weights of 1"},
        {"decreasing_knots.dxf", 5, "invalid SPLINE: knot 5 (0.3) < knot 4 (0.6), expected non-decreasing knots"},
        {"unclamped_knots.dxf", 5,
         "invalid SPLINE: knot 1 (1) differs from knot 0 (0), expected a clamped start (first 4 knots equal)"},
        {"knot_count_declared.dxf", 13,
         "SPLINE declares 10 knots (group code 72) but has 9 (group code 40), expected as many as declared"},
        {"knot_count_wrong.dxf", 5,
         "invalid SPLINE: 8 knots for 5 control points of degree 3, expected control points + degree + 1 = 9"},
        {"degree_8.dxf", 5, "invalid SPLINE: degree 8, expected a degree from 1 to 7"},
        {"no_paths.dxf", 1, "no SPLINE, LWPOLYLINE, POLYLINE, LINE, ARC or CIRCLE entity, expected at least one path"},
        {"insunits_miles.dxf", 7,
         "$INSUNITS 3 is not a unit tpsmooth converts, expected 0 (unitless, read as mm), 1 (inch), 2 (foot), "
         "4 (mm), 5 (cm), 6 (m), 8 (microinch), 9 (mil), 13 (micron) or 14 (decimetre)"},
        {"fit_points_only.dxf", 5,
         "SPLINE defined by fit points only, expected control points (group code 10) and knots"},
        {"polygon_mesh.dxf", 5,
         "POLYLINE is a polygon or polyface mesh (flags 16), expected a 2-D or 3-D polyline"},
        {"lwpolyline_count.dxf", 9,
         "LWPOLYLINE declares 5 vertices (group code 90) but has 2 (group code 10), expected as many as declared"},
    };
    for (const BadCase& c : cases) {
        SCOPED_TRACE(c.file);
        const std::string path = data(std::string("bad/") + c.file);
        try {
            read_dxf(path);
            ADD_FAILURE() << "no ParseError";
        } catch (const ParseError& e) {
            EXPECT_EQ(std::string(e.what()), c.message);
            EXPECT_EQ(e.file(), path);
            EXPECT_EQ(e.line(), c.line);
            EXPECT_EQ(e.column(), 1);
            EXPECT_EQ(e.where(), path + ":" + std::to_string(c.line) + ":1");
        }
    }
}

namespace {
// The message of the ParseError reading `text` throws, or "no ParseError".
std::string parse_error_of(const std::string& text) {
    try {
        read_dxf_text(text, "in.dxf");
    } catch (const ParseError& e) {
        return tpsmooth::test::located(e);
    }
    return "no ParseError";
}
}  // namespace


// Found by the dxf fuzz target (tests/fuzz/regressions/dxf): dxflib reads a
// "999 dxflib" comment as its version stamp and threw std::out_of_range
// ("internal error", status 1) when the version was missing or cut short by
// a NUL byte.
TEST(Dxf, FuzzFoundDxflibCommentWithoutVersionAndNulBytesAreParseErrors) {
    const std::string line = "  0\nSECTION\n  2\nENTITIES\n  0\nLINE\n  8\n0\n 10\n0\n 20\n0\n 11\n1\n 21\n1\n  0\nENDSEC\n  0\nEOF\n";
    EXPECT_EQ(read_dxf_text(line, "in.dxf").passes.size(), 1u);
    EXPECT_EQ(parse_error_of("999\ndxflib\n" + line),
              "in.dxf:1:1: error: comment 'dxflib' without a version, expected 'dxflib X.Y.Z.W' or another comment");
    EXPECT_EQ(parse_error_of("999\ndxflib" + std::string(1, '\0') + " 3.26.4.0\n" + line),
              "in.dxf:2:1: error: NUL byte in the value of group code 999, expected a text DXF file");
    EXPECT_EQ(read_dxf_text("999\ndxflib 3.26.4.0\n" + line, "in.dxf").passes.size(), 1u);
}

// Found by the dxf fuzz target (regressions/dxf/after_eof_hung_dxflib.dxf):
// dxflib read on past "0 EOF" and hung in a SPLINE's knot data on what
// followed; the groups after EOF are not DXF and are not read at all.
TEST(Dxf, FuzzFoundGroupsAfterEofAreNotRead) {
    const std::string line = "  0\nSECTION\n  2\nENTITIES\n  0\nLINE\n  8\n0\n 10\n0\n 20\n0\n 11\n1\n 21\n1\n  0\nENDSEC\n  0\nEOF\n";
    const Program p = read_dxf_text(line + "  0\nSECTION\n  2\nENTITIES\n  0\nLINE\n 10\n5\n 20\n5\n 11\n6\n 21\n6\n", "in.dxf");
    EXPECT_EQ(p.passes.size(), 1u);
}

// The coordinate bound of the G-code and CSV readers holds for DXF too, in mm
// after $INSUNITS: 2e6 mm directly, and 50 000 in = 1.27e6 mm.
TEST(Dxf, CoordinatesBeyondMaxCoordinateAreParseErrors) {
    const auto entities = [](const std::string& x1) {
        return "  0\nSECTION\n  2\nENTITIES\n  0\nLWPOLYLINE\n  8\n0\n 90\n2\n 10\n0\n 20\n0\n 10\n" + x1 +
               "\n 20\n1\n  0\nENDSEC\n  0\nEOF\n";
    };
    EXPECT_EQ(read_dxf_text(entities("1000000"), "in.dxf").passes.size(), 1u);
    EXPECT_EQ(parse_error_of(entities("2000000")),
              "in.dxf:5:1: error: entity reaches a coordinate of 2e+06 mm, expected at most 1e+06 mm in magnitude");
    const std::string inch = "  0\nSECTION\n  2\nHEADER\n  9\n$INSUNITS\n 70\n1\n  0\nENDSEC\n";
    EXPECT_EQ(parse_error_of(inch + entities("50000")),
              "in.dxf:15:1: error: entity reaches a coordinate of 1.27e+06 mm, expected at most 1e+06 mm in magnitude");
}

// Fuzz finding (timeout): a bulge of 1e15 on a chord of 10 mm is an arc of
// radius 10 (1e30 + 1) / (4e15) = 2.5e15 mm, one turn less 4e-15 rad:
// 0.3 * 2 pi * (2.5e19)^(1/4) = 0.3 * 2 pi * 70710.7 = 133287 pieces, refused
// at its line.
TEST(Dxf, FuzzFoundHugeBulgeIsRefusedAtItsEntity) {
    const std::string text = "  0\nSECTION\n  2\nENTITIES\n  0\nLWPOLYLINE\n  8\n0\n 90\n2\n 10\n0\n 20\n0\n 42\n1e15\n"
                             " 10\n10\n 20\n0\n  0\nENDSEC\n  0\nEOF\n";
    EXPECT_EQ(parse_error_of(text),
              "in.dxf:5:1: error: invalid LWPOLYLINE: arc of radius 2.5e+15 mm over 1 turn(s) needs at least 133287 "
              "cubic pieces within 0.0001 mm, expected at most 16384 (split it into shorter arcs)");
}

namespace {

// An ENTITIES section around `body` (group code / value lines).
std::string entities_dxf(const std::string& body) {
    return "  0\nSECTION\n  2\nENTITIES\n" + body + "  0\nENDSEC\n  0\nEOF\n";
}
std::string line_entity(double x1, double y1, double x2, double y2) {
    return fmt::format("  0\nLINE\n  8\n0\n 10\n{}\n 20\n{}\n 11\n{}\n 21\n{}\n", x1, y1, x2, y2);
}
std::string arc_entity(double cx, double cy, double r, double a1, double a2, const std::string& extra = "") {
    return fmt::format("  0\nARC\n  8\n0\n 10\n{}\n 20\n{}\n 40\n{}\n{} 50\n{}\n 51\n{}\n", cx, cy, r, extra, a1, a2);
}
// Largest |distance to (cx, cy) - r| and largest x over 2001 samples of s
// where x > x_from (the arc part of a contour).
std::pair<double, double> arc_part(const BSpline& s, double cx, double cy, double r, double x_from) {
    double off = 0.0, xmax = -1e300;
    for (int i = 0; i <= 2000; ++i) {
        const Vec3 q = s.eval(s.t_min() + (s.t_max() - s.t_min()) * i / 2000.0);
        xmax = std::max(xmax, q.x());
        if (q.x() > x_from) off = std::max(off, std::abs(std::hypot(q.x() - cx, q.y() - cy) - r));
    }
    return {off, xmax};
}

}  // namespace

// A slot outline as CAD writes it: LINE, ARC, LINE end to end. The arc
// (centre (10,5), radius 5, -90 to 90 degrees counter-clockwise) runs from
// (10,0) through (15,5) to (10,10). One exact pass: the lines stay straight.
TEST(Dxf, LinesAndArcEndToEndAreOneExactPass) {
    const Program p = read_dxf_text(
        entities_dxf(line_entity(0, 0, 10, 0) + arc_entity(10, 5, 5, -90, 90) + line_entity(10, 10, 0, 10)), "in.dxf");
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    EXPECT_EQ(s.dimension(), 2);
    EXPECT_LE((s.front() - Vec3(0, 0, 0)).norm(), 1e-12);
    EXPECT_LE((s.back() - Vec3(0, 10, 0)).norm(), 1e-12);
    const auto [off, xmax] = arc_part(s, 10, 5, 5, 10 + 1e-9);
    EXPECT_LE(off, tol::arc_to_cubic);
    EXPECT_NEAR(xmax, 15.0, tol::arc_to_cubic);
    for (int i = 0; i <= 2000; ++i) {  // the lines: y = 0 or 10 exactly (degree-raised lines)
        const Vec3 q = s.eval(s.t_min() + (s.t_max() - s.t_min()) * i / 2000.0);
        if (q.x() < 10.0 - 1e-9) {
            EXPECT_NEAR(q.y(), q.y() < 5 ? 0.0 : 10.0, 1e-12) << q.transpose();
        }
    }
}

// The same outline drawn the other way: the arc (always counter-clockwise
// in the file) meets the chain with its end, so it is traversed backwards.
TEST(Dxf, AnArcMeetingTheChainWithItsEndIsReversed) {
    const Program p = read_dxf_text(
        entities_dxf(line_entity(0, 10, 10, 10) + arc_entity(10, 5, 5, -90, 90) + line_entity(10, 0, 0, 0)), "in.dxf");
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    EXPECT_LE((s.front() - Vec3(0, 10, 0)).norm(), 1e-12);
    EXPECT_LE((s.back() - Vec3(0, 0, 0)).norm(), 1e-12);
    EXPECT_NEAR(arc_part(s, 10, 5, 5, 10 + 1e-9).second, 15.0, tol::arc_to_cubic);
}

// CIRCLE centre (2,3) radius 4: its own closed pass, from angle 0 (6,3),
// counter-clockwise (positive signed area, pi r^2 = 50.27).
TEST(Dxf, CircleIsAClosedCounterClockwisePassFromAngleZero) {
    const Program p = read_dxf_text(
        entities_dxf("  0\nCIRCLE\n  8\n0\n 10\n2\n 20\n3\n 40\n4\n" + line_entity(20, 0, 30, 0)), "in.dxf");
    ASSERT_EQ(p.passes.size(), 2u);
    const BSpline& s = p.passes[0].path;
    EXPECT_LE((s.front() - Vec3(6, 3, 0)).norm(), 1e-12);
    EXPECT_LE((s.back() - s.front()).norm(), 1e-12);
    EXPECT_LE(arc_part(s, 2, 3, 4, -1e300).first, tol::arc_to_cubic);
    double area = 0.0;
    Vec3 prev = s.front();
    for (int i = 1; i <= 4000; ++i) {
        const Vec3 q = s.eval(s.t_min() + (s.t_max() - s.t_min()) * i / 4000.0);
        area += 0.5 * (prev.x() * q.y() - q.x() * prev.y());
        prev = q;
    }
    EXPECT_NEAR(area, std::numbers::pi * 16.0, 1e-3);
}

// Extrusion (0,0,-1) mirrors the object coordinates (arbitrary axis
// algorithm: OCS x = (-1,0,0), y = (0,1,0)): the arc centre (5,0), radius 5,
// 0 to 180 degrees runs in WCS from (-10,0) through (-5,5) to (0,0).
TEST(Dxf, ArcWithMirroredExtrusionIsMappedFromItsObjectCoordinates) {
    const Program p =
        read_dxf_text(entities_dxf(arc_entity(5, 0, 5, 0, 180, "210\n0\n220\n0\n230\n-1\n")), "in.dxf");
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline& s = p.passes[0].path;
    EXPECT_LE((s.front() - Vec3(-10, 0, 0)).norm(), 1e-12);
    EXPECT_LE((s.back() - Vec3(0, 0, 0)).norm(), 1e-12);
    EXPECT_LE((s.eval(0.5 * (s.t_min() + s.t_max())) - Vec3(-5, 5, 0)).norm(), 1e-3);
    EXPECT_LE(arc_part(s, -5, 0, 5, -1e300).first, tol::arc_to_cubic);
}

// The ARC's "0" group is line 17: 4 lines of section header, 12 of LINE.
TEST(Dxf, ArcWithoutAPositiveRadiusIsAnErrorAtItsLine) {
    EXPECT_EQ(parse_error_of(entities_dxf(line_entity(0, 0, 1, 0) + arc_entity(1, 1, 0, 0, 90))),
              "in.dxf:17:1: error: ARC with radius 0, expected a radius > 0 (group 40)");
}

TEST(Dxf, ArcCentreBeyondMaxCoordinateIsAnErrorAtItsLine) {
    EXPECT_EQ(parse_error_of(entities_dxf(arc_entity(2e6, 0, 1, 0, 90))),
              "in.dxf:5:1: error: ARC centre at a coordinate of 2e+06 mm, expected at most 1e+06 mm in magnitude");
}
