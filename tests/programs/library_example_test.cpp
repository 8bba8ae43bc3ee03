// The README's library examples, as written there: a program read, smoothed
// within R under the LinuxCNC model, written, and the output read back
// within R of the input (its one pass's certified deviation); and the same
// program smoothed file to file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tpsmooth/io/gcode.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/smooth/job.hpp"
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

TEST(LibraryExample, FileToFile) {
    const std::filesystem::path dir = tpsmooth::test::scratch_dir("library-example");
    std::string text = "G21 G90 F24000\nG0 X0 Y0 Z0\n";
    for (int k = 1; k <= 200; ++k) text += "G1 X" + std::to_string(0.3 * k) + " Y" + (k % 2 ? "0.02" : "-0.02") + "\n";
    std::ofstream(dir / "part.ngc") << text << "G0 Z5\nM2\n";
    const std::filesystem::path cwd = std::filesystem::current_path();
    std::filesystem::current_path(dir);  // the example names its files as a user would

    tpsmooth::smooth::JobRequest request;
    request.smooth.tolerance = 0.02;
    request.machine = tpsmooth::feed::Machine{};
    auto job = tpsmooth::smooth::gcode_job(tpsmooth::smooth::settle_job(request));  // the command's defaults
    auto result = tpsmooth::smooth::smooth_gcode_file("part.ngc", "part-smooth.ngc", job);
    std::filesystem::current_path(cwd);

    ASSERT_EQ(result.passes.size(), 1u);
    EXPECT_FALSE(result.passes[0].unchanged) << result.passes[0].note;
    EXPECT_LE(result.passes[0].deviation_programmed, 0.02);
    ASSERT_TRUE(result.time.has_value());
    EXPECT_LT(result.time->after.motion, result.time->before.motion);
    const tpsmooth::io::Program back = tpsmooth::io::read_gcode(tpsmooth::test::slurp(dir / "part-smooth.ngc"), "out.ngc");
    EXPECT_EQ(back.passes.size(), 1u);
}
