#pragma once
// The bundled G-code programs and their paths as programmed, for program tests.

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tpsmooth/io/program.hpp"

namespace tpsmooth::test {

// Every examples/programs/*.ngc, sorted by name.
inline std::vector<std::string> bundled_programs() {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(TPSMOOTH_SOURCE_DIR "/examples/programs"))
        if (e.path().extension() == ".ngc") out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

// The programmed path of a pass as a dense polyline: exact vertices for G1
// runs, arcs and G5 sampled at 64 points per knot span.
inline std::vector<Vec3> programmed_points(const io::Pass& pass) {
    const BSpline& s = pass.programmed ? *pass.programmed : pass.path;
    std::vector<Vec3> out;
    const auto& k = s.knots();
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
        if (!(k[i + 1] > k[i])) continue;
        const int m = s.degree() == 1 ? 1 : 64;
        for (int j = 0; j < m; ++j) out.push_back(s.eval(k[i] + (k[i + 1] - k[i]) * j / m));
    }
    out.push_back(s.eval(s.t_max()));
    return out;
}

// The lines of a program without its G64 lines: what a program copied as
// programmed, its passes wrapped in G64 P Q, shares with its input.
inline std::string without_path_modes(const std::string& text) {
    std::istringstream in(text);
    std::string out, line;
    while (std::getline(in, line))
        if (line.rfind("G64", 0) != 0) out += line + "\n";
    return out;
}

}  // namespace tpsmooth::test
