// Property: degenerate but valid input -- repeated points, zero-length spans,
// collinear polygons, closed paths (start = end), a single span, a tolerance
// larger than the part -- is smoothed inside the band by both methods and
// planned within the limits; a tolerance <= 0, infinite or NaN is a clear
// error. Each through the library (seeded random instances) and through the
// command line (one file per kind, both methods).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "properties/band_check.hpp"
#include "properties/property_cases.hpp"
#include "support/random_spline.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/planner.hpp"

namespace {

using namespace tpsmooth;
namespace fs = std::filesystem;
using tpsmooth::test::CaseCounter;
using tpsmooth::test::expect_in_band;

std::uniform_real_distribution<double> unit(-1.0, 1.0);

// Random points, each repeated 1..3 times in a row.
BSpline repeated_points(std::mt19937& rng) {
    std::vector<Vec3> pts;
    const int n = std::uniform_int_distribution<int>(2, 15)(rng);
    for (int i = 0; i < n; ++i) {
        const Vec3 p(i + 0.3 * unit(rng), 2.0 * unit(rng), 0.0);
        for (int r = std::uniform_int_distribution<int>(1, 3)(rng); r > 0; --r) pts.push_back(p);
    }
    return interpolate_cubic(pts);
}

// Runs of equal control points (as many as degree + 1: the curve stands
// still on a whole span) and repeated interior knots (empty spans).
BSpline zero_length_spans(std::mt19937& rng) {
    BSpline s = tpsmooth::test::random_spline(rng, std::uniform_int_distribution<int>(1, 5)(rng), 2);
    std::vector<Vec3> pts = s.control_points();
    const std::size_t run = static_cast<std::size_t>(s.degree()) + 1;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, pts.size() - 1)(rng);
    for (std::size_t i = at; i < std::min(pts.size(), at + run); ++i) pts[i] = pts[at];
    return s.with_control_points(pts);
}

// Points on one line, with a back-and-forth one time in three.
BSpline collinear(std::mt19937& rng) {
    const Vec3 origin(5 * unit(rng), 5 * unit(rng), 0), dir = Vec3(unit(rng), unit(rng), 0).normalized();
    std::vector<Vec3> pts;
    double u = 0;
    const bool back = rng() % 3 == 0;
    const int n = std::uniform_int_distribution<int>(2, 12)(rng);
    for (int i = 0; i < n; ++i) {
        u += (back && i == n / 2 ? -0.5 : 1.0) * (0.1 + std::abs(unit(rng)));
        pts.push_back(origin + u * dir);
    }
    return rng() % 2 ? interpolate_cubic(pts) : polyline(pts);
}

// A closed star-shaped contour whose last point is its first.
BSpline closed(std::mt19937& rng) {
    std::vector<Vec3> pts;
    const int n = std::uniform_int_distribution<int>(4, 24)(rng);
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n, r = 10.0 + unit(rng);
        pts.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    }
    pts.push_back(pts.front());
    return interpolate_cubic(pts);
}

// One Bezier span of degree 1..7.
BSpline single_span(std::mt19937& rng) {
    const int degree = std::uniform_int_distribution<int>(1, 7)(rng);
    std::vector<Vec3> pts(static_cast<std::size_t>(degree) + 1);
    for (Vec3& p : pts) p = Vec3(5 * unit(rng), 5 * unit(rng), 0.0);
    return BSpline(degree, clamped_knots(degree, 0.0, 1.0, {}), pts, 2);
}

// A part about 1 mm across: the tolerance will be 10..1000 mm.
BSpline tiny_part(std::mt19937& rng) {
    BSpline s = tpsmooth::test::random_spline(rng, std::uniform_int_distribution<int>(2, 4)(rng), 2);
    std::vector<Vec3> pts = s.control_points();
    for (Vec3& p : pts) p *= 0.05;
    return s.with_control_points(pts);
}

