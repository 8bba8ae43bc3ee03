// The moves the G-code reader reports for the controller model
// (ReadOptions::on_move), and the machine INI reader.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tpsmooth/error.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/io/machine_ini.hpp"

#include "support/error_text.hpp"

using namespace tpsmooth;
using namespace tpsmooth::io;
using feed::Move;
using feed::MoveKind;
using feed::PathMode;

namespace {

std::vector<Move> moves_of(const std::string& text) {
    std::vector<Move> moves;
    ReadOptions o;
    o.on_move = [&](const Move& m) { moves.push_back(m); };
    (void)read_gcode(text, "t.ngc", o);
    return moves;
}

}  // namespace

TEST(GcodeMoves, KindsFeedsAndModesInProgramOrder) {
    const auto m = moves_of(
        "G21 G90 G17\nG64 P0.02 Q0.01\nG0 X0 Y0 Z1\nG1 Z0 F600\nG1 X10\nG3 X20 Y0 I5 J0\nM8\nG61\n"
        "G1 X20 Y5\nG4 P0.5\nG61.1\nG1 X0 Y5 F1200\nM2\n");
    ASSERT_EQ(m.size(), 8u);
    EXPECT_EQ(m[0].kind, MoveKind::rapid);
    EXPECT_EQ(m[0].end, Vec3(0, 0, 1));
    EXPECT_EQ(m[1].kind, MoveKind::line);  // the plunge
    EXPECT_DOUBLE_EQ(m[1].feed, 10.0);     // 600 mm/min
    EXPECT_EQ(m[1].mode, PathMode::blend);
    EXPECT_DOUBLE_EQ(m[1].p, 0.02);
    EXPECT_DOUBLE_EQ(m[1].q, 0.01);
    EXPECT_EQ(m[2].kind, MoveKind::line);
    EXPECT_EQ(m[2].line, 5u);
    EXPECT_EQ(m[3].kind, MoveKind::arc);
    EXPECT_EQ(m[3].center, Vec3(15, 0, 0));
    EXPECT_EQ(m[3].axis, Vec3::UnitZ());  // G3: counter-clockwise about +Z
    EXPECT_NEAR(m[3].sweep, std::numbers::pi, 1e-12);
    EXPECT_EQ(m[4].kind, MoveKind::stop);  // M8: the task waits for the motion queue
    EXPECT_EQ(m[5].mode, PathMode::exact_stop);
    EXPECT_EQ(m[6].kind, MoveKind::dwell);
    EXPECT_DOUBLE_EQ(m[6].seconds, 0.5);
    EXPECT_EQ(m[7].mode, PathMode::exact_path);
    EXPECT_DOUBLE_EQ(m[7].feed, 20.0);
}

TEST(GcodeMoves, QDefaultsToPAsInRs274ngc) {
    const auto m = moves_of("G21 G90\nG64 P0.03\nG0 X0 Y0 Z0\nG1 X1 F60\nG64\nG1 X2\nM2\n");
    ASSERT_EQ(m.size(), 3u);
    EXPECT_DOUBLE_EQ(m[1].p, 0.03);
    EXPECT_DOUBLE_EQ(m[1].q, 0.03);
    EXPECT_DOUBLE_EQ(m[2].p, 0.0);  // plain G64: no tolerance, no merging
    EXPECT_DOUBLE_EQ(m[2].q, 0.0);
}

TEST(GcodeMoves, FeedOnTheUnitsLineIsInTheUnitsBefore) {
    // RS274NGC sets F before G20/G21 on a line and keeps the rate across a
    // change of units. LinuxCNC's planner measured: `G20 F600` then 1 inch
    // takes 2.545 s (10 mm/s); `F600` on the line after G20, 0.226 s.
    const auto same_line = moves_of("G20 F600\nG0 X0 Y0 Z0\nG1 X1\nM2\n");
    ASSERT_EQ(same_line.size(), 2u);
    EXPECT_DOUBLE_EQ(same_line[1].feed, 10.0);
    EXPECT_DOUBLE_EQ(same_line[1].end.x(), 25.4);
    const auto next_line = moves_of("G20\nF600\nG0 X0 Y0 Z0\nG1 X1\nM2\n");
    EXPECT_DOUBLE_EQ(next_line[1].feed, 600.0 * 25.4 / 60.0);
    const auto kept = moves_of("G21 F600\nG20\nG0 X0 Y0 Z0\nG1 X1\nM2\n");
    EXPECT_DOUBLE_EQ(kept[1].feed, 10.0);
}

