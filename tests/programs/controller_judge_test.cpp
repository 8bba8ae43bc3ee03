// The controller judges each pass (smooth/program.hpp with a controller):
// a pass is replaced only when the LinuxCNC model runs what is written
// faster; a kept pass is its own lines, byte for byte, run within the band.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "support/corpus.hpp"
#include "support/distance.hpp"
#include "support/programs.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/program.hpp"

using namespace tpsmooth;

namespace {

constexpr double R = 0.05;

struct Judged {
    std::string text;
    std::vector<smooth::PassOutcome> outcomes;
};

// The options `smooth -R 0.05` gives the library for G-code to G-code.
smooth::ProgramOptions judge_options() {
    smooth::ProgramOptions o;
    o.smooth.tolerance = R;
    o.jobs = 1;
    o.chord = o.blend = R / 10;
    o.chord_everywhere = true;
    o.controller = feed::Machine{};
    return o;
}

// What `smooth -R 0.05` does with a program, through the library.
Judged judged(const std::string& program) {
    io::Program p = io::read_gcode(program, "t.ngc");
    const smooth::ProgramOptions o = judge_options();
    Judged j;
    j.outcomes = smooth::smooth_program(p, o);
    std::ostringstream out;
    io::write_gcode(out, p, {.gcode_style = io::GcodeStyle::automatic, .chord = R / 10, .blend = R / 10});
    j.text = out.str();
    return j;
}

// A line of 0.5 mm steps along X, with ripples of `ripple` mm in Y.
std::string wave(const std::string& mode, const std::string& feed, const std::string& ripple = "0.02") {
    std::ostringstream s;
    s << "G21 G90 G17\n" << mode << "\nG0 X0 Y0 Z0\nG1 X0 Y0 F" << feed << "\n(ripples)\n";
    for (int i = 1; i <= 200; ++i) s << "X" << std::to_string(0.5 * i) << " Y" << (i % 2 ? ripple : "0") << "\n";
    s << "G0 Z5\nM2\n";
    return s.str();
}

}  // namespace

TEST(ControllerJudge, PassNotFasterKeepsItsOwnLinesByteForByte) {
    // A straight run has nothing to smooth; in G61 its collinear joints run
    // through, and its end brakes at the full acceleration (G64's parabolic
    // end would halve it): the rewrite is slower.
    const std::string in = wave("G61", "6000", "0");
    const Judged j = judged(in);
    ASSERT_EQ(j.outcomes.size(), 1u);
    EXPECT_TRUE(j.outcomes[0].unchanged);
    EXPECT_TRUE(j.outcomes[0].copy_source);
    EXPECT_NE(j.outcomes[0].note.find("kept: not faster on LinuxCNC"), std::string::npos) << j.outcomes[0].note;
    EXPECT_FALSE(j.outcomes[0].source_blend);  // G61 runs the path exactly
    EXPECT_EQ(j.text, in);
}

TEST(ControllerJudge, KeptPassRunsWithinTheBandWhenItsOwnModeWouldNot) {
    // Plain G64 blends without bound: the kept lines run in G64 P Q within R
    // (Q = R/2 and P the rest less a 1e-6 mm margin: nothing is faster at
    // 1 mm/s),
    // the program's mode written back after them.
    const std::string in = wave("G64", "60", "0");  // at 1 mm/s nothing to gain
    const Judged j = judged(in);
    ASSERT_EQ(j.outcomes.size(), 1u);
    ASSERT_TRUE(j.outcomes[0].copy_source);
    ASSERT_TRUE(j.outcomes[0].source_blend);
    EXPECT_DOUBLE_EQ(j.outcomes[0].source_blend->p, R / 2 - 1e-6);  // 1e-6 mm inside the band
    EXPECT_DOUBLE_EQ(j.outcomes[0].source_blend->q, R / 2);
    std::string expected = in;
    expected.insert(expected.find("(ripples)\n") + 10, "G64 P0.024999 Q0.025\n");
    expected.insert(expected.find("G0 Z5\n"), "G64\n");
    EXPECT_EQ(j.text, expected);
}

