// A smoothing job as the library runs it: the defaults a request settles to
// (hand values), and a G-code program smoothed file to file, which is what
// `tpsmooth smooth` writes.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "support/corpus.hpp"
#include "support/programs.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/smooth/job.hpp"

using namespace tpsmooth;
namespace fs = std::filesystem;

namespace {

smooth::JobRequest gcode_request(double R) {
    smooth::JobRequest q;
    q.smooth.tolerance = R;
    q.machine = feed::Machine{};  // LinuxCNC at 400 mm/s, 4000 mm/s², as the command line's defaults
    return q;
}

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

// Given G-code to G-code at R = 0.05, then the optimal method's energy stage
// alone, a chord and a blend of R/10 each, and the machine as judge with its
// servo period in the writer.
TEST(SettleJob, GcodeToGcodeTakesTheOptimalMethodAndATenthOfRForChordAndBlend) {
    const smooth::JobSettings s = smooth::settle_job(gcode_request(0.05));
    EXPECT_EQ(s.method, smooth::Method::optimal);
    EXPECT_EQ(s.program.method, smooth::Method::optimal);
    EXPECT_EQ(s.program.smooth.curvature_rounds, 0);
    EXPECT_DOUBLE_EQ(s.write.chord, 0.005);
    EXPECT_DOUBLE_EQ(s.program.chord, 0.005);
    EXPECT_DOUBLE_EQ(s.write.blend, 0.005);
    EXPECT_DOUBLE_EQ(s.program.blend, 0.005);
    EXPECT_TRUE(s.program.chord_everywhere);
    ASSERT_TRUE(s.program.controller.has_value());
    EXPECT_DOUBLE_EQ(s.write.servo_period, 0.001);
    EXPECT_DOUBLE_EQ(s.program.servo_period, 0.001);
    ASSERT_TRUE(s.program.metrics.has_value());
    EXPECT_EQ(s.program.metrics->precision, 5);
}

// Given a chord asked for, a controller other than LinuxCNC, or an R whose
// tenth is below a nanometre, then the chord is the one asked, no blend is
// written, and the chord stops at 1 nm.
TEST(SettleJob, ChordAskedNoPathControlAndTheFinestChord) {
    smooth::JobRequest q = gcode_request(0.05);
    q.chord = 0.002;
    q.path_control = false;
    const smooth::JobSettings s = smooth::settle_job(q);
    EXPECT_DOUBLE_EQ(s.write.chord, 0.002);
    EXPECT_DOUBLE_EQ(s.write.blend, 0.0);
    EXPECT_FALSE(s.program.path_control);
    const smooth::JobSettings fine = smooth::settle_job(gcode_request(4e-6));
    EXPECT_DOUBLE_EQ(fine.write.chord, 1e-6);
    EXPECT_DOUBLE_EQ(fine.write.blend, 1e-6);
}

// Given a spline or DXF path, then the paper method with its ends free, or
// the optimal method (asked) with fixed ends and 40 curvature rounds, as
// `bench` runs it; G-code out of it is judged by no controller.
TEST(SettleJob, OtherInputsTakeEachMethodsOwnDefaults) {
    smooth::JobRequest q = gcode_request(0.05);
    q.input = io::Format::dxf;
    const smooth::JobSettings paper = smooth::settle_job(q);
    EXPECT_EQ(paper.method, smooth::Method::paper);
    EXPECT_EQ(paper.program.smooth.fix_ends, false);
    EXPECT_FALSE(paper.program.controller.has_value());
    EXPECT_DOUBLE_EQ(paper.write.blend, 0.0) << "only a G-code input's own moves have joints to blend";
    q.method = smooth::Method::optimal;
    q.output = io::Format::json;
    const smooth::JobSettings optimal = smooth::settle_job(q);
    EXPECT_EQ(optimal.program.smooth.fix_ends, true);
    EXPECT_EQ(optimal.program.smooth.curvature_rounds, 40);
    q.smooth.curvature_rounds = 0;  // asked: kept
    EXPECT_EQ(smooth::settle_job(q).program.smooth.curvature_rounds, 0);
}

// Given every bundled program and one that probes, when the library smooths it file to file with
// the settled defaults, then the file is byte for byte what `tpsmooth smooth`
// writes, and the program's times and copied moves are the command's JSON.
TEST(GcodeJob, WritesWhatTheCommandWrites) {
    const fs::path dir = test::scratch_dir("gcode-job");
    // And a program with a probing move, which is copied as programmed.
    std::string probe = "G21 G90 F1200\nG0 X0 Y0 Z1\nG38.2 Z-5 F100\nG0 X0 Y0 Z1\nG1 Z-0.5 F1200\n";
    for (int k = 1; k < 60; ++k) probe += fmt::format("G1 X{:.3f} Y{:.3f}\n", 0.5 * k, k % 2 ? 0.03 : -0.03);
    write_text(dir / "probe.ngc", probe + "G0 Z5\nM2\n");
    std::vector<std::string> files = test::bundled_programs();
    files.push_back((dir / "probe.ngc").string());
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        const fs::path cli_out = dir / "cli.ngc", lib_out = dir / "lib.ngc";
        const auto r = test::run_cli(fmt::format("smooth '{}' -o '{}' -R 0.05 --json", file, cli_out.string()));
        ASSERT_EQ(r.status, 0) << r.err;
        smooth::GcodeJob job = smooth::gcode_job(smooth::settle_job(gcode_request(0.05)));
        std::size_t seen = 0, copied = 0;
        job.on_pass = [&seen](const io::Pass&, const smooth::PassOutcome&) { ++seen; };
        job.read.on_copied = [&copied](std::size_t, const std::string&) { ++copied; };
        const smooth::GcodeJobResult res = smooth::smooth_gcode_file(file, lib_out.string(), job);
        EXPECT_EQ(test::slurp(lib_out), test::slurp(cli_out));
        const auto j = nlohmann::json::parse(r.out);
        const std::size_t passes = j.contains("passes") ? j["passes"].size() : 1;
        EXPECT_EQ(res.passes.size(), passes);
        EXPECT_EQ(seen, passes);
        std::size_t copied_cli = 0;
        for (const auto& group : j["copied"]) copied_cli += group["count"].get<std::size_t>();
        EXPECT_EQ(copied, copied_cli);
        if (file == files.back()) {
            EXPECT_EQ(copied, 1u) << "the one probing move, told once";
        }
        ASSERT_TRUE(res.time.has_value());
        EXPECT_DOUBLE_EQ(res.time->before.motion, j["program_time"]["before"].get<double>());
        EXPECT_DOUBLE_EQ(res.time->after.motion, j["program_time"]["after"].get<double>());
        EXPECT_EQ(res.kept_whole, j["program_time"]["kept_whole"].get<bool>());
        // Never slower than the input where its own modes keep it within R,
        // else than the input held within R (the probing program's plain G64
        // blends its plunge into the pass without bound: held, and written
        // with the plunge in the pass's wrap).
        const double baseline = res.time->within_band ? res.time->within_band->motion : res.time->before.motion;
        EXPECT_LE(res.time->after.motion, baseline) << "never slower than the input (within R)";
    }
}

