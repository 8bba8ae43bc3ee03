// Reads a noisy G-code line, smooths it within R = 0.02 mm under the LinuxCNC
// model and prints what a user checks: one pass, rewritten, within R, faster.
#include <cstdio>
#include <string>

#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/program.hpp"

int main() {
    std::string text = "G21 G90 F24000\nG0 X0 Y0 Z0\n";
    for (int k = 1; k <= 200; ++k) text += "G1 X" + std::to_string(0.3 * k) + (k % 2 ? " Y0.02\n" : " Y-0.02\n");
    tpsmooth::io::Program program = tpsmooth::io::read_gcode(text + "M2\n", "part.ngc");
    tpsmooth::smooth::ProgramOptions options;
    options.smooth.tolerance = 0.02;
    options.controller = tpsmooth::feed::Machine{};
    const auto outcomes = tpsmooth::smooth::smooth_program(program, options);
    const bool ok = outcomes.size() == 1 && !outcomes[0].unchanged && outcomes[0].deviation_programmed <= 0.02 &&
                    outcomes[0].time_written < outcomes[0].time_programmed;
    std::printf("passes %zu, deviation %.6f mm, time %.4f -> %.4f s: %s\n", outcomes.size(),
                outcomes.empty() ? 0.0 : outcomes[0].deviation_programmed,
                outcomes.empty() ? 0.0 : outcomes[0].time_programmed, outcomes.empty() ? 0.0 : outcomes[0].time_written,
                ok ? "ok" : "wrong");
    return ok ? 0 : 1;
}
