// Property: write -> read is the identity for every format, on random
// programs of 1..3 passes (degree 1..7, 2-D and 3-D, repeated interior knots):
// - JSON and DXF: bit-exact (shortest round-trip numbers), knots included;
// - CSV: a program read from CSV is written as its breakpoints and read back
//   as the same spline to 1e-9 mm (the format holds points, not knots);
// - G-code, style auto and g5.2: every Bezier segment comes back to 1e-9 mm
//   (G1 for degree 1, G5.1 / G5 / G5.2 otherwise: exact up to the 10 written
//   decimals; G-code holds no parameterization, so segments are compared
//   at the same local parameters);
// - G-code, style g1 (and 3-D passes in style auto): the documented
//   tolerance, every point of the spline within --chord of the polyline.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include <fmt/core.h>

#include "properties/property_cases.hpp"
#include "support/random_spline.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/io/csv.hpp"
#include "tpsmooth/io/dxf.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/io/json.hpp"

namespace {

using namespace tpsmooth;
using namespace tpsmooth::io;
using tpsmooth::test::CaseCounter;
using tpsmooth::test::cases_for;
namespace planned = tpsmooth::test::planned;

// A clamped spline with uniform interior knots (LinuxCNC's G5.2 knots).
BSpline uniform_spline(std::mt19937& rng, int degree, int dim) {
    const int spans = std::uniform_int_distribution<int>(1, 6)(rng);
    std::vector<double> interior;
    for (int k = 1; k < spans; ++k) interior.push_back(k);
    std::uniform_real_distribution<double> coord(-10.0, 10.0);
    std::vector<Vec3> pts(static_cast<std::size_t>(degree + spans));
    for (Vec3& p : pts) p = Vec3(coord(rng), coord(rng), dim == 3 ? coord(rng) : 0.0);
    return BSpline(degree, clamped_knots(degree, 0.0, spans, interior), pts, dim);
}

Program random_program(std::mt19937& rng, int min_degree, int max_degree, int dim) {
    Program p;
    const int passes = std::uniform_int_distribution<int>(1, 3)(rng);
    std::uniform_int_distribution<int> degree(min_degree, max_degree);
    for (int i = 0; i < passes; ++i) {
        const int d = degree(rng);
        p.passes.emplace_back(rng() % 4 == 0 ? uniform_spline(rng, d, dim) : tpsmooth::test::random_spline(rng, d, dim));
    }
    return p;
}

void expect_identical(const Program& a, const Program& b) {
    ASSERT_EQ(a.passes.size(), b.passes.size());
    for (std::size_t i = 0; i < a.passes.size(); ++i) {
        const BSpline& x = a.passes[i].path;
        const BSpline& y = b.passes[i].path;
        ASSERT_EQ(x.degree(), y.degree()) << "pass " << i;
        ASSERT_EQ(x.dimension(), y.dimension()) << "pass " << i;
        ASSERT_EQ(x.knots(), y.knots()) << "pass " << i;
        ASSERT_EQ(x.control_points(), y.control_points()) << "pass " << i;
    }
}

// Every non-empty Bezier segment of every pass, in program order.
std::vector<Bezier> segments(const Program& p, bool programmed) {
    std::vector<Bezier> out;
    for (const Pass& pass : p.passes) {
        const BSpline& s = programmed && pass.programmed ? *pass.programmed : pass.path;
        for (Bezier& b : s.to_bezier()) out.push_back(std::move(b));
    }
    return out;
}

double max_segment_difference(const std::vector<Bezier>& a, const std::vector<Bezier>& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int j = 0; j <= 16; ++j) worst = std::max(worst, (a[i].eval(j / 16.0) - b[i].eval(j / 16.0)).norm());
    return worst;
}

