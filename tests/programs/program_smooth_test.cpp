// Smoothing whole G-code programs (smooth/program.hpp): the band is around
// the path as programmed, passes and verbatim lines survive a round trip,
// and the result does not depend on the number of threads.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "support/programs.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/program.hpp"

using namespace tpsmooth;
namespace fs = std::filesystem;

namespace {

using test::bundled_programs;
using test::programmed_points;


constexpr double R = 0.05;  // mm: the examples' noise is +-0.02 mm, fillets 1 mm

// G1 drawn within R/10, as `smooth` draws it by default (its G64 P
// blending around rewritten passes has tests of its own).
const io::WriteOptions default_writing{.gcode_style = io::GcodeStyle::automatic, .chord = R / 10, .blend = 0.0};

std::string written(const io::Program& p, const io::WriteOptions& o = default_writing) {
    std::ostringstream out;
    io::write_gcode(out, p, o);
    return out.str();
}

std::vector<std::string> verbatim_lines(const io::Program& p) {
    std::vector<std::string> out;
    for (const auto& item : p.items) {
        if (const auto* v = std::get_if<io::VerbatimLine>(&item)) {
            out.push_back(v->text);
        } else if (const auto& lead_in = p.passes[std::get<io::PassRef>(item).index].lead_in; lead_in && !lead_in->empty()) {
            out.push_back(*lead_in);  // a pass's first line's other words go out before it
        }
    }
    return out;
}


double distance_to_polyline(const std::vector<Vec3>& poly, const Vec3& q) {
    double best = 1e300;
    for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
        const Vec3 d = poly[i + 1] - poly[i];
        const double l2 = d.squaredNorm();
        const double t = l2 > 0 ? std::clamp((q - poly[i]).dot(d) / l2, 0.0, 1.0) : 0.0;
        best = std::min(best, (poly[i] + t * d - q).norm());
    }
    return best;
}

// Largest distance of points sampled on `s` (32 per span) from the polyline.
double max_distance(const BSpline& s, const std::vector<Vec3>& poly) {
    double worst = 0;
    const auto& k = s.knots();
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
        if (!(k[i + 1] > k[i])) continue;
        for (int j = 0; j <= 32; ++j) worst = std::max(worst, distance_to_polyline(poly, s.eval(k[i] + (k[i + 1] - k[i]) * j / 32)));
    }
    return worst;
}

smooth::ProgramOptions options(double R, int jobs = 2) {
    smooth::ProgramOptions o;
    o.smooth.tolerance = R;
    o.jobs = jobs;
    o.chord = default_writing.chord;
    o.blend = default_writing.blend;
    o.chord_everywhere = true;  // the default style writes G1
    return o;
}

// Numbers are written with 10 decimals and read back: 1e-9 mm covers rounding.
constexpr double written_rounding = 1e-9;

}  // namespace

// Given every bundled program, when smoothed at R, written and read back,
// then the passes, their lines and the verbatim lines are the same, every
// pass is proven within R of the programmed path, and sampled points of the
// read-back passes lie within R of the programmed polyline (a second method).
TEST(ProgramSmooth, BundledProgramsRoundTripInsideTheBand) {
    const auto files = bundled_programs();
    ASSERT_GE(files.size(), 6u);
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        const io::Program original = io::read_gcode(tpsmooth::test::slurp(file), file);
        io::Program smoothed = original;
        const auto outcomes = smooth::smooth_program(smoothed, options(R));
        ASSERT_EQ(outcomes.size(), original.passes.size());
        const io::Program back = io::read_gcode(written(smoothed), file + " (smoothed)");
        ASSERT_EQ(back.passes.size(), original.passes.size());
        EXPECT_EQ(verbatim_lines(back), verbatim_lines(original));
        for (std::size_t i = 0; i < original.passes.size(); ++i) {
            SCOPED_TRACE("pass " + std::to_string(i + 1));
            const smooth::PassOutcome& o = outcomes[i];
            if (!o.unchanged) {
                EXPECT_LE(o.deviation_programmed, R);
            }
            EXPECT_LE(o.tolerance_used, R);
            const auto poly = programmed_points(original.passes[i]);
            // Joints stay where they were: ends are fixed.
            EXPECT_LE((back.passes[i].path.eval(back.passes[i].path.t_min()) - poly.front()).norm(), 1e-6);
            EXPECT_LE((back.passes[i].path.eval(back.passes[i].path.t_max()) - poly.back()).norm(), 1e-6);
            // 3-D passes come back as G1 polylines: those are what the machine runs.
            const BSpline& run = back.passes[i].programmed ? *back.passes[i].programmed : back.passes[i].path;
            const double bound = o.unchanged ? o.deviation_programmed : R;
            EXPECT_LE(max_distance(run, poly), bound + written_rounding + 1e-6);
        }
    }
}