TEST(ControllerJudge, FasterPassIsReplacedInsideItsBlendingWrap) {
    // At 24 m/min the ripples set the time: the smoothed G1 drawing runs faster.
    const std::string in = wave("G64 P0.01", "24000");
    const Judged j = judged(in);
    ASSERT_EQ(j.outcomes.size(), 1u);
    const smooth::PassOutcome& o = j.outcomes[0];
    EXPECT_FALSE(o.unchanged);
    EXPECT_LT(o.time_written, o.time_programmed);
    EXPECT_LE(o.deviation_programmed + o.allowance, R + 1e-12);
    const auto wrap = j.text.find("G64 P0.005 Q0\n");
    const auto restore = j.text.find("G64 P0.01\nG0 Z5\n");
    ASSERT_NE(wrap, std::string::npos) << j.text;
    ASSERT_NE(restore, std::string::npos) << j.text;
    EXPECT_LT(wrap, restore);
    // The prediction is the model's time of the file as written.
    std::vector<feed::Move> moves;
    io::ReadOptions read;
    read.on_move = [&](const feed::Move& m) { moves.push_back(m); };
    const io::Program back = io::read_gcode(j.text, "out.ngc", read);
    ASSERT_EQ(back.passes.size(), 1u);
    EXPECT_NEAR(feed::linuxcnc_time(back.passes[0].moves, {}).motion, o.time_written, 1e-3 * o.time_written);
}