struct Kind {
    const char* name;
    BSpline (*make)(std::mt19937&);
};
const Kind kinds[] = {{"repeated points", repeated_points}, {"zero-length spans", zero_length_spans},
                      {"collinear", collinear},            {"closed", closed},
                      {"single span", single_span},        {"tolerance larger than the part", tiny_part}};

const double bad_tolerances[] = {0.0, -0.1, -std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
                                 -0.0};

}  // namespace

TEST(PropertyDegenerate, LibrarySmoothsAndPlansEveryKindInsideItsLimits) {
    CaseCounter cases("degenerate input through the library");
    std::mt19937 rng(808);
    const int per_kind = tpsmooth::test::cases_for(tpsmooth::test::planned::degenerate_library) / 6 / 2;
    for (const Kind& kind : kinds) {
        for (int k = 0; k < per_kind; ++k) {
            const BSpline s = kind.make(rng);
            const bool huge = kind.make == tiny_part;
            const double R = huge ? std::pow(10.0, 1.0 + 2.0 * (unit(rng) + 1.0) / 2.0) : 0.01 + 0.2 * std::abs(unit(rng));
            for (const smooth::Method m : {smooth::Method::paper, smooth::Method::optimal}) {
                SCOPED_TRACE(::testing::Message() << kind.name << " case " << k << " " << smooth::method_name(m));
                std::optional<smooth::SmoothResult> r;
                expect_in_band(s, m, R, &r);
                if (::testing::Test::HasFatalFailure()) return;
                for (const Vec3& p : r->path.control_points()) ASSERT_TRUE(p.allFinite());
                if (m == smooth::Method::optimal) {
                    ASSERT_EQ(r->path.front(), s.front());  // fixed ends by default: a closed path stays closed
                    ASSERT_EQ(r->path.back(), s.back());
                }
                ++cases;
            }
            // The planner on the same input: finite, at or above its lower bound.
            const feed::PlanResult p = feed::plan(s, {});
            ASSERT_TRUE(std::isfinite(p.time));
            ASSERT_GE(p.time, feed::acceleration_only_time(p.vlim, {}) * (1.0 - 1e-12));
        }
    }
    EXPECT_EQ(cases.count(), per_kind * 6 * 2);
}

TEST(PropertyDegenerate, LibraryRejectsEveryToleranceThatIsNotPositiveAndFinite) {
    std::mt19937 rng(9);
    const BSpline s = tpsmooth::test::random_spline(rng, 3, 2);
    for (const double R : bad_tolerances)
        for (const smooth::Method m : {smooth::Method::paper, smooth::Method::optimal}) {
            smooth::SmoothOptions o;
            o.tolerance = R;
            try {
                smooth::smooth_path(s, m, o);
                ADD_FAILURE() << "tolerance " << R << " accepted";
            } catch (const Error& e) {
                EXPECT_NE(std::string(e.what()).find("tolerance"), std::string::npos) << e.what();
                EXPECT_NE(std::string(e.what()).find("expected a positive finite number"), std::string::npos)
                    << e.what();
            }
        }
}

namespace {

std::string q(const fs::path& p) { return fmt::format("'{}'", p.string()); }

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

}  // namespace