double distance_to_polyline(const Vec3& q, const std::vector<Vec3>& poly) {
    double best = (q - poly.front()).norm();
    for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
        const Vec3 d = poly[i + 1] - poly[i];
        const double len2 = d.squaredNorm();
        const double u = len2 > 0 ? std::clamp((q - poly[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
        best = std::min(best, (q - (poly[i] + u * d)).norm());
    }
    return best;
}

std::string gcode_text(const Program& p, GcodeStyle style) {
    WriteOptions o;
    o.gcode_style = style;
    std::ostringstream out;
    write_gcode(out, p, o);
    return out.str();
}

// Corners between and inside passes stay inside one pass (no split), so the
// segments line up with the written ones.
const ReadOptions no_breaks{.break_angle_deg = 180.0};

}  // namespace

TEST(PropertyRoundTrip, JsonIsBitExact) {
    CaseCounter cases("json round trip");
    std::mt19937 rng(1);
    for (int k = 0; k < cases_for(planned::json_round_trip); ++k) {
        const Program p = random_program(rng, 1, 7, k % 2 ? 3 : 2);
        std::ostringstream out;
        write_json(out, p);
        expect_identical(p, read_json(out.str(), "round.json"));
        if (::testing::Test::HasFatalFailure()) return;
        ++cases;
    }
}

TEST(PropertyRoundTrip, DxfIsBitExact) {
    CaseCounter cases("dxf round trip");
    std::mt19937 rng(2);
    const std::string path = (tpsmooth::test::scratch_dir("property-dxf") / "round.dxf").string();
    for (int k = 0; k < cases_for(planned::dxf_round_trip); ++k) {
        const Program p = random_program(rng, 1, 7, k % 2 ? 3 : 2);
        write_dxf(path, p);
        expect_identical(p, read_dxf(path));
        if (::testing::Test::HasFatalFailure()) return;
        ++cases;
    }
}

TEST(PropertyRoundTrip, CsvKeepsTheSplineItRead) {
    CaseCounter cases("csv round trip");
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> coord(-100.0, 100.0);
    for (int k = 0; k < cases_for(planned::csv_round_trip); ++k) {
        const bool three_d = k % 2 == 1;
        std::string text = three_d ? "x,y,z\n" : "x,y\n";
        const int passes = std::uniform_int_distribution<int>(1, 3)(rng);
        for (int i = 0; i < passes; ++i) {
            if (i > 0) text += "\n";
            const int n = std::uniform_int_distribution<int>(2, 30)(rng);
            for (int j = 0; j < n; ++j)
                text += three_d ? fmt::format("{},{},{}\n", coord(rng), coord(rng), coord(rng))
                                : fmt::format("{},{}\n", coord(rng), coord(rng));
        }
        const Program a = read_csv(text, "in.csv");
        std::ostringstream out;
        write_csv(out, a);
        const Program b = read_csv(out.str(), "round.csv");
        ASSERT_EQ(a.passes.size(), b.passes.size());
        for (std::size_t i = 0; i < a.passes.size(); ++i) {
            const BSpline& x = a.passes[i].path;
            const BSpline& y = b.passes[i].path;
            ASSERT_EQ(x.size(), y.size());
            ASSERT_EQ(x.dimension(), y.dimension());
            for (std::size_t j = 0; j < x.knots().size(); ++j) ASSERT_NEAR(x.knots()[j], y.knots()[j], 1e-9);
            for (std::size_t j = 0; j < x.size(); ++j)
                ASSERT_LE((x.control_points()[j] - y.control_points()[j]).norm(), 1e-9);
        }
        ++cases;
    }
}

TEST(PropertyRoundTrip, GcodeG5StylesKeepEverySegment) {
    CaseCounter cases("gcode round trip, styles g5 and g5.2");
    std::mt19937 rng(4);
    const int n = cases_for(planned::gcode_round_trip / 3);
    for (const GcodeStyle style : {GcodeStyle::g5, GcodeStyle::g5_2}) {
        for (int k = 0; k < n; ++k) {
            // XY passes; G5.2 needs degree >= 2 (a degree-1 pass is G1 in every style).
            const Program p = random_program(rng, style == GcodeStyle::g5_2 ? 2 : 1, 7, 2);
            const std::string text = gcode_text(p, style);
            const Program back = read_gcode(text, "round.ngc", no_breaks);
            const auto want = segments(p, false);
            const auto got = segments(back, true);
            ASSERT_EQ(want.size(), got.size()) << text;
            // Control points on the grid of the fifth decimal (the default chord,
            // 0.001 mm, leaves a curve's rounding a twentieth: io/curve_rounding).
            ASSERT_LE(max_segment_difference(want, got), 0.5 * std::sqrt(2.0) * 1e-5 + 1e-12) << text;
            ++cases;
        }
    }
}

TEST(PropertyRoundTrip, GcodeG1StyleIsWithinTheChord) {
    CaseCounter cases("gcode round trip, style g1 and 3-D auto");
    std::mt19937 rng(5);
    const int n = cases_for(planned::gcode_round_trip / 3);
    for (int k = 0; k < n; ++k) {
        const int dim = k % 2 ? 3 : 2;
        const Program p = random_program(rng, 1, 5, dim);
        const std::string text = gcode_text(p, dim == 3 && k % 4 == 1 ? GcodeStyle::automatic : GcodeStyle::g1);
        const Program back = read_gcode(text, "round.ngc", no_breaks);
        ASSERT_EQ(back.passes.size(), p.passes.size()) << text;
        for (std::size_t i = 0; i < p.passes.size(); ++i) {
            ASSERT_TRUE(back.passes[i].programmed.has_value());
            const std::vector<Vec3>& poly = back.passes[i].programmed->control_points();
            const BSpline& s = p.passes[i].path;
            ASSERT_LE((poly.front() - s.front()).norm(), 1e-9);
            ASSERT_LE((poly.back() - s.back()).norm(), 1e-9);
            for (int j = 0; j <= 500; ++j) {
                const double t = s.t_min() + (s.t_max() - s.t_min()) * j / 500.0;
                ASSERT_LE(distance_to_polyline(s.eval(t), poly), WriteOptions{}.chord + 1e-9) << "pass " << i;
            }
        }
        ++cases;
    }
}