// Given a program smoothed on 1 and on 2 threads, then the written files are
// byte for byte the same (41 passes of the raster, so threads interleave).
TEST(ProgramSmooth, SameOutputForAnyNumberOfJobs) {
    for (const std::string& file : bundled_programs()) {
        SCOPED_TRACE(file);
        const io::Program original = io::read_gcode(tpsmooth::test::slurp(file), file);
        io::Program one = original;
        io::Program two = original;
        io::Program three = original;
        smooth::smooth_program(one, options(R, 1));
        smooth::smooth_program(two, options(R, 2));
        smooth::smooth_program(three, options(R, 3));
        const std::string a = written(one);
        EXPECT_EQ(written(two), a);
        EXPECT_EQ(written(three), a);
        // Straight walls and arcs alone: nothing to smooth.
        if (file.find("01_contour") == std::string::npos && file.find("07_pocket") == std::string::npos) {
            EXPECT_NE(a, written(original)) << "smoothing changed nothing: the comparison would be empty";
        }
    }
}

// Given the CLI with --jobs 1 and --jobs 2, then the output files are identical.
TEST(ProgramSmooth, CliJobsOneAndTwoWriteTheSameFile) {
    const fs::path dir = tpsmooth::test::scratch_dir("program-jobs");
    const std::string in = TPSMOOTH_SOURCE_DIR "/examples/programs/06_ballend_raster_3d.ngc";
    const auto r1 = tpsmooth::test::run_cli("smooth '" + in + "' -o '" + (dir / "j1.ngc").string() + "' -R 0.05 --jobs 1");
    const auto r2 = tpsmooth::test::run_cli("smooth '" + in + "' -o '" + (dir / "j2.ngc").string() + "' -R 0.05 --jobs 2");
    ASSERT_EQ(r1.status, 0) << r1.err;
    ASSERT_EQ(r2.status, 0) << r2.err;
    EXPECT_EQ(r1.err, "") << "stderr is not a terminal: no progress bar";
    EXPECT_EQ(tpsmooth::test::slurp(dir / "j1.ngc"), tpsmooth::test::slurp(dir / "j2.ngc"));
    EXPECT_NE(r1.out.find("deviation from the programmed path"), std::string::npos) << r1.out;
    EXPECT_NE(r1.out.find("by the optimal method"), std::string::npos) << "optimal is the default for G-code";
}