// Given an R that swallows every pass, or a pass the method cannot take,
// then the job throws naming the file (and the pass's line) and leaves no
// output behind.
TEST(GcodeJob, ErrorsNameTheFileAndLeaveNoOutput) {
    const fs::path dir = test::scratch_dir("gcode-job-errors");
    const fs::path in = dir / "small.ngc", out = dir / "out.ngc";
    write_text(in, "G21 G90 F600\nG0 X0 Y0 Z0\nG1 X1\nG1 X2 Y0.1\nG1 X3\nM2\n");
    smooth::GcodeJob job = smooth::gcode_job(smooth::settle_job(gcode_request(50.0)));
    try {
        smooth::smooth_gcode_file(in.string(), out.string(), job);
        ADD_FAILURE() << "R = 50 mm on a 3 mm pass was taken";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(e.where(), in.string());
        EXPECT_NE(std::string(e.what()).find("swallows every pass"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out));

    // The paper's method takes planar passes only.
    write_text(in, "G21 G90 F600\nG0 X0 Y0 Z0\nG1 X1 Z-0.5\nG1 X2 Y0.4 Z-0.2\nG1 X3 Y0 Z-0.6\nG1 X4 Y0.3 Z-0.1\nM2\n");
    smooth::JobRequest q = gcode_request(0.05);
    q.method = smooth::Method::paper;
    job = smooth::gcode_job(smooth::settle_job(q));
    try {
        smooth::smooth_gcode_file(in.string(), out.string(), job);
        ADD_FAILURE() << "the paper's method took a 3-D pass";
    } catch (const Unsupported& e) {
        EXPECT_EQ(e.where(), in.string() + ":3:1");
    }
    EXPECT_FALSE(fs::exists(out));
}

namespace {

// The lines of a program that move on an arc.
std::size_t arc_lines(const std::string& text) {
    std::istringstream in(text);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("G2 ", 0) == 0 || line.rfind("G3 ", 0) == 0) ++n;
    return n;
}

}  // namespace

