// The README's library example, as written there: a program read, smoothed
// within R under the LinuxCNC model, written, and the output read back
// within R of the input (its one pass's certified deviation).
#include <gtest/gtest.h>

#include <sstream>

#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/program.hpp"

TEST(LibraryExample, ReadSmoothWrite) {
    std::string text = "G21 G90 F24000\nG0 X0 Y0 Z0\n";
    for (int k = 1; k <= 200; ++k) text += "G1 X" + std::to_string(0.3 * k) + " Y" + (k % 2 ? "0.02" : "-0.02") + "\n";
    text += "G0 Z5\nM2\n";
    std::ostringstream out;

    tpsmooth::io::Program program = tpsmooth::io::read_gcode(text, "part.ngc");
    tpsmooth::smooth::ProgramOptions options;
    options.smooth.tolerance = 0.02;                 // mm
    options.controller = tpsmooth::feed::Machine{};  // judged by the LinuxCNC model: 400 mm/s, 4000 mm/s²
    auto outcomes = tpsmooth::smooth::smooth_program(program, options);  // one PassOutcome per pass
    tpsmooth::io::write_gcode(out, program);

    ASSERT_EQ(outcomes.size(), 1u);
    EXPECT_FALSE(outcomes[0].unchanged) << outcomes[0].note;
    EXPECT_LE(outcomes[0].deviation_programmed, 0.02);
    EXPECT_LT(outcomes[0].time_written, outcomes[0].time_programmed);
    const tpsmooth::io::Program back = tpsmooth::io::read_gcode(out.str(), "out.ngc");
    EXPECT_EQ(back.passes.size(), 1u);
}
