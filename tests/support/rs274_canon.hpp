#pragma once
// LinuxCNC's interpreter as the oracle of the reader: rs274 -g's canonical
// moves of a program, and the reader's moves (ReadOptions::on_move) found
// among them in order at the same end points (rs274 prints 4 decimals:
// within 6e-5 in the program's units).

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/rs274.hpp"
#include "tpsmooth/io/gcode.hpp"

namespace tpsmooth::test {

struct CanonMove {
    std::string kind;  // STRAIGHT_TRAVERSE STRAIGHT_FEED ARC_FEED NURBS_FEED STRAIGHT_PROBE
    Vec3 end = Vec3::Zero();
};

struct Canon {
    int status = -1;
    std::vector<CanonMove> moves;
};

// rs274 on a file (with `tool_table` when given), run in `work`; its
// canonical moves with their end points in the program's units.
inline Canon canon_of(const std::filesystem::path& program, const std::filesystem::path& work,
                      const std::filesystem::path& tool_table = {}) {
    const std::string tools = tool_table.empty() ? "" : " -t '" + tool_table.string() + "'";
    const std::string cmd = "cd '" + work.string() + "' && timeout 300 /usr/bin/rs274" + tools + " -g '" +
                            program.string() + "' canon.txt </dev/null >/dev/null 2>err.txt";
    const int raw = system_one_rs274(cmd);
    Canon c;
    c.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::istringstream in(slurp(work / "canon.txt"));
    const std::regex call(
        R"((STRAIGHT_FEED|STRAIGHT_TRAVERSE|STRAIGHT_PROBE|ARC_FEED|NURBS_FEED|SELECT_PLANE)\(([^)]*)\))");
    std::string plane = "CANON_PLANE_XY";
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (!std::regex_search(line, m, call)) continue;
        if (m[1] == "SELECT_PLANE") {
            plane = m[2];
            continue;
        }
        std::vector<double> v;
        std::istringstream args(m[2].str());
        for (std::string a; std::getline(args, a, ',');) v.push_back(std::atof(a.c_str()));
        CanonMove mv{m[1], Vec3::Zero()};
        if (mv.kind == "ARC_FEED") {  // first and second axis of the plane, then the third
            if (plane == "CANON_PLANE_XZ") mv.end = Vec3(v.at(1), v.at(5), v.at(0));
            else if (plane == "CANON_PLANE_YZ") mv.end = Vec3(v.at(5), v.at(0), v.at(1));
            else mv.end = Vec3(v.at(0), v.at(1), v.at(5));
        } else if (mv.kind != "NURBS_FEED") {
            mv.end = Vec3(v.at(0), v.at(1), v.at(2));
        }
        c.moves.push_back(mv);
    }
    return c;
}

struct Comparison {
    std::size_t ours = 0, matched = 0, canon = 0;
    std::string first_miss;
    std::vector<std::string> passed_over;  // the first few of rs274's moves without a counterpart
};

// Each of the reader's moves found in rs274's, in order (rs274's canned
// cycles, probes and moves from positions the reader does not follow have
// no counterpart and are passed over). Throws what the reader throws.
inline Comparison compare_with_canon(const std::string& text, const std::string& name, const Canon& canon,
                                     io::ReadOptions options = {}) {
    std::vector<feed::Move> moves;
    options.on_move = [&](const feed::Move& m) {
        if (m.kind != feed::MoveKind::dwell && m.kind != feed::MoveKind::stop) moves.push_back(m);
    };
    const io::Program program = io::read_gcode(text, name, options);
    const double scale = program.units == "inch" ? 25.4 : 1.0;
    Comparison c;
    c.ours = moves.size();
    c.canon = canon.moves.size();
    std::size_t at = 0;
    for (const feed::Move& m : moves) {
        const char* kind = m.kind == feed::MoveKind::rapid ? "STRAIGHT_TRAVERSE"
                           : m.kind == feed::MoveKind::line ? "STRAIGHT_FEED"
                           : m.kind == feed::MoveKind::arc  ? "ARC_FEED"
                                                            : "NURBS_FEED";
        const Vec3 end = m.end / scale;
        std::size_t k = at;
        for (; k < canon.moves.size(); ++k) {
            const CanonMove& cm = canon.moves[k];
            const bool same_kind = cm.kind == kind || (m.kind == feed::MoveKind::line && cm.kind == "STRAIGHT_PROBE");
            if (same_kind && (cm.kind == "NURBS_FEED" || (cm.end - end).cwiseAbs().maxCoeff() <= 6e-5)) break;
        }
        if (k == canon.moves.size()) {
            if (c.first_miss.empty()) {
                std::ostringstream s;
                s << "line " << m.line << " " << kind << " to " << end.transpose() << " not in rs274's moves after #"
                  << at;
                c.first_miss = s.str();
            }
            continue;
        }
        for (std::size_t j = at; j < k && c.passed_over.size() < 5; ++j) {
            std::ostringstream s;
            s << canon.moves[j].kind << " to " << canon.moves[j].end.transpose() << " (before line " << m.line << ")";
            c.passed_over.push_back(s.str());
        }
        ++c.matched;
        at = k + 1;
    }
    return c;
}

}  // namespace tpsmooth::test
