#pragma once
// The generated G1 finishing program of the scale benchmarks, shared by
// program_bench and make_raster (which writes it to a
// file for timing the command line).

#include <cmath>
#include <cstddef>
#include <random>
#include <string>

#include <fmt/core.h>

namespace tpsmooth::bench {

// A 2-D raster finishing program: `lines` G1 moves in passes of 1000 points
// at 0.1 mm steps, each with +-0.005 mm seeded noise across the pass, joined
// by a rapid (retract, move, plunge): CAM output at 4 decimals.
inline std::string raster_program(std::size_t lines, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-0.005, 0.005);
    std::string out = "G21 G90 G17 G94\nT1 M6\nS12000 M3\n";
    out.reserve(lines * 24);
    constexpr std::size_t per_pass = 1000;
    for (std::size_t pass = 0; pass * per_pass < lines; ++pass) {
        const double y0 = 0.5 * static_cast<double>(pass);
        out += fmt::format("G0 Z2\nG0 X0 Y{:.4f}\nG1 Z-0.5 F300\nG1 X0 Y{:.4f} F3000\n", y0, y0);
        for (std::size_t k = 1; k < per_pass && pass * per_pass + k < lines; ++k) {
            const double x = 0.1 * static_cast<double>(k);
            out += fmt::format("X{:.4f} Y{:.4f}\n", x, y0 + 0.2 * std::sin(x / 7.0) + noise(rng));
        }
    }
    out += "G0 Z10\nM5\nM30\n";
    return out;
}

}  // namespace tpsmooth::bench
