#pragma once
// LinuxCNC's RS274NGC interpreter (/usr/bin/rs274, Debian linuxcnc-uspace) as
// a test judge: run it on a program, read its canonical moves, and say which
// moves a written program means.

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_cli.hpp"
#include "tpsmooth/geometry.hpp"
#include "io/gcode/lexer.hpp"

namespace tpsmooth::test {

namespace fs = std::filesystem;

inline constexpr const char* rs274 = "/usr/bin/rs274";

struct Move {
    std::string kind;  // STRAIGHT_FEED, STRAIGHT_TRAVERSE, ARC_FEED, NURBS_FEED
    Vec3 end = Vec3::Zero();  // printed end point (not for NURBS_FEED), program units
    int points = 0;           // NURBS_FEED control points
    bool operator==(const Move& o) const { return kind == o.kind && points == o.points; }
};

inline std::ostream& operator<<(std::ostream& out, const Move& m) { return out << m.kind << "(" << m.points << ")"; }

struct Rs274Result {
    int status = -1;
    std::string err;  // stderr without rs274's "executing" line
    std::vector<Move> moves;
};

// std::system(cmd) for a command that runs rs274, one such at a time.
// rs274 keeps its tool table in a memory-mapped file of a fixed name,
// $HOME/.tool.mmap (libtooldata's tool_mmap_creator; each run rewrites it),
// shared by every rs274 process of the user: two at once (ctest -j) clobber
// it — SIGBUS, or "Requested tool 1 not found".
inline int system_one_rs274(const std::string& cmd) {
    const int lock = ::open((fs::temp_directory_path() / "tpsmooth-rs274.lock").c_str(), O_CREAT | O_RDWR, 0666);
    if (lock >= 0) ::flock(lock, LOCK_EX);
    const int raw = std::system(cmd.c_str());
    if (lock >= 0) ::close(lock);  // releases the lock
    return raw;
}

// Runs rs274 on the program text in a fresh temporary folder (it writes
// rs274ngc.var into its working folder).
inline Rs274Result run_rs274(const std::string& program) {
    static int counter = 0;
    const fs::path dir = fs::temp_directory_path() /
                         ("tpsmooth-rs274-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir);
    { std::ofstream(dir / "in.ngc") << program; }
    // rs274 writes rs274ngc.var into its working folder: run it in the temporary one.
    const std::string cmd = "cd '" + dir.string() + "' && timeout 60 " + rs274 +
                            " -g in.ngc out.txt </dev/null >stdout.txt 2>stderr.txt";
    const int raw = system_one_rs274(cmd);
    Rs274Result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::istringstream err(slurp(dir / "stderr.txt"));
    for (std::string line; std::getline(err, line);) {
        if (line != "executing") r.err += line + "\n";
    }
    std::istringstream out(slurp(dir / "out.txt"));
    const std::regex call(R"((STRAIGHT_FEED|STRAIGHT_TRAVERSE|ARC_FEED|NURBS_FEED)\(([^)]*)\))");
    for (std::string line; std::getline(out, line);) {
        std::smatch m;
        if (!std::regex_search(line, m, call)) continue;
        Move move;
        move.kind = m[1];
        std::vector<double> v;
        std::istringstream args(m[2].str());
        for (std::string a; std::getline(args, a, ',');) v.push_back(std::atof(a.c_str()));
        if (move.kind == "NURBS_FEED") {
            move.points = static_cast<int>(v.at(0));
        } else if (move.kind == "ARC_FEED") {
            move.end = Vec3(v.at(0), v.at(1), v.at(5));
        } else {
            move.end = Vec3(v.at(0), v.at(1), v.at(2));
        }
        r.moves.push_back(move);
    }
    fs::remove_all(dir);
    return r;
}

// The moves a written program means, line by line, from its text: G0 and
// G1 one straight move each (a bare G1 too: LinuxCNC makes it a zero-length
// feed), G2/G3 one arc, G5 one NURBS_FEED of 4 points, G5.1 of 3, a G5.2
// block one NURBS_FEED of its points plus the start point.
inline std::vector<Move> intended_moves(const std::string& program) {
    std::vector<Move> out;
    int mode = -1;
    int nurbs_points = 0;
    std::istringstream in(program);
    for (std::string line; std::getline(in, line);) {
        const auto lexed = tpsmooth::io::detail::lex_line(line, "", 0);
        int explicit_mode = -1;
        bool axes = false;
        bool other_axis_use = false;
        for (const auto& w : lexed.words) {
            if (w.letter == 'G') {
                const int c = tpsmooth::io::detail::code_times_ten(w.value);
                if (c == 0 || c == 10 || c == 20 || c == 30 || c == 50 || c == 51 || c == 52 || c == 53) explicit_mode = c;
                if (c == 280 || c == 300) other_axis_use = true;
            }
            axes = axes || w.letter == 'X' || w.letter == 'Y' || w.letter == 'Z';
        }
        if (explicit_mode == 53) {
            out.push_back({"NURBS_FEED", Vec3::Zero(), nurbs_points + 1});
            nurbs_points = 0;
            mode = -1;
            continue;
        }
        if (explicit_mode != -1) mode = explicit_mode;
        if (other_axis_use || (explicit_mode == -1 && !axes)) continue;
        switch (mode) {
            case 0: out.push_back({"STRAIGHT_TRAVERSE"}); break;
            case 10: out.push_back({"STRAIGHT_FEED"}); break;
            case 20: case 30: out.push_back({"ARC_FEED"}); break;
            case 50: out.push_back({"NURBS_FEED", Vec3::Zero(), 4}); break;
            case 51: out.push_back({"NURBS_FEED", Vec3::Zero(), 3}); break;
            case 52: ++nurbs_points; break;
            default: break;
        }
    }
    return out;
}

}  // namespace tpsmooth::test
