// Real programs of public projects (shared/corpus/real, read from there):
// every one LinuxCNC's rs274 accepts (with the corpus's tool table) is
// smoothed at R = 0.05 mm, in the default style and as arcs, with exit 0; rs274 accepts the output; LinuxCNC's
// own geometry of the output lies within R of the input's and the input's
// within R of the output's (nothing shrinks or collapses); every comment of
// the input is in the output; every line outside the replaced passes comes
// out as it went in, in order; every arc written passes Grbl's radius
// check. Every program rs274 refuses is refused with
// exit 2 at the line rs274 names, and nothing is written.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/gcode/lexer.hpp"
#include "support/preview_geometry.hpp"
#include "support/rs274.hpp"
#include "support/corpus.hpp"
#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using namespace tpsmooth::test;
using tpsmooth::Vec3;

namespace {

const fs::path corpus = tpsmooth::test::corpus_dir;
using tpsmooth::test::corpus_programs;
constexpr double R = 0.05;


std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        out.push_back(line);
    }
    return out;
}

struct Rs274Run {
    int status = -1;
    std::string err;
};

Rs274Run rs274_on(const fs::path& program, const fs::path& work) {
    const std::string cmd = "cd '" + work.string() + "' && timeout 300 /usr/bin/rs274 -t '" +
                            (corpus / "tools.tbl").string() + "' -g '" + program.string() +
                            "' canon.txt </dev/null >rs274.out 2>rs274.err";
    const int raw = system_one_rs274(cmd);
    Rs274Run r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.err = slurp(work / "rs274.err");
    return r;
}

CliResult smooth_cli(const std::string& args) {
    const fs::path dir = scratch_dir("corpus-cli");
    const std::string cmd = "timeout 1200 '" TPSMOOTH_CLI "' " + args + " >'" + (dir / "out").string() + "' 2>'" +
                            (dir / "err").string() + "' </dev/null";
    const int raw = std::system(cmd.c_str());
    CliResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir / "out");
    r.err = slurp(dir / "err");
    return r;
}

// The comments of a program's lines, as written.
std::multiset<std::string> comments_of(const std::vector<std::string>& lines) {
    std::multiset<std::string> out;
    for (const std::string& line : lines) {
        for (std::size_t i = 0; i < line.size(); ++i) {
            if (line[i] == ';') {
                out.insert(line.substr(i));
                break;
            }
            if (line[i] != '(') continue;
            const std::size_t close = line.find(')', i);
            if (close == std::string::npos) break;
            out.insert(line.substr(i, close - i + 1));
            i = close;
        }
    }
    return out;
}

// A corpus program and the --gcode-style it is written in.
class Corpus : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(Corpus, SmoothedWithinRAndNothingLost) {
    ASSERT_TRUE(fs::exists(corpus)) << corpus << ": the shared corpus of real programs is missing";
    const auto& [name, style] = GetParam();
    const fs::path in = corpus / name;
    const fs::path work = scratch_dir("corpus-" + name + "-" + style);
    const Rs274Run original = rs274_on(in, work);
    const fs::path out = work / ("smoothed" + in.extension().string());
    const fs::path json = work / "report.json";
    const CliResult r =
        smooth_cli("smooth '" + in.string() + "' -o '" + out.string() + "' -R 0.05 --json --gcode-style " + style);
    { std::ofstream(json) << r.out; }

