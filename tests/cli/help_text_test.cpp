// Every --help and every kind of usage error, read whole through the real
// binary: none may show the parser's own vocabulary (CLI11's type names such
// as TEXT:FILE, UINT or FLOAT:POSITIVE, its labels REQUIRED and Excludes,
// mapped sets like {auto->0,g1->1}, "At Most 1 required but received 2").
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using tpsmooth::test::run_cli;

namespace {

const std::vector<std::string> parser_words{
    "ENUM", "->", "UINT", "INT in [", " INT", "FLOAT", "TEXT", "BOOLEAN", "POSITIVE", "NONNEGATIVE", "REQUIRED",
    "Excludes", "Needs:", "At Most", "At least", "OR {", "FAILED", "Could not convert", "18446744073709551615",
    ".000000", "{", "}"};

// The first word of the parser's vocabulary in `text`, or "".
std::string parser_word_in(const std::string& text) {
    for (const std::string& w : parser_words)
        if (text.find(w) != std::string::npos) return w;
    return {};
}

// The subcommands `tpsmooth --help` lists.
std::vector<std::string> subcommands() {
    const auto r = run_cli("--help");
    std::istringstream in(r.out);
    std::vector<std::string> names;
    bool listed = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("Subcommands:", 0) == 0) {
            listed = true;
        } else if (listed && line.size() > 2 && line[0] == ' ') {
            names.push_back(line.substr(2, line.find(' ', 2) - 2));
        } else if (listed && !line.empty()) {
            listed = false;
        }
    }
    return names;
}

}  // namespace

TEST(CliHelp, EveryHelpSpeaksInTheDomainsWords) {
    const std::vector<std::string> names = subcommands();
    EXPECT_EQ(names, (std::vector<std::string>{"info", "eval", "convert", "analyze", "profile", "smooth", "cases",
                                               "bench"}));
    std::vector<std::string> calls{"--help", ""};
    for (const std::string& name : names) calls.push_back(name + " --help");
    for (const std::string& call : calls) {
        const auto r = run_cli(call);
        SCOPED_TRACE("tpsmooth " + call);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("Usage: tpsmooth"), std::string::npos) << r.out;
        EXPECT_EQ(parser_word_in(r.out), "") << r.out;
    }
    // Values named as the user types them.
    const std::string smooth = run_cli("smooth --help").out;
    for (const char* shown : {"--gcode-style auto|g1|g5|g5.2|arcs", "--method paper|optimal", "-j,--jobs N",
                              "-R,--tolerance NUMBER (required)", "--feed NUMBER=400", "(not with --free-ends)"})
        EXPECT_NE(smooth.find(shown), std::string::npos) << shown << "\n" << smooth;
}

TEST(CliHelp, EveryKindOfUsageErrorSpeaksInTheDomainsWords) {
    const std::string in = "'" TPSMOOTH_TEST_DATA "/good/quarter.json'";
    const fs::path dir = tpsmooth::test::scratch_dir("help-text");
    const std::string out = fmt::format("'{}'", (dir / "out.json").string());
    const std::string smooth = "smooth " + in + " -o " + out + " -R 0.1 ";
    const std::vector<std::string> mistakes{
        // unknown options and arguments
        "--bogus", "frobnicate", smooth + "--bogus", "info " + in + " --bogus", "info " + in + " " + in,
        "bench --bogus", "cases",
        // values outside a set
        smooth + "--method fast", smooth + "--gcode-style g7", smooth + "--controller fanuc",
        smooth + "--planner fast", smooth + "--format xyz", smooth + "--to xyz", "bench --methods fast",
        "analyze " + in + " --planner x",
        // whole numbers out of range or not whole
        smooth + "--jobs 0", smooth + "--jobs 99999999999999999999", smooth + "--jobs -2", smooth + "--max-memory 0",
        smooth + "--precision 0", smooth + "--precision 1.5", smooth + "--refine 17", smooth + "--curvature-rounds 101",
        smooth + "--max-iterations 0", "eval " + in + " --pass -1 --samples 3", "eval " + in + " --pass 0 --samples 3",
        "eval " + in + " --samples 0", "profile " + in + " --pass 0", "info " + in + " --break-angle 200",
        // numbers that are not numbers, or not positive
        smooth + "--alpha abc", "smooth " + in + " -o " + out + " -R -1", "bench --tolerances 0.1,abc",
        // options that exclude each other, given twice, without their value, a flag given a value, missing
        smooth + "--fix-ends --free-ends", "eval " + in + " --samples 3 --at 0.5", smooth + "-R 0.2",
        "eval " + in + " --samples 3 --samples 4", smooth + "--report", smooth + "--fix-ends=maybe",
        "smooth " + in + " -o " + out, "smooth " + in + " -R 0.1", "eval " + in};
    for (const std::string& args : mistakes) {
        const auto r = run_cli(args);
        SCOPED_TRACE("tpsmooth " + args);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(r.err.rfind("tpsmooth: error: ", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(parser_word_in(r.err), "") << r.err;
    }
}