// Given feed runs separated by a rapid and by a tool change, then they are
// separate passes, and smoothing keeps the rapid, the tool change and the
// comments in place between them.
TEST(ProgramSmooth, PassesSplitAtRapidsAndToolChanges) {
    std::string text = "G21 G90 G17\nT1 M6\nG0 X0 Y0 Z1\nG1 Z0 F600\n";
    auto run = [&](double y0) {
        for (int k = 0; k <= 20; ++k) text += fmt::format("G1 X{} Y{:.4f}\n", k, y0 + 0.01 * ((k * 7) % 3));
    };
    run(0);
    text += "G0 Z5\nG0 X0 Y10\nG1 Z0\n";
    run(10);
    text += "(change)\nT2 M6\nG1 X0 Y20\n";
    run(20);
    text += "G0 Z5\nM2\n";
    io::Program p = io::read_gcode(text, "split.ngc");
    // Three runs and the move to the third one (split from run 2 by the tool
    // change, from run 3 by its 153 deg corner); the pure-Z plunge stays verbatim.
    ASSERT_EQ(p.passes.size(), 4u);
    // Line 5 (and 29) is the zero-length G1 to the run's own start: each pass
    // begins with the line after it.
    EXPECT_EQ(p.passes[0].source_line, 6u);
    EXPECT_EQ(p.passes[1].source_line, 30u);
    const auto before = verbatim_lines(p);
    smooth::smooth_program(p, options(0.02));
    const io::Program back = io::read_gcode(written(p), "split-smoothed.ngc");
    EXPECT_EQ(back.passes.size(), 4u);
    EXPECT_EQ(verbatim_lines(back), before);
    const auto tool = std::find(before.begin(), before.end(), "T2 M6");
    EXPECT_NE(tool, before.end());
}

// Given a G20 (inch) and a G91 (incremental) program of the same noisy path,
// then both smooth to the same millimetre geometry within R, and the written
// files keep G20 / G91 around the passes.
TEST(ProgramSmooth, InchAndIncrementalPrograms) {
    std::string mm = "G21 G90\nG0 X0 Y0\nG1 X0 Y0 F500\n";
    std::string inch = "G20 G90\nG0 X0 Y0\nG1 X0 Y0 F20\n";
    std::string inc = "G21 G90\nG0 X0 Y0\nG91\nG1 X0 Y0 F500\n";
    double px = 0, py = 0;
    for (int k = 1; k <= 40; ++k) {
        const double x = 1.27 * k;                         // 0.05 inch steps
        const double y = 0.0254 * ((k * 5) % 3);           // 0 .. 0.002 inch noise
        mm += fmt::format("X{:.4f} Y{:.4f}\n", x, y);
        inch += fmt::format("X{:.4f} Y{:.4f}\n", x / 25.4, y / 25.4);
        inc += fmt::format("X{:.4f} Y{:.4f}\n", x - px, y - py);
        px = x;
        py = y;
    }
    mm += "M2\n";
    inch += "M2\n";
    inc += "G90\nM2\n";
    io::Program a = io::read_gcode(mm, "mm.ngc");
    io::Program b = io::read_gcode(inch, "inch.ngc");
    io::Program c = io::read_gcode(inc, "inc.ngc");
    ASSERT_EQ(a.passes.size(), 1u);
    ASSERT_EQ(b.passes.size(), 1u);
    ASSERT_EQ(c.passes.size(), 1u);
    const auto poly = programmed_points(a.passes[0]);
    for (io::Program* p : {&a, &b, &c}) {
        const auto o = smooth::smooth_program(*p, options(0.03));
        EXPECT_FALSE(o[0].unchanged);
        EXPECT_LE(o[0].deviation_programmed, 0.03);
        const io::Program back = io::read_gcode(written(*p), "back.ngc");
        ASSERT_EQ(back.passes.size(), 1u);
        // 4-decimal inch input differs from the mm one by up to 0.5e-4 inch = 1.27e-3 mm.
        EXPECT_LE(max_distance(back.passes[0].path, poly), 0.03 + 1.3e-3);
    }
    EXPECT_NE(written(b).find("G20"), std::string::npos);
    EXPECT_NE(written(c).find("G91"), std::string::npos);
}

