// The reader against LinuxCNC's own interpreter: rs274 -g runs a program and
// prints every canonical move; the moves the reader tells (ReadOptions::
// on_move) must be those moves, in order, with the same end points (rs274
// prints 4 decimals: within 6e-5 in the program's units). On every program
// of the shared corpus rs274 accepts, and on seeded generated programs of
// parameters, expressions, subroutines, loops, branches and all three arc
// planes; a generated program rs274 refuses, the reader refuses too.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/random_program.hpp"
#include "support/rs274_canon.hpp"
#include "support/corpus.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/gcode.hpp"

namespace fs = std::filesystem;
using tpsmooth::Vec3;
using namespace tpsmooth;

namespace {

using tpsmooth::test::Canon;
using tpsmooth::test::Comparison;

const fs::path corpus = tpsmooth::test::corpus_dir;
using tpsmooth::test::corpus_programs;

Canon run_rs274(const fs::path& program) {
    return tpsmooth::test::canon_of(program, tpsmooth::test::scratch_dir("rs274-diff"), corpus / "tools.tbl");
}

Comparison compare(const std::string& text, const std::string& name, const Canon& canon) {
    return tpsmooth::test::compare_with_canon(text, name, canon);
}

std::string listed(const std::vector<std::string>& v) {
    std::string out;
    for (const std::string& s : v) out += "  " + s + "\n";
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

INSTANTIATE_TEST_SUITE_P(Real, ReaderAgainstRs274, ::testing::ValuesIn(corpus_programs()),
                         [](const auto& info) { return tpsmooth::test::test_name_of(info.param); });

std::string generated_program(unsigned seed) {
    std::mt19937 rng(seed);
    const tpsmooth::test::Choices choices{
        [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); },
        [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }};
    return tpsmooth::test::random_program(choices);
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

// LinuxCNC 2.9 leaves G1 in effect after G5 and G5.1: rs274 runs a line
// with axis words only as STRAIGHT_FEED, and refuses G5's I J P Q on it.
TEST(ReaderAgainstRs274, AnAxisOnlyLineAfterG5OrG51IsAStraightFeed) {
    const fs::path dir = tpsmooth::test::scratch_dir("rs274-after-g5");
    const std::string text = "G21 G90 G17 G94\nG0 X0 Y0 Z0\nG1 Z-1 F600\nG5 X10 Y10 I3 J0 P-3 Q-1\nX20 Y10\n"
                             "G5.1 X30 Y0 I5 J5\nX40 Y0\nG5 X50 Y5 I3 J0 P-3 Q-1\nG4 P0.1 X60 Y5\nM2\n";
    { std::ofstream(dir / "after.ngc") << text; }
    const Canon canon = run_rs274(dir / "after.ngc");
    ASSERT_EQ(canon.status, 0);
    const Comparison c = compare(text, "after.ngc", canon);
    EXPECT_EQ(c.matched, c.ours) << c.first_miss;
    EXPECT_EQ(c.matched, c.canon) << listed(c.passed_over);
    EXPECT_EQ(c.ours, 8u);  // G0, the plunge, three splines, the three lines after them

    const std::string bad = "G21 G90 G17 G94\nG0 X0 Y0 Z0\nG1 Z-1 F600\nG5 X10 Y10 I3 J0 P-3 Q-1\nX20 Y0 I3 J0 P-3 Q1\nM2\n";
    { std::ofstream(dir / "bad.ngc") << bad; }
    EXPECT_NE(run_rs274(dir / "bad.ngc").status, 0);
    try {
        (void)io::read_gcode(bad, "bad.ngc");
        ADD_FAILURE() << "I J P Q after G5 read";
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 5);
        EXPECT_EQ(e.column(), 8);
        EXPECT_NE(std::string(e.what()).find("I word with G1 (in effect after G5"), std::string::npos) << e.what();
    }
}

}  // namespace