// Given the default style for LinuxCNC, then a pass in a plane is drawn as
// arcs where LinuxCNC runs them no slower than G1: the engraving at R =
// 0.05 in 75 arc lines, its other passes kept as programmed in a G64 P Q
// whose Q canon runs their G5.1 as merged lines (LinuxCNC measured 28.483 s,
// 973 motion lines; 29.681 s with every pass drawn, 30.287 s all G1), the
// noisy contour at F24000 as G1 (2.217 s against 2.232 s as arcs).
TEST(GcodeJob, DefaultStyleDrawsArcsWhereLinuxcncRunsThemNoSlower) {
    const fs::path dir = test::scratch_dir("gcode-job-arcs");
    const smooth::GcodeJob job = smooth::gcode_job(smooth::settle_job(gcode_request(0.05)));

    const fs::path engraving = dir / "engraving.ngc";
    const auto p = smooth::smooth_gcode_file((test::corpus_dir / "lcnc-systems-g5.1-engrave.ngc").string(),
                                             engraving.string(), job);
    EXPECT_GT(arc_lines(test::slurp(engraving)), 50u);
    ASSERT_TRUE(p.time.has_value());
    EXPECT_LT(p.time->after.motion, p.time->before.motion);
    EXPECT_TRUE(std::any_of(p.passes.begin(), p.passes.end(), [](const auto& o) { return o.draw_arcs; }));

    std::string fast = test::slurp(TPSMOOTH_SOURCE_DIR "/examples/programs/04_noisy_contour_2d.ngc");
    for (std::size_t at; (at = fast.find("F1800")) != std::string::npos;) fast.replace(at, 5, "F24000");
    write_text(dir / "contour.ngc", fast);
    const fs::path contour = dir / "contour-out.ngc";
    const auto c = smooth::smooth_gcode_file((dir / "contour.ngc").string(), contour.string(), job);
    EXPECT_EQ(arc_lines(test::slurp(contour)), 0u);
    ASSERT_TRUE(c.time.has_value());
    EXPECT_LT(c.time->after.motion, c.time->before.motion);
}

// Given the noisy contour at F24000 (its path, not its feed, sets its time)
// in the arcs style, then its pass is drawn within a finer chord than R/10:
// LinuxCNC ran it 2.197 s against 2.233 s within 0.005 mm (the pass 0.666 s
// against 0.702 s; the fair peer G64 P0.04 Q0.04 0.704 s). At F1800, where
// the feed sets the time, none is tried.
TEST(GcodeJob, ArcsStyleDrawsWithinAFinerChordWhereThePathSetsTheTime) {
    const fs::path dir = test::scratch_dir("gcode-job-fine-arcs");
    smooth::JobRequest q = gcode_request(0.05);
    q.write.gcode_style = io::GcodeStyle::arcs;
    smooth::GcodeJob job = smooth::gcode_job(smooth::settle_job(q));
    const double chord = job.program.chord;
    ASSERT_DOUBLE_EQ(chord, 0.005);
    std::vector<std::optional<double>> chords;
    job.on_pass = [&](const io::Pass&, const smooth::PassOutcome& o) {
        if (!o.unchanged) chords.push_back(o.draw_chord);
    };
    std::string text = test::slurp(TPSMOOTH_SOURCE_DIR "/examples/programs/04_noisy_contour_2d.ngc");
    write_text(dir / "slow.ngc", text);
    for (std::size_t at; (at = text.find("F1800")) != std::string::npos;) text.replace(at, 5, "F24000");
    write_text(dir / "fast.ngc", text);

    const auto fast = smooth::smooth_gcode_file((dir / "fast.ngc").string(), (dir / "fast-out.ngc").string(), job);
    ASSERT_EQ(chords.size(), 1u);
    ASSERT_TRUE(chords[0].has_value());
    EXPECT_LT(*chords[0], 0.5 * chord);
    EXPECT_GT(arc_lines(test::slurp(dir / "fast-out.ngc")), 36u);  // 36 within 0.005 mm
    ASSERT_TRUE(fast.time.has_value());
    EXPECT_LT(fast.time->after.motion, fast.time->before.motion);
    for (const auto& o : fast.passes) EXPECT_LE(o.deviation_programmed + o.allowance, 0.05 + 1e-12);

    chords.clear();
    smooth::smooth_gcode_file((dir / "slow.ngc").string(), (dir / "slow-out.ngc").string(), job);
    for (const auto& c : chords) EXPECT_FALSE(c.has_value() && *c < chord);
}