// Given a pass whose interpolating cubic is farther from the programmed
// polyline than R (a sharp, sparse zig-zag under the 30 deg break angle),
// then it keeps its programmed moves and the outcome says why; given the pocket's
// fillets at R = 0.05 mm, the first attempt is not proven against the
// polyline, so the tolerance is reduced by the interpolation's deviation and
// the result is proven within R (re-certified here directly).
TEST(ProgramSmooth, BandIsAroundTheProgrammedPolyline) {
    io::Program sparse = io::read_gcode("G21 G90\nG0 X0 Y0\nG1 X0 Y0 F600\nX10 Y0\nX20 Y2\nX30 Y0\nX40 Y2\nM2\n", "z.ngc");
    ASSERT_EQ(sparse.passes.size(), 1u);
    ASSERT_TRUE(sparse.passes[0].programmed.has_value());
    const BSpline sparse_programmed = *sparse.passes[0].programmed;
    const auto kept = smooth::smooth_program(sparse, options(0.001));
    EXPECT_TRUE(kept[0].unchanged);
    EXPECT_GT(kept[0].interpolation_deviation, 0.001);
    EXPECT_NE(kept[0].note.find("kept as programmed"), std::string::npos) << kept[0].note;
    EXPECT_EQ(sparse.passes[0].path.degree(), 1) << "the programmed polyline, not the interpolating cubic";
    EXPECT_EQ(sparse.passes[0].path.control_points(), sparse_programmed.control_points());

    const std::string file = TPSMOOTH_SOURCE_DIR "/examples/programs/05_pocket_finish_2d.ngc";
    io::Program pocket = io::read_gcode(tpsmooth::test::slurp(file), file);
    const io::Program original = pocket;
    const auto o = smooth::smooth_program(pocket, options(R));
    ASSERT_FALSE(o.empty());
    EXPECT_GT(o[0].interpolation_deviation, 0.0);
    EXPECT_LT(o[0].tolerance_used, R) << "the fillets need the reduced tolerance";
    EXPECT_NE(o[0].note.find("tolerance reduced"), std::string::npos) << o[0].note;
    const double direct = deviation_bound(pocket.passes[0].path, *original.passes[0].programmed).certified;
    EXPECT_LE(direct, R);
}

// Given the paper's method and a non-planar 3-D pass, then smoothing stops
// with PassUnsupported naming the pass; given the CLI, the message names the
// file and the pass's first line.
TEST(ProgramSmooth, PaperMethodOnA3dPassIsAClearError) {
    const std::string file = TPSMOOTH_SOURCE_DIR "/examples/programs/06_ballend_raster_3d.ngc";
    io::Program p = io::read_gcode(tpsmooth::test::slurp(file), file);
    auto o = options(R);
    o.method = smooth::Method::paper;
    try {
        smooth::smooth_program(p, o);
        FAIL() << "expected PassUnsupported";
    } catch (const smooth::PassUnsupported& e) {
        EXPECT_EQ(e.pass(), 0u) << "the lowest failing pass, whatever thread found it";
    }
    const fs::path dir = tpsmooth::test::scratch_dir("program-paper-3d");
    const auto r = tpsmooth::test::run_cli("smooth '" + file + "' -o '" + (dir / "o.ngc").string() +
                                           "' -R 0.05 --method paper");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(file + ":" + std::to_string(p.passes[0].source_line) + ":1: error:"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "o.ngc"));
}

// Given --gcode-style g1 --chord C, then the smoother gets at most R - C, so
// the polyline the machine runs stays within R.
TEST(ProgramSmooth, ChordCountsAgainstTheTolerance) {
    const std::string file = TPSMOOTH_SOURCE_DIR "/examples/programs/04_noisy_contour_2d.ngc";
    io::Program p = io::read_gcode(tpsmooth::test::slurp(file), file);
    auto o = options(R);
    o.chord = 0.01;
    o.chord_everywhere = true;
    const auto out = smooth::smooth_program(p, o);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_DOUBLE_EQ(out[0].allowance, 0.01);
    EXPECT_LE(out[0].tolerance_used, R - 0.01);
    EXPECT_LE(out[0].deviation_programmed, R - 0.01);
    o.chord = R;
    io::Program q = io::read_gcode(tpsmooth::test::slurp(file), file);
    EXPECT_TRUE(smooth::smooth_program(q, o)[0].unchanged) << "a chord of R leaves nothing to smooth with";
}

