// The streaming G-code reader and writer (io/gcode.hpp): the same items and
// the same text as the whole-program functions, lines cut anywhere by the
// chunks, and the limits that keep huge inputs from filling memory.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "support/programs.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/io/gcode.hpp"

using namespace tpsmooth;
using namespace tpsmooth::io;

namespace {

// Reads `text` through the streaming reader with the given chunk size and
// writes it back through the streaming writer; `program` collects the items.
std::string stream_round_trip(const std::string& text, std::size_t chunk, Program& program) {
    std::istringstream in(text);
    std::ostringstream out;
    GcodeItemWriter writer(out, {.gcode_style = GcodeStyle::g5});
    std::size_t last_bytes = 0;
    read_gcode(
        in, "t.ngc", {},
        [&](GcodeItem&& item) {
            if (auto* v = std::get_if<VerbatimLine>(&item)) {
                writer.verbatim(v->text, v->role);
                program.items.emplace_back(*v);
            } else {
                const Pass& p = std::get<Pass>(item);
                writer.pass(p);
                program.items.emplace_back(PassRef{program.passes.size()});
                program.passes.push_back(p);
            }
        },
        [&](std::size_t bytes) {
            EXPECT_GT(bytes, last_bytes);
            last_bytes = bytes;
        },
        chunk);
    writer.finish();
    EXPECT_EQ(last_bytes, text.size());
    return out.str();
}

std::string whole(const Program& p) {
    std::ostringstream out;
    write_gcode(out, p, {.gcode_style = GcodeStyle::g5});
    return out.str();
}

void expect_same_items(const Program& a, const Program& b) {
    ASSERT_EQ(a.items.size(), b.items.size());
    ASSERT_EQ(a.passes.size(), b.passes.size());
    for (std::size_t k = 0; k < a.items.size(); ++k) {
        ASSERT_EQ(a.items[k].index(), b.items[k].index()) << k;
        if (const auto* v = std::get_if<VerbatimLine>(&a.items[k])) {
            EXPECT_EQ(v->text, std::get<VerbatimLine>(b.items[k]).text) << k;
        }
    }
    for (std::size_t i = 0; i < a.passes.size(); ++i) {
        EXPECT_EQ(a.passes[i].source_line, b.passes[i].source_line);
        EXPECT_EQ(a.passes[i].source_line_end, b.passes[i].source_line_end);
        EXPECT_EQ(a.passes[i].path.control_points(), b.passes[i].path.control_points());
        EXPECT_EQ(a.passes[i].programmed.has_value(), b.passes[i].programmed.has_value());
    }
}

// An inline program with CR LF ends, comments inside and after a pass, a
// pure-Z move relying on the modal G1 after a pass written as G5, and no
// newline at the end.
const char* const mixed =
    "G21 G90 G17\r\n"
    "G0 X0 Y0\r\n"
    "G1 Z-1 F200\r\n"
    "G1 X1 Y0.1 F600\r\n"
    "(inside)\r\n"
    "X2 Y0.3\r\n"
    "X3 Y0.2\r\n"
    "X4 Y0\r\n"
    "(after)\r\n"
    "Z5\r\n"
    "M2";

}  // namespace

// Given every bundled program and an inline one, read through the streaming
// reader in chunks of 1, 7 and 4096 bytes, then the items are those of the
// whole-text reader and the streaming writer's text is write_gcode's.
TEST(GcodeStream, SameItemsAndTextAsTheWholeProgramFunctions) {
    std::vector<std::pair<std::string, std::string>> inputs{{"mixed", mixed}};
    for (const std::string& file : test::bundled_programs()) inputs.emplace_back(file, test::slurp(file));
    for (const auto& [name, text] : inputs) {
        SCOPED_TRACE(name);
        const Program expected = read_gcode(text, "t.ngc");
        ASSERT_FALSE(expected.passes.empty());
        for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{4096}}) {
            SCOPED_TRACE(chunk);
            Program got;
            const std::string out = stream_round_trip(text, chunk, got);
            expect_same_items(expected, got);
            EXPECT_EQ(out, whole(expected));
        }
    }
}

// Given a pass written as G5 followed by a comment and a line that moves by
// the modal G1 (`Z5`), then the bare G1 that restores the mode comes right
// after the pass, before the comment, as in the whole-program writer.
TEST(GcodeStream, HeldLinesAfterAPassKeepTheirPlace) {
    Program got;
    const std::string out = stream_round_trip(mixed, 3, got);
    EXPECT_NE(out.find("\nG1\n(after)\nZ5\nM2\n"), std::string::npos) << out;
}

// Given a line longer than the limit, then the reader stops at it with
// FILE:LINE:COL (the column just past the limit), streaming or not, and the
// streaming reader does so before holding the whole line.
TEST(GcodeStream, LineLongerThanTheLimitIsAClearError) {
    ReadOptions o;
    o.max_line_length = 100;
    const std::string text = "G21\n(" + std::string(500, 'x') + ")\nM2\n";
    try {
        read_gcode(text, "t.ngc", o);
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 2);
        EXPECT_EQ(e.column(), 101);
        EXPECT_NE(std::string(e.what()).find("line longer than 100 characters"), std::string::npos) << e.what();
    }
    std::istringstream in(text);
    std::size_t lines = 0;
    try {
        read_gcode(in, "t.ngc", o, [&](GcodeItem&&) { ++lines; }, {}, 16);
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 2);
        EXPECT_EQ(e.column(), 101);
    }
    EXPECT_EQ(lines, 1u) << "only G21 was complete";
}

// Given a pass of 10 moves and a bound of 5 moves per pass, then the reader
// stops at the sixth move, naming the pass's first line and the bound.
TEST(GcodeStream, PassLongerThanTheBoundIsAClearError) {
    std::string text = "G21 G90\nG0 X0 Y0\nG1 X0.5 Y0 F100\n";
    for (int k = 2; k <= 10; ++k) text += fmt::format("X{} Y{}\n", 0.5 * k, 0.01 * (k % 2));
    ReadOptions o;
    o.max_pass_moves = 5;
    try {
        read_gcode(text, "t.ngc", o);
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 8) << e.what();
        EXPECT_NE(std::string(e.what()).find("pass starting at line 3 has more than 5 moves"), std::string::npos)
            << e.what();
    }
    o.max_pass_moves = 10;
    EXPECT_EQ(read_gcode(text, "t.ngc", o).passes.size(), 1u);
}

// Given a file larger than the bound of a whole-file read, then read_file
// refuses it with the sizes instead of reading it.
TEST(GcodeStream, WholeFileReadHasABound) {
    const auto dir = test::scratch_dir("read-bound");
    const auto path = (dir / "big.ngc").string();
    std::ofstream(path) << std::string(3 << 20, ';');
    try {
        read_file(path, std::size_t{2} << 20);
        FAIL() << "no error";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("file of 3 MiB or more, expected at most 2 MiB"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(read_file(path, std::size_t{4} << 20).size(), std::size_t{3} << 20);
}