TEST(PropertyDegenerate, CommandLineSmoothsEveryKindInsideTheBand) {
    const fs::path dir = tpsmooth::test::scratch_dir("property-degenerate-cli");
    // One file per kind, in the formats users bring them in.
    const std::vector<std::pair<std::string, std::string>> files{
        {"repeated.csv", "x,y\n0,0\n0,0\n1,0.5\n1,0.5\n1,0.5\n2,0\n3,0.4\n3,0.4\n"},
        {"repeated.ngc", "G21 G90\nG0 X0 Y0\nG1 X0 Y0 F600\nX1 Y0.5\nX1 Y0.5\nX2 Y0\nX3 Y0.4\nM2\n"},
        {"zero-span.json",
         R"({"format":"tpsmooth-spline","version":1,"units":"mm","degree":3,"knots":[0,0,0,0,1,1,2,2,2,2],)"
         R"("control_points":[[0,0],[1,1],[1,1],[1,1],[1,1],[3,0]]})"},
        {"collinear.csv", "x,y\n0,0\n1,1\n2,2\n3.5,3.5\n4,4\n"},
        {"collinear.ngc", "G21 G90\nG0 X0 Y0\nG1 X1 Y0 F600\nX2 Y0\nX3.5 Y0\nX5 Y0\nM2\n"},
        {"closed.csv", "x,y\n10,0\n0,10\n-10,0\n0,-10\n10,0\n"},
        {"closed.ngc", "G21 G90\nG0 X10 Y0\nG3 X10 Y0 I-10 J0 F600\nM2\n"},
        {"single-span.json",
         R"({"format":"tpsmooth-spline","version":1,"units":"mm","degree":3,"knots":[0,0,0,0,1,1,1,1],)"
         R"("control_points":[[0,0],[1,2],[2,-2],[3,0]]})"},
        {"single-line.ngc", "G21 G90\nG0 X0 Y0\nG1 X10 Y0 F600\nM2\n"},
        {"tiny.csv", "x,y\n0,0\n0.1,0.05\n0.2,0\n0.3,0.05\n"},
    };
    for (const auto& [name, text] : files) {
        write_text(dir / name, text);
        for (const char* method : {"paper", "optimal"}) {
            const double R = name == "tiny.csv" ? 100.0 : 0.05;
            const fs::path out = dir / fmt::format("out-{}-{}.json", method, name);
            const auto r = tpsmooth::test::run_cli(
                fmt::format("smooth {} -o {} -R {} --method {} --json", q(dir / name), q(out), R, method));
            SCOPED_TRACE(name + " " + method);
            ASSERT_EQ(r.status, 0) << r.err;
            ASSERT_TRUE(fs::exists(out));
            const auto j = nlohmann::json::parse(r.out);
            EXPECT_LE(j["deviation_certified"].get<double>(), R);
            EXPECT_LE(j["deviation_sampled"].get<double>(), j["deviation_certified"].get<double>() * (1 + 1e-9) + 1e-12);
            EXPECT_LE(j["after"]["time"].get<double>(), 1e6);
        }
    }
}

TEST(PropertyDegenerate, CommandLineRejectsBadTolerancesWithOneLine) {
    const fs::path dir = tpsmooth::test::scratch_dir("property-degenerate-tol");
    const std::string in = TPSMOOTH_TEST_DATA "/good/quarter.json";
    for (const char* R : {"0", "-0.1", "-0", "nan", "NaN", "inf", "-inf", "1e400", "0x0"}) {
        const auto r = tpsmooth::test::run_cli(fmt::format("smooth '{}' -o {} -R {}", in, q(dir / "out.json"), R));
        SCOPED_TRACE(R);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find("--tolerance"), std::string::npos) << r.err;
        EXPECT_TRUE(fs::is_empty(dir));
    }
}

TEST(PropertyDegenerate, CommandLinePaperMethodRejectsVaryingZWithOneLineAndNoOutput) {
    const fs::path dir = tpsmooth::test::scratch_dir("property-degenerate-3d");
    const fs::path in = dir / "helix.json";
    write_text(in, R"({"format":"tpsmooth-spline","version":1,"units":"mm","degree":3,"knots":[0,0,0,0,1,1,1,1],)"
                   R"("control_points":[[0,0,0],[1,1,0.5],[2,-1,1],[3,0,1.5]]})");
    const fs::path out_dir = dir / "out";
    fs::create_directories(out_dir);
    const auto r = tpsmooth::test::run_cli(
        fmt::format("smooth {} -o {} -R 0.1 --method paper", q(in), q(out_dir / "out.json")));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(in.string() + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--method optimal"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(out_dir));
    // The optimal method takes it.
    EXPECT_EQ(tpsmooth::test::run_cli(fmt::format("smooth {} -o {} -R 0.1 --method optimal", q(in),
                                                  q(out_dir / "out.json")))
                  .status,
              0);
}