// Given a planar pass written as G5 (no chord everywhere), then the smoother
// gets R less the curves' rounding: at chord 0.01 mm, 4 decimals in mm, half a
// unit on X and Y (sqrt(2)/2 * 1e-4 mm); none for an output that keeps the spline.
TEST(ProgramSmooth, CurveRoundingCountsAgainstTheToleranceOfGcodeOutput) {
    const std::string file = TPSMOOTH_SOURCE_DIR "/examples/programs/04_noisy_contour_2d.ngc";
    auto o = options(R);
    o.chord = 0.01;
    o.chord_everywhere = false;  // --gcode-style g5
    for (const bool rounded : {true, false}) {
        SCOPED_TRACE(rounded);
        o.curves_rounded = rounded;
        io::Program p = io::read_gcode(tpsmooth::test::slurp(file), file);
        const auto out = smooth::smooth_program(p, o);
        ASSERT_EQ(out.size(), 1u);
        const double rounding = rounded ? 0.5 * std::sqrt(2.0) * 1e-4 : 0.0;
        EXPECT_DOUBLE_EQ(out[0].allowance, rounding);
        EXPECT_LE(out[0].deviation_programmed, R - rounding);
    }
}

// Given a failing index among many, parallel_for rethrows the lowest one's.
TEST(ProgramSmooth, ParallelForRethrowsTheLowestIndex) {
    for (int jobs : {1, 2, 4}) {
        try {
            smooth::parallel_for(100, jobs, [](std::size_t i) {
                if (i == 37 || i == 80) throw Error("index " + std::to_string(i));
            });
            FAIL();
        } catch (const Error& e) {
            EXPECT_STREQ(e.what(), "index 37");
        }
    }
}

// Given a program and the optimal method, when no curvature rounds are asked
// for, then each pass is the energy stage alone (the same bits as
// smooth_path with curvature_rounds = 0, its depth set back to the programmed
// one), and an explicit count reaches the smoother (the same bits as
// smooth_path with that count).
TEST(ProgramSmooth, CurvatureRoundsDefaultToTheEnergyStage) {
    const std::string file = TPSMOOTH_SOURCE_DIR "/examples/programs/04_noisy_contour_2d.ngc";
    const io::Program read = io::read_gcode(tpsmooth::test::slurp(file), file);
    ASSERT_FALSE(read.passes.empty());
    const io::Pass& pass = read.passes[0];
    for (const std::optional<int> rounds : {std::optional<int>{}, std::optional<int>{12}}) {
        smooth::ProgramOptions o = options(R, 1);
        o.method = smooth::Method::optimal;
        o.smooth.curvature_rounds = rounds;
        const smooth::PassOutcome got = smooth::smooth_pass(pass, o);
        ASSERT_FALSE(got.unchanged) << got.note;
        smooth::SmoothOptions direct;
        direct.tolerance = got.tolerance_used;
        direct.fix_ends = true;
        direct.curvature_rounds = rounds.value_or(0);
        const smooth::SmoothResult want = smooth::smooth_path(pass.path, smooth::Method::optimal, direct);
        // The same bits in x and y; z, constant in the program, exactly the programmed depth.
        const auto& g = got.result.path.control_points();
        const auto& w = want.path.control_points();
        ASSERT_EQ(g.size(), w.size());
        const double depth = pass.path.front().z();
        for (std::size_t k = 0; k < g.size(); ++k) {
            EXPECT_EQ(g[k].head<2>(), w[k].head<2>()) << k << " rounds " << rounds.value_or(0);
            EXPECT_EQ(g[k].z(), depth) << k;
            EXPECT_NEAR(w[k].z(), depth, 1e-6) << k;
        }
        EXPECT_EQ(got.result.iterations, want.iterations);
    }
}