// Given a trochoidal program, then the default style writes its long pass
// as the shortest polyline in the band, which the paper's rules leave room
// for, and not as the arcs the model puts 0.04 % slower: against that
// polyline the model has no bias for arcs to make up (LinuxCNC measured the
// polyline 152.300 s, the arcs 152.362 s, the program as programmed
// 152.900 s), in fewer lines than the input.
TEST(GcodeJob, DefaultStyleTakesArcsOnlyWhereFasterThanTheShortestPolyline) {
    const fs::path dir = test::scratch_dir("gcode-job-arcs-margin");
    const smooth::GcodeJob job = smooth::gcode_job(smooth::settle_job(gcode_request(0.05)));
    const fs::path out = dir / "trochoidal.ngc";
    std::size_t taut_passes = 0, arc_passes = 0;
    smooth::GcodeJob watched = job;
    watched.on_pass = [&](const io::Pass&, const smooth::PassOutcome& o) {
        if (o.unchanged) return;
        if (o.draw_arcs) ++arc_passes;
        if (o.polyline && !o.polyline->standby) ++taut_passes;
    };
    const auto r =
        smooth::smooth_gcode_file((test::corpus_dir / "lcnc-trochoidal-gcmc.ngc").string(), out.string(), watched);
    ASSERT_TRUE(r.time.has_value());
    EXPECT_FALSE(r.kept_whole);
    EXPECT_LT(r.time->after.motion, r.time->before.motion);
    EXPECT_LT(r.time->motion_lines_after, r.time->motion_lines_before);
    EXPECT_GE(taut_passes, 1u);
    EXPECT_EQ(arc_passes, 0u);
    EXPECT_LT(arc_lines(test::slurp(out)), 10u);
}

// Given a PCB isolation program at a modest feed (F600), whose time is its
// length, then the default style writes its G1 passes as the shortest
// polylines in the band and cuts the corners between them inside it:
// measured on LinuxCNC, 19.915 s against 20.474 s as programmed and 20.030 s
// for the fair peer (G64 P0.05 Q0.05), in a few per cent of the input's lines.
TEST(GcodeJob, DefaultStyleWritesTheShortestPolylineWhereTheFeedSetsTheTime) {
    const fs::path dir = test::scratch_dir("gcode-job-polyline");
    smooth::GcodeJob job = smooth::gcode_job(smooth::settle_job(gcode_request(0.05)));
    std::size_t polylines = 0, pulled = 0;
    job.on_pass = [&](const io::Pass&, const smooth::PassOutcome& o) {
        if (!o.polyline || o.unchanged || o.polyline->standby) return;
        ++polylines;
        if (o.polyline->points.front() != o.polyline->homes.front() || o.polyline->points.back() != o.polyline->homes.back())
            ++pulled;
    };
    const fs::path out = dir / "d1mini.ngc";
    const auto r =
        smooth::smooth_gcode_file((test::corpus_dir / "pcb2gcode-d1mini-isolation.ngc").string(), out.string(), job);
    ASSERT_TRUE(r.time.has_value());
    EXPECT_FALSE(r.kept_whole);
    EXPECT_LT(r.time->after.motion, r.time->before.motion * 0.98);
    EXPECT_LT(r.time->motion_lines_after, r.time->motion_lines_before / 10);
    EXPECT_GT(polylines, 20u);
    EXPECT_GT(pulled, 20u);
    EXPECT_EQ(arc_lines(test::slurp(out)), 0u);
    for (const smooth::PassOutcome& o : r.passes) EXPECT_LE(o.deviation_programmed + o.allowance, 0.05 + 1e-12);
}

// Given a dense 3-D ballnose program of G1 moves (LinuxCNC's 3d_chips), then
// the default style writes no G1 pass in more moves than it has as
// programmed (smoothed drawings within the chord took 1.49 times the input's
// motion lines), and the program still runs faster than as programmed within R.
TEST(GcodeJob, DefaultStyleWritesNoG1PassInMoreMovesThanProgrammed) {
    const fs::path dir = test::scratch_dir("gcode-job-line-budget");
    smooth::GcodeJob job = smooth::gcode_job(smooth::settle_job(gcode_request(0.05)));
    std::size_t rewritten = 0, over = 0;
    job.on_pass = [&](const io::Pass& pass, const smooth::PassOutcome& o) {
        const bool lines = std::all_of(pass.moves.begin(), pass.moves.end(),
                                       [](const feed::Move& m) { return m.kind == feed::MoveKind::line; });
        if (o.unchanged || !lines) return;
        ++rewritten;
        io::WriteOptions w = job.write;
        if (o.draw_arcs) w.gcode_style = io::GcodeStyle::arcs;
        if (io::written_moves(o.result.path, pass, w).size() > pass.moves.size()) ++over;
    };
    const fs::path out = dir / "chips.ngc";
    const auto r = smooth::smooth_gcode_file((test::corpus_dir / "lcnc-3d-chips-ballnose.ngc").string(), out.string(), job);
    ASSERT_TRUE(r.time.has_value());
    EXPECT_GT(rewritten, 10u);
    EXPECT_EQ(over, 0u);
    EXPECT_LE(r.time->motion_lines_after, r.time->motion_lines_before);
    ASSERT_TRUE(r.time->within_band.has_value());  // its own G64 P0.1 blends beyond R
    EXPECT_LT(r.time->after.motion, r.time->within_band->motion);
}
