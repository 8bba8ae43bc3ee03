// Command-line mistakes table-driven through the real
// binary: an unknown flag or subcommand, a value that is not a number, a
// missing argument or required option, a number <= 0, infinite or NaN where
// a positive finite one is needed -- for every subcommand that takes them.
// Each exits 2 with exactly one line on stderr that names the flag (or
// argument) and points to --help, and leaves no output file behind.
#include <gtest/gtest.h>

#include <filesystem>

#include <fmt/core.h>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using tpsmooth::test::run_cli;

namespace {

struct Mistake {
    std::string args;   // after the binary; {in} is a good input, {out} an output in a scratch folder
    std::string names;  // what the one line must name
};

// Positive finite options: each bad value, for every subcommand that has the option.
std::vector<Mistake> bad_numbers(const std::string& command, const std::string& flag) {
    std::vector<Mistake> out;
    for (const char* v : {"0", "-1", "-0", "nan", "NaN", "inf", "-inf", "1e400", "abc", "1.5mm", "''"})
        out.push_back({fmt::format("{} {} {}", command, flag, v), flag});
    out.push_back({fmt::format("{} {}", command, flag), flag});  // missing value (flag last)
    return out;
}

std::vector<Mistake> table() {
    std::vector<Mistake> t{
        {"frobnicate", "frobnicate"},
        {"--bogus", "--bogus"},
        {"-x", "-x"},
        // info
        {"info", "FILE"},
        {"info {in} --bogus", "--bogus"},
        {"info {in} --precision abc", "--precision"},
        {"info {in} --precision 0", "--precision"},
        {"info {in} --precision 1.5", "--precision"},
        {"info {in} --precision", "--precision"},
        {"info {in} --format xyz", "--format"},
        {"info {in} --break-angle nan", "--break-angle"},
        {"info {in} --break-angle -5", "--break-angle"},
        {"info {in} {in}", "{in}"},
        // eval
        {"eval {in}", "--samples"},
        {"eval {in} --samples abc", "--samples"},
        {"eval {in} --samples 0", "--samples"},
        {"eval {in} --samples", "--samples"},
        {"eval {in} --samples -3", "--samples"},
        {"eval {in} --at 0,abc", "--at"},
        {"eval {in} --at nan", "--at"},
        {"eval {in} --at inf", "--at"},
        {"eval {in} --pass x --samples 3", "--pass"},
        {"eval {in} --pass 0 --samples 3", "--pass"},
        {"eval {in} --samples 3 --at 0.5", "--samples"},
        // convert
        {"convert {in}", "OUT"},
        {"convert", "IN"},
        {"convert {in} {out} --gcode-style g7", "--gcode-style"},
        {"convert {in} {out} --controller fanuc", "--controller"},
        {"convert {in} {out} --to xyz", "--to"},
        {"convert {in} {out} --format xyz", "--format"},
        {"convert {in} {out} --bogus", "--bogus"},
        // analyze
        {"analyze", "FILE"},
        {"analyze {in} --precision -1", "--precision"},
        {"analyze {in} --bogus", "--bogus"},
        // profile
        {"profile {in} -o", "--output"},
        {"profile {in} -o {out} --pass abc", "--pass"},
        {"profile {in} -o {out} --pass 0", "--pass"},
        // smooth
        {"smooth {in} -R 0.1", "--output"},
        {"smooth {in} -o {out}", "--tolerance"},
        {"smooth -o {out} -R 0.1", "IN"},
        {"smooth {in} -o {out} -R 0.1 --method fast", "--method"},
        {"smooth {in} -o {out} -R 0.1 --jobs 0", "--jobs"},
        {"smooth {in} -o {out} -R 0.1 --jobs abc", "--jobs"},
        {"smooth {in} -o {out} -R 0.1 --alpha nan", "--alpha"},
        {"smooth {in} -o {out} -R 0.1 --alpha -1", "--alpha"},
        {"smooth {in} -o {out} -R 0.1 --accuracy nan", "--accuracy"},
        {"smooth {in} -o {out} -R 0.1 --accuracy 0", "--accuracy"},
        {"smooth {in} -o {out} -R 0.1 --max-iterations 0", "--max-iterations"},
        {"smooth {in} -o {out} -R 0.1 --max-iterations 1e3x", "--max-iterations"},
        {"smooth {in} -o {out} -R 0.1 --precision 0", "--precision"},
        {"smooth {in} -o {out} -R 0.1 --refine -1", "--refine"},
        {"smooth {in} -o {out} -R 0.1 --fix-ends --free-ends", "--fix-ends"},
        {"smooth {in} -o {out} -R 0.1 --bogus", "--bogus"},
        {"smooth {in} -o {out} -R 0.1 --fix-ends=maybe", "--fix-ends"},
        // standard input and output, folders, a report into a missing folder
        {"smooth - -o {out} -R 0.1", "'-' (standard input) is not read"},
        {"smooth {in} -o - -R 0.1", "'-' (standard output) is not written"},
        {"smooth {dir} -o {out} -R 0.1", "is a directory"},
        {"smooth {in} -o {dir} -R 0.1", "is a directory"},
        {"smooth {in} -o {out} -R 0.1 --report /nonexistent-folder/r.html", "--report"},
        {"smooth {in} -o {out} -R 0.1 --svg /nonexistent-folder/plots", "--svg"},
        {"info -", "'-' (standard input)"},
        // cases, bench
        {"cases", "DIR"},
        {"cases {outdir} --bogus", "--bogus"},
        {"bench --methods fast", "--methods"},
        {"bench --tolerances 0.1,abc", "--tolerances"},
        {"bench --tolerances 0", "--tolerances"},
        {"bench --tolerances nan", "--tolerances"},
        {"bench --tolerances -0.1", "--tolerances"},
        {"bench --tolerances inf", "--tolerances"},
        // finer than io::min_chord (1e-6 mm), a --resolution below 1e-3 mm
        {"convert {in} {out} --chord 1e-9", "--chord"},
        {"smooth {in} -o {out} -R 0.1 --chord 9.9e-7", "--chord"},
        {"analyze {in} --resolution 1e-6", "--resolution"},
        {"bench --resolution 0.0009", "--resolution"},
        // a corner tolerance is a distance: >= 0 and finite
        {"analyze {in} --corner-tolerance -0.01", "--corner-tolerance"},
        {"smooth {in} -o {out} -R 0.1 --corner-tolerance nan", "--corner-tolerance"},
        {"bench --corner-tolerance inf", "--corner-tolerance"},
    };
    for (const auto& [cmd, flag] : std::vector<std::pair<std::string, std::string>>{
             {"smooth {in} -o {out}", "--tolerance"},
             {"smooth {in} -o {out} -R 0.1", "--feed"},
             {"smooth {in} -o {out} -R 0.1", "--chord"},
             {"convert {in} {out}", "--chord"},
             {"analyze {in}", "--feed"},
             {"analyze {in}", "--accel"},
             {"analyze {in}", "--jerk"},
             {"analyze {in}", "--resolution"},
             {"profile {in} -o {out}", "--dt"},
             {"profile {in} -o {out}", "--jerk"},
             {"bench", "--accel"},
         })
        for (Mistake& m : bad_numbers(cmd, flag)) t.push_back(std::move(m));
    // -R is --tolerance's short name: the message names the option by its long name.
    for (Mistake& m : bad_numbers("smooth {in} -o {out}", "-R")) {
        m.names = "--tolerance";
        t.push_back(std::move(m));
    }
    return t;
}

std::string fill(std::string s, const std::string& key, const std::string& value) {
    for (auto at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
        s.replace(at, key.size(), value);
    return s;
}

}  // namespace

// No arguments at all: the help, not an error; and the help speaks plainly
// (no CLI11 internals such as "INT in [1 - 4096]" or "ENUM:value in {auto->0,...}").
TEST(CliUsage, NoArgumentsShowsTheHelpAndTheHelpSpeaksPlainly) {
    const auto r = run_cli("");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("smooth"), std::string::npos) << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const auto h = run_cli("smooth --help");
    EXPECT_EQ(h.status, 0);
    for (const char* leak : {" in [", "->0", "ENUM:", "OR {"}) EXPECT_EQ(h.out.find(leak), std::string::npos) << leak << "\n" << h.out;
    EXPECT_NE(h.out.find("--gcode-style auto|g1|g5|g5.2|arcs"), std::string::npos) << h.out;
}

TEST(CliUsage, EveryMistakeExitsTwoWithOneLineNamingTheFlagAndNoOutput) {
    const std::string in = TPSMOOTH_TEST_DATA "/good/quarter.json";
    int checked = 0;
    for (const Mistake& m : table()) {
        const fs::path dir = tpsmooth::test::scratch_dir("usage");
        const std::string args =
            fill(fill(fill(fill(m.args, "{in}", "'" + in + "'"), "{outdir}", "'" + (dir / "cases").string() + "'"),
                      "{out}", "'" + (dir / "out.json").string() + "'"),
                 "{dir}", "'" + dir.string() + "'");
        const auto r = run_cli(args);
        SCOPED_TRACE("tpsmooth " + args);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.rfind("tpsmooth: error: ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(fill(m.names, "{in}", in)), std::string::npos) << "should name " << m.names << ": " << r.err;
        EXPECT_NE(r.err.find("--help"), std::string::npos) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
        EXPECT_TRUE(fs::is_empty(dir)) << "output left behind";
        ++checked;
    }
    EXPECT_GE(checked, 150);
}