TEST(ControllerJudge, LongG1LegsAreSmoothedFromACubicCloseToThem) {
    // 10 mm legs turning 11 degrees: the cubic through the six points strays
    // 0.278 mm from them, more than R; through the legs cut in parts it does not.
    const std::string in = "G21 G90 G64 P0.01\nG0 X0 Y0 Z0\nG1 X10 Y0 F600\nX20 Y1\nX30 Y0\nX40 Y1\nX50 Y0\nM2\n";
    io::Program p = io::read_gcode(in, "legs.ngc");
    ASSERT_EQ(p.passes.size(), 1u);
    const BSpline programmed = *p.passes[0].programmed;
    EXPECT_GT(deviation_bound(p.passes[0].path, programmed).certified, R);
    smooth::ProgramOptions o;
    o.smooth.tolerance = R;
    o.chord = o.blend = R / 10;
    o.chord_everywhere = true;
    const smooth::PassOutcome out = smooth::smooth_pass(p.passes[0], o);
    EXPECT_FALSE(out.unchanged) << out.note;
    EXPECT_LE(out.interpolation_deviation, 0.5 * (R - o.chord - o.blend));
    EXPECT_LE(out.deviation_programmed, R - o.chord - o.blend + 1e-12);
    // A second method: samples of the result against the polyline as read.
    double worst = 0.0;
    const BSpline& r = out.result.path;
    for (int k = 0; k <= 4000; ++k) {
        const Vec3 q = r.eval(r.t_min() + (r.t_max() - r.t_min()) * k / 4000.0);
        double best = 1e300;
        const auto& v = programmed.control_points();
        for (std::size_t i = 0; i + 1 < v.size(); ++i) {
            const Vec3 d = v[i + 1] - v[i];
            const double t = std::clamp((q - v[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
            best = std::min(best, (q - (v[i] + t * d)).norm());
        }
        worst = std::max(worst, best);
    }
    EXPECT_LE(worst, out.deviation_programmed + 1e-9);
}

TEST(ControllerJudge, ProgramNotFasterAsAWholeIsWrittenAsProgrammed) {
    namespace fs = std::filesystem;
    const fs::path dir = test::scratch_dir("judge-whole");
    {
        // 03_raster_3d at F1500 (feed-bound): its smoothed passes, each judged
        // faster alone, make the whole program slower on LinuxCNC (8.304 s
        // against 8.299 s measured); its moves run as programmed in one G64 P
        // Q within R are faster (the model: 8.26 s against 8.30 s).
        const std::string in = TPSMOOTH_SOURCE_DIR "/examples/programs/03_raster_3d.ngc";
        const auto r = test::run_cli("smooth '" + in + "' -o '" + (dir / "out.ngc").string() + "' -R 0.05 --json");
        ASSERT_EQ(r.status, 0) << r.err;
        const auto j = nlohmann::json::parse(r.out);
        EXPECT_TRUE(j.at("program_time").at("kept_whole").get<bool>());
        EXPECT_LT(j.at("program_time").at("after").get<double>(), j.at("program_time").at("before").get<double>());
        const std::string out = test::slurp(dir / "out.ngc");
        EXPECT_NE(out.find("\nG64 P0.049999 Q0\n"), std::string::npos) << out;
        EXPECT_EQ(test::without_path_modes(out), test::without_path_modes(test::slurp(in)));
    }
    {
        // In G61 a straight run brakes at the full acceleration; G64 would
        // halve it: no blend is faster, and the file is copied as it was.
        const fs::path in = dir / "g61.ngc";
        std::ofstream(in) << wave("G61", "6000", "0");
        const auto r = test::run_cli("smooth '" + in.string() + "' -o '" + (dir / "out61.ngc").string() + "' -R 0.05");
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("not faster as a whole: written as it was"), std::string::npos) << r.out;
        EXPECT_EQ(test::slurp(dir / "out61.ngc"), test::slurp(in));
    }
}

TEST(ControllerJudge, HeldBlendsLeaveToPWhatMergingDoesNotTake) {
    // Ripples of 0.02 mm: merging within Q below 0.02 takes nothing, so P is
    // R (less the 1e-6 written margin); within Q of 0.025 mm and more each
    // chain ends on the axis and its ripples are 0.02 off it, leaving P 0.03.
    std::string text = "G21 G90 G17\nG64\nG0 X0 Y0 Z0\nG1 X0 Y0 F600\n";
    for (int i = 1; i <= 50; ++i) text += fmt::format("X{} Y{}\n", 0.5 * i, i % 2 ? "0.02" : "0");
    text += "G0 Z5\nM2\n";  // one chain of 51 ends from (0, 0) to (25, 0)
    const io::Program p = io::read_gcode(text, "t.ngc");
    ASSERT_EQ(p.passes.size(), 1u);
    const std::size_t moves = p.passes[0].moves.size();
    smooth::HeldBlends held(R, moves);
    held.add(p.passes[0].moves);
    smooth::HeldBlends over_budget(R, moves - 1);  // a move over its budget: no pair
    over_budget.add(p.passes[0].moves);
    EXPECT_TRUE(over_budget.candidates().empty());
    const std::vector<feed::BlendTolerance> expected{
        {0.029999, 0.025}, {0.049999, 0.0}, {0.049999, 0.0125}, {0.029999, 0.0375}, {0.029999, 0.05}};
    const std::vector<feed::BlendTolerance> got = held.candidates();
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_NEAR(got[i].p, expected[i].p, 1e-12) << i;
        EXPECT_NEAR(got[i].q, expected[i].q, 1e-12) << i;
        const double bound = feed::blended_deviation_bound(p.passes[0].moves, got[i].p, got[i].q);
        EXPECT_LE(bound, R) << i;
    }
}

TEST(ControllerJudge, ToleranceTooSmallForTheGridRunsKeptLinesInPOfRAlone) {
    // Under 1e-5 mm no pair on the 1e-6 mm grid fits: P = R, Q0.
    io::Program p = io::read_gcode(wave("G64", "600"), "t.ngc");
    smooth::ProgramOptions o;
    o.smooth.tolerance = 1e-7;
    o.jobs = 1;
    o.controller = feed::Machine{};
    const std::vector<smooth::PassOutcome> out = smooth::smooth_program(p, o);
    ASSERT_EQ(out.size(), 1u);
    ASSERT_TRUE(out[0].kept_blend);
    EXPECT_EQ(out[0].kept_blend->p, 1e-7);
    EXPECT_EQ(out[0].kept_blend->q, 0.0);
}

// The time is the smoother's objective: on every pass, what the optimal
// method writes runs no slower on the LinuxCNC model than what the paper's
// rules write (each judged against the pass as programmed).
TEST(ControllerJudge, OptimalMethodRunsNoSlowerThanThePapersOnEveryPass) {
    for (const std::string& file :
         {(test::corpus_dir / "lcnc-systems-g5.1-engrave.ngc").string(),
          (test::corpus_dir / "lcnc-trochoidal-gcmc.ngc").string(),
          std::string(TPSMOOTH_SOURCE_DIR "/examples/programs/01_contour_2d.ngc"),
          std::string(TPSMOOTH_SOURCE_DIR "/examples/programs/04_noisy_contour_2d.ngc"),
          std::string(TPSMOOTH_SOURCE_DIR "/examples/programs/05_pocket_finish_2d.ngc")}) {
        SCOPED_TRACE(file);
        const io::Program program = io::read_gcode(io::read_file(file), file);
        const smooth::ProgramOptions o = judge_options();
        smooth::ProgramOptions paper = o;
        paper.method = smooth::Method::paper;
        io::Program a = program, b = program;
        const auto optimal_outcomes = smooth::smooth_program(a, o);
        const auto paper_outcomes = smooth::smooth_program(b, paper);
        ASSERT_EQ(optimal_outcomes.size(), paper_outcomes.size());
        double optimal_total = 0.0, paper_total = 0.0;
        for (std::size_t i = 0; i < optimal_outcomes.size(); ++i) {
            if (!program.passes[i].path.is_planar()) continue;
            if (optimal_outcomes[i].time_written > paper_outcomes[i].time_written) ADD_FAILURE() << "pass " << i << " " << optimal_outcomes[i].time_written << " " << paper_outcomes[i].time_written;
            const double spent = optimal_outcomes[i].allowance - program.passes[i].programmed_error;  // chord, blend
            EXPECT_LE(optimal_outcomes[i].deviation_programmed + spent, R) << "pass " << i;
            optimal_total += optimal_outcomes[i].time_written;
            paper_total += paper_outcomes[i].time_written;
        }
        EXPECT_GT(optimal_total, 0.0);
        EXPECT_LE(optimal_total, paper_total);
    }
}

// Where the feed sets the time, a G1 pass is written as the shortest
// polyline in the band, and where two such passes meet at a corner the joint
// is pulled inside the band too: the corner cut as LinuxCNC's widest blend
// would, within R of the programmed legs both ways.
TEST(ControllerJudge, PolylinePassesMeetingAtACornerHaveTheirJointPulledInsideTheBand) {
    std::ostringstream g;
    g << "G21 G90 G17 G64 P0.01\nG0 X0 Y0 Z-1\nG1 F600 X0 Y0\n";
    for (int i = 1; i <= 500; ++i) g << fmt::format("X{:.4f} Y{:.4f}\n", 0.01 * i, i % 2 ? 0.002 : 0.0);
    for (int i = 1; i <= 500; ++i) g << fmt::format("X{:.4f} Y{:.4f}\n", 5.0 + (i % 2 ? 0.002 : 0.0), 0.01 * i);
    g << "M2\n";
    const io::Program program = io::read_gcode(g.str(), "corner.ngc");
    ASSERT_EQ(program.passes.size(), 2u);  // split at the corner
    const smooth::ProgramOptions o = judge_options();
    smooth::PassOutcome a = smooth::smooth_pass(program.passes[0], o);
    smooth::PassOutcome b = smooth::smooth_pass(program.passes[1], o);
    ASSERT_TRUE(a.polyline && b.polyline);
    const auto length = [](const smooth::PassOutcome& out) {
        const std::vector<Vec3>& v = out.polyline->points;
        double l = 0.0;
        for (std::size_t k = 1; k < v.size(); ++k) l += (v[k] - v[k - 1]).norm();
        return l;
    };
    const double length_before = length(a) + length(b);
    const double time_before = a.time_written + b.time_written;
    ASSERT_TRUE(smooth::pull_joint(program.passes[0], a, program.passes[1], b, o));
    const Vec3 joint = a.result.path.control_points().back();
    EXPECT_EQ(joint, b.result.path.control_points().front());
    const Vec3 corner(5, 0, -1);
    EXPECT_GT((joint - corner).norm(), 0.5 * (R - R / 20 - R / 10));  // cut towards the inside
    EXPECT_LT(joint.x(), 5.0);
    EXPECT_GT(joint.y(), 0.0);
    EXPECT_EQ(joint.z(), -1.0);
    EXPECT_LT(length(a) + length(b), length_before - 0.02);
    EXPECT_LT(a.time_written + b.time_written, time_before);
    EXPECT_FALSE(a.unchanged || b.unchanged);  // both written as their polylines now
    EXPECT_EQ(a.result.path.degree(), 1);
    for (const auto& [pass, out] : {std::pair{&program.passes[0], &a}, std::pair{&program.passes[1], &b}}) {
        const std::vector<Vec3>& drawn = out->result.path.control_points();
        const std::vector<Vec3>& programmed = pass->programmed->control_points();
        EXPECT_LE(test::polyline_one_way(drawn, programmed, 20), out->deviation_programmed + 1e-12);
        EXPECT_LE(test::polyline_one_way(programmed, drawn, 20), out->deviation_programmed + 1e-12);
        EXPECT_LE(out->deviation_programmed + out->allowance - pass->programmed_error, R);
    }
}