TEST(GcodeMoves, PassesCarryTheirOwnMovesAndLines) {
    const std::string text = "G21 G90\nG0 X0 Y0 Z0\nN10 G1 X1 F60 M8\n(inside)\nX2 Y0.2\nG0 Z5\nM2\n";
    const Program p = read_gcode(text, "t.ngc");
    ASSERT_EQ(p.passes.size(), 1u);
    const Pass& pass = p.passes[0];
    EXPECT_EQ(pass.moves.size(), 2u);
    // The first line whole (the pass is copied so when kept), its other words
    // as the lead-in of a rewrite.
    EXPECT_EQ(pass.source_lines, (std::vector<std::string>{"N10 G1 X1 F60 M8", "(inside)", "X2 Y0.2"}));
    ASSERT_TRUE(pass.lead_in.has_value());
    EXPECT_EQ(*pass.lead_in, "N10 M8");
}

// Given a G5.2 block that is its pass's own lines, then they are the pass's
// source (a kept pass is written as them); a comment line inside the block,
// or a corner that cuts it, leaves it written from its path.
TEST(GcodeMoves, AG52BlockIsItsPassesOwnLines) {
    const std::string block = "G5.2 X1 Y1 P1 L4\nX2 Y0 P1\nX3 Y1 P1\nX4 Y0 P1\nG5.3\n";
    const Program whole = read_gcode("G21 G90\nG0 X0 Y0 Z0\nF100\n" + block + "G1 X5 Y-1\nM2\n", "t.ngc");
    ASSERT_EQ(whole.passes.size(), 1u);
    EXPECT_EQ(whole.passes[0].source_lines,
              (std::vector<std::string>{"G5.2 X1 Y1 P1 L4", "X2 Y0 P1", "X3 Y1 P1", "X4 Y0 P1", "G5.3", "G1 X5 Y-1"}));
    const Program commented =
        read_gcode("G21 G90\nG0 X0 Y0 Z0\nF100\nG5.2 X1 Y1 P1 L4\n(c)\nX2 Y0 P1\nX3 Y1 P1\nX4 Y0 P1\nG5.3\nM2\n", "t.ngc");
    ASSERT_EQ(commented.passes.size(), 1u);
    EXPECT_TRUE(commented.passes[0].source_lines.empty());
    const Program cut = read_gcode("G21 G90\nG0 X0 Y0 Z0\nF100\nG5.2 X3 Y1 P1 L4\nX2 Y0 P1\nX3 Y1 P1\nX4 Y0 P1\nG5.3\nM2\n", "t.ngc");
    ASSERT_GE(cut.passes.size(), 2u);
    for (const Pass& pass : cut.passes) EXPECT_TRUE(pass.source_lines.empty());
}

TEST(MachineIni, LimitsInMillimetresAndSeconds) {
    const std::string ini =
        "# a mill\n[EMCMOT]\nSERVO_PERIOD = 500000\n[TRAJ]\nLINEAR_UNITS = inch\nMAX_LINEAR_VELOCITY = 10\n"
        "MAX_LINEAR_ACCELERATION = 100\n[AXIS_X]\nMAX_VELOCITY = 8\nMAX_ACCELERATION = 50\n"
        "[AXIS_Y]\nMAX_VELOCITY = 8\nMAX_ACCELERATION = 50\n[JOINT_2]\nMAX_VELOCITY = 4\nMAX_ACCELERATION = 20\n";
    const feed::Machine m = read_machine_ini(ini, "mill.ini");
    EXPECT_DOUBLE_EQ(m.max_velocity, 254.0);
    EXPECT_DOUBLE_EQ(m.max_acceleration, 2540.0);
    EXPECT_DOUBLE_EQ(m.axis_velocity.x(), 8 * 25.4);
    EXPECT_DOUBLE_EQ(m.axis_acceleration.y(), 50 * 25.4);
    EXPECT_DOUBLE_EQ(m.axis_velocity.z(), 4 * 25.4);  // from [JOINT_2]: trivial kinematics
    EXPECT_DOUBLE_EQ(m.servo_period, 0.0005);
}

TEST(MachineIni, ErrorsNameTheirLine) {
    try {
        (void)read_machine_ini("[TRAJ]\nMAX_LINEAR_VELOCITY = fast\n", "m.ini");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(tpsmooth::test::located(e), "m.ini:2:23: error: MAX_LINEAR_VELOCITY = fast, expected a positive number");
    }
    EXPECT_THROW((void)read_machine_ini("[AXIS_X]\nMAX_VELOCITY = 1\nMAX_ACCELERATION = 1\n", "m.ini"), ParseError);
}
