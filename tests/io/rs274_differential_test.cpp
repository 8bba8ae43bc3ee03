// The reader against LinuxCNC's own interpreter: rs274 -g runs a program and
// prints every canonical move; the moves the reader tells (ReadOptions::
// on_move) must be those moves, in order, with the same end points (rs274
// prints 4 decimals: within 6e-5 in the program's units). On every program
// of the shared corpus rs274 accepts, and on seeded generated programs of
// parameters, expressions, subroutines, loops, branches and all three arc
// planes; a generated program rs274 refuses, the reader refuses too.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/rs274.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/gcode.hpp"

namespace fs = std::filesystem;
using tpsmooth::Vec3;
using namespace tpsmooth;

namespace {

const fs::path corpus = fs::path(TPSMOOTH_SOURCE_DIR) / ".." / "shared" / "corpus" / "real";

struct CanonMove {
    std::string kind;  // STRAIGHT_TRAVERSE STRAIGHT_FEED ARC_FEED NURBS_FEED STRAIGHT_PROBE
    Vec3 end = Vec3::Zero();
};

struct Canon {
    int status = -1;
    std::vector<CanonMove> moves;
};

// rs274 on a file, with the corpus's tool table; its canonical moves with
// their end points in the program's units (arcs in their plane's order).
Canon run_rs274(const fs::path& program) {
    const fs::path dir = tpsmooth::test::scratch_dir("rs274-diff");
    const std::string cmd = "cd '" + dir.string() + "' && timeout 300 /usr/bin/rs274 -t '" +
                            (corpus / "tools.tbl").string() + "' -g '" + program.string() +
                            "' canon.txt </dev/null >/dev/null 2>err.txt";
    const int raw = tpsmooth::test::system_one_rs274(cmd);
    Canon c;
    c.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::istringstream in(tpsmooth::test::slurp(dir / "canon.txt"));
    const std::regex call(R"((STRAIGHT_FEED|STRAIGHT_TRAVERSE|STRAIGHT_PROBE|ARC_FEED|NURBS_FEED|SELECT_PLANE)\(([^)]*)\))");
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
        if (mv.kind == "ARC_FEED") {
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

std::string listed(const std::vector<std::string>& v) {
    std::string out;
    for (const std::string& s : v) out += "  " + s + "\n";
    return out;
}

// Each of the reader's moves found in rs274's, in order (rs274's canned
// cycles, probes and moves from positions the reader does not follow have
// no counterpart and are passed over).
Comparison compare(const std::string& text, const std::string& name, const Canon& canon) {
    std::vector<feed::Move> moves;
    io::ReadOptions options;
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

std::vector<std::string> corpus_programs() {
    std::vector<std::string> out;
    if (!fs::exists(corpus)) return {"missing"};
    for (const auto& e : fs::directory_iterator(corpus)) {
        const std::string ext = e.path().extension().string();
        if (ext == ".ngc" || ext == ".nc") out.push_back(e.path().filename().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

class ReaderAgainstRs274 : public ::testing::TestWithParam<std::string> {};

TEST_P(ReaderAgainstRs274, EveryMoveWhereLinuxcncPutsIt) {
    ASSERT_TRUE(fs::exists(corpus)) << corpus << ": the shared corpus is missing";
    const fs::path file = corpus / GetParam();
    const Canon canon = run_rs274(file);
    const std::string text = tpsmooth::test::slurp(file);
    if (canon.status != 0) {
        EXPECT_THROW(compare(text, file.string(), canon), ParseError);
        return;
    }
    const Comparison c = compare(text, file.string(), canon);
    EXPECT_EQ(c.matched, c.ours) << c.first_miss;
    // Most of what LinuxCNC runs is followed: rs274's moves the reader has
    // no counterpart for are its own expansions of cycles, probes and
    // homing, and moves from a position known only on the machine, which is
    // all of a program that cuts where its probes touched (G38).
    const bool probes = text.find("G38") != std::string::npos;
    if (!probes) {
        EXPECT_GE(static_cast<double>(c.matched), 0.5 * static_cast<double>(c.canon))
            << c.matched << " of rs274's " << c.canon << " moves";
    }
    RecordProperty("coverage", std::to_string(c.matched) + "/" + std::to_string(c.canon));
}

INSTANTIATE_TEST_SUITE_P(Real, ReaderAgainstRs274, ::testing::ValuesIn(corpus_programs()), [](const auto& info) {
    std::string name = info.param;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
});

// A random program of the language the reader follows: parameter settings,
// expressions with every operator and function, a subroutine called with
// arguments, while / repeat / do loops, if / elseif / else, G91 stretches and
// arcs in G17, G18 and G19 (centre and R forms).
std::string generated_program(unsigned seed) {
    std::mt19937 rng(seed);
    auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
    auto num = [&](double v) {
        std::ostringstream s;
        s.precision(6);
        s << std::fixed << v;
        return s.str();
    };
    const char* fns[] = {"ABS", "SIN", "COS", "FIX", "FUP", "ROUND"};
    const char* ops[] = {"+", "-", "*"};
    // An expression of value within a few units, from parameters #1-#3, #<a>.
    auto expr = [&](int depth, auto&& self) -> std::string {
        switch (depth > 2 ? 0 : pick(6)) {
            case 0: return num(uni(-5, 5));
            case 1: return std::string("#") + std::to_string(1 + pick(3));
            case 2: return "#<a>";
            case 3: return std::string(fns[pick(6)]) + "[" + self(depth + 1, self) + "]";
            case 4: return "[" + self(depth + 1, self) + " " + ops[pick(3)] + " " + self(depth + 1, self) + "]";
            default: return "[" + self(depth + 1, self) + " MOD 3]";
        }
    };
    auto e = [&] { return "[" + expr(0, expr) + "]"; };
    std::ostringstream p;
    p << "G21 G90 G17 F600\nG0 X0 Y0 Z0\n";
    p << "#1 = " << num(uni(-3, 3)) << "\n#2 = " << num(uni(-3, 3)) << "\n#3 = [#1 * 2 - #2]\n#<a> = [SQRT[ABS[#1]] + 1]\n";
    p << "#<_g> = ATAN[#2]/[#1 + 10]\n";
    p << "o100 sub\n  G1 X[#1 + 1] Y[#2 - 1] Z[#<_g> / 100]\n  #<t> = [#1 ** 2]\n  G1 X[#1 + #<t> / 10] Y#2\no100 endsub\n";
    for (int k = 0; k < 14; ++k) {
        const std::string id = std::to_string(200 + k);  // LinuxCNC: one block per label
        switch (pick(9)) {
            case 0: p << "G1 X" << e() << " Y" << e() << "\n"; break;
            case 1: p << "#" << 1 + pick(3) << " = " << e() << " G1 X" << e() << "\n"; break;
            case 2: p << "o100 call " << e() << " " << e() << "\n"; break;
            case 3:
                p << "#10 = 0\no" << id << " while [#10 LT " << 1 + pick(3) << "]\n  G1 X[#10 + " << num(uni(0, 2))
                  << "] Y" << e() << "\n  #10 = [#10 + 1]\no" << id << " endwhile\n";
                break;
            case 4:
                p << "o" << id << " repeat [" << 1 + pick(3) << "]\n  G91 G1 X" << num(uni(-1, 1)) << " Y"
                  << num(uni(-1, 1)) << "\n  G90\no" << id << " endrepeat\n";
                break;
            case 5:
                p << "o" << id << " if [#1 GT #2]\n  G1 X" << e() << "\no" << id << " elseif [#1 EQ #2]\n  G1 Y1\no"
                  << id << " else\n  G1 Y" << e() << "\no" << id << " endif\n";
                break;
            case 6: {  // an arc in a random plane, centre form, ending on its circle
                const int plane = pick(3);
                const double r = uni(0.5, 3), a = uni(0.3, 2.5);
                const char* names[] = {"G17", "G18", "G19"};
                const char* first[] = {"X", "Z", "Y"};
                const char* second[] = {"Y", "X", "Z"};
                const char* off1[] = {"I", "K", "J"};
                const char* off2[] = {"J", "I", "K"};
                // From the current point: centre r along the first axis, end at angle a.
                p << names[plane] << "\n#20 = #<_" << (plane == 0 ? "x" : plane == 1 ? "z" : "y") << ">\n#21 = #<_"
                  << (plane == 0 ? "y" : plane == 1 ? "x" : "z") << ">\n";
                p << (pick(2) ? "G2 " : "G3 ") << first[plane] << "[#20 + " << num(r) << " - " << num(r) << " * COS["
                  << num(a * 57.29577951308232) << "]] " << second[plane] << "[#21 - " << num(r) << " * SIN["
                  << num(a * 57.29577951308232) << "]] " << off1[plane] << num(r) << " " << off2[plane] << "0\nG17\n";
                break;
            }
            case 7:
                p << "o" << id << " do\n  G1 X" << e() << "\n  #3 = [#3 + 1]\no" << id << " while [#3 LT "
                  << num(uni(-2, 4)) << "]\n";
                break;
            default: p << "G0 X" << e() << " Y" << e() << " Z[" << num(uni(0, 2)) << "]\n"; break;
        }
    }
    p << "M2\n";
    return p.str();
}

TEST(ReaderAgainstRs274, GeneratedProgramsOfParametersControlFlowAndPlanes) {
    int compared = 0, refused = 0;
    for (unsigned seed = 1; seed <= 60; ++seed) {
        const std::string text = generated_program(seed);
        const fs::path file = tpsmooth::test::scratch_dir("rs274-gen") / "gen.ngc";
        { std::ofstream(file) << text; }
        const Canon canon = run_rs274(file);
        if (canon.status != 0) {
            ++refused;
            EXPECT_THROW(compare(text, "gen.ngc", canon), ParseError) << "rs274 refuses seed " << seed << ":\n" << text;
            continue;
        }
        Comparison c;
        try {
            c = compare(text, "gen.ngc", canon);
        } catch (const ParseError& e) {
            ADD_FAILURE() << "seed " << seed << ": " << e.what() << "\n" << text;
            continue;
        }
        ++compared;
        EXPECT_EQ(c.matched, c.ours) << "seed " << seed << ": " << c.first_miss << "\n" << text;
        EXPECT_EQ(c.matched, c.canon) << "seed " << seed << ": every move of rs274 followed, not\n"
                                      << listed(c.passed_over) << text;
    }
    EXPECT_GE(compared, 50) << refused << " of the generated programs refused by rs274";
}

}  // namespace