    if (original.status != 0) {
        // Refused by LinuxCNC: refused here, at the line rs274 names (it
        // prints the line's text after its message).
        const std::vector<std::string> err = lines_of(original.err);
        ASSERT_GE(err.size(), 2u) << original.err;
        const std::string bad = err[err.size() - 1];
        const std::vector<std::string> text = lines_of(slurp(in));
        std::size_t line = 0;
        for (std::size_t k = 0; k < text.size() && line == 0; ++k) {
            std::string t = text[k];
            t.erase(0, t.find_first_not_of(" \t"));
            if (t == bad) line = k + 1;
        }
        ASSERT_NE(line, 0u) << "rs274's line not found: " << bad;
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find(in.string() + ":" + std::to_string(line) + ":"), std::string::npos)
            << "rs274: " << original.err << "tpsmooth: " << r.err;
        EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
        return;
    }
    ASSERT_EQ(r.status, 0) << r.err;

    // LinuxCNC accepts the output.
    const Rs274Run written = rs274_on(out, work);
    EXPECT_EQ(written.status, 0) << written.err;

    // Its geometry within R of the input's, both ways.
    const std::string dump_in = preview_dump(in, work);
    const std::string dump_out = preview_dump(out, work);
    ASSERT_FALSE(dump_in.empty()) << "preview of the input failed";
    ASSERT_FALSE(dump_out.empty()) << "preview of the output failed";
    const auto seg_in = feed_segments(dump_in);
    const auto seg_out = feed_segments(dump_out);
    const SegmentGrid grid_in(seg_in, 2 * R);
    // Sampled R/10 apart, a sample's distance is within R/20 of the
    // distance between samples; 1e-6 mm for the dump's 9 digits.
    EXPECT_LE(largest_distance(seg_out, grid_in, R / 10), R + 1e-6) << "output leaves the band";
    // Every point of the input within R of the output, but near a corner
    // rounded within R (its tip is R / cos(turn/2) from the arc).
    EXPECT_LE(uncovered_beyond_rounding(seg_in, seg_out, R, R / 10), 1e-6) << "input not covered: a pass shrank";
    if (style == "arcs") {
        // Every arc tpsmooth wrote passes Grbl's radius check (ends' radii
        // within 0.005 mm), so LinuxCNC's too (0.028 mm by default).
        const auto in_arcs = arc_radius_mismatches(dump_in), out_arcs = arc_radius_mismatches(dump_out);
        const double in_worst = in_arcs.empty() ? 0.0 : *std::max_element(in_arcs.begin(), in_arcs.end());
        for (const double d : out_arcs) EXPECT_LE(d, std::max(0.005, in_worst));
    }

    // Every comment kept.
    const std::vector<std::string> in_lines = lines_of(slurp(in)), out_lines = lines_of(slurp(out));
    const auto in_comments = comments_of(in_lines), out_comments = comments_of(out_lines);
    for (const std::string& c : in_comments)
        EXPECT_GE(out_comments.count(c), in_comments.count(c)) << "comment lost: " << c;

    // Lines outside the replaced passes, in order, as they were.
    const nlohmann::json report = nlohmann::json::parse(r.out);
    std::vector<bool> replaced(in_lines.size() + 2, false);
    for (const auto& p : report.at("passes")) {
        if (p.at("unchanged").get<bool>()) continue;
        const auto first = p.at("lines").at(0).get<std::size_t>(), last = p.at("lines").at(1).get<std::size_t>();
        for (std::size_t k = first; k <= last && k < replaced.size(); ++k) replaced[k] = true;
    }
    std::size_t at = 0;
    for (std::size_t k = 0; k < in_lines.size(); ++k) {
        if (replaced[k + 1]) continue;
        while (at < out_lines.size() && out_lines[at] != in_lines[k]) ++at;
        ASSERT_LT(at, out_lines.size()) << "line " << k + 1 << " not in the output in order: " << in_lines[k];
        ++at;
    }
    // CRLF kept on the lines copied.
    const std::string in_text = slurp(in);
    if (in_text.find("\r\n") != std::string::npos) {
        EXPECT_NE(slurp(out).find("\r\n"), std::string::npos) << "CRLF lost";
    }
}

INSTANTIATE_TEST_SUITE_P(Real, Corpus,
                         ::testing::Combine(::testing::ValuesIn(corpus_programs()), ::testing::Values("auto", "arcs")),
                         [](const auto& info) {
                             return tpsmooth::test::test_name_of(std::get<0>(info.param)) + "_" +
                                    std::get<1>(info.param);
                         });

}  // namespace
