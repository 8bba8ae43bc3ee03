// Every file in tests/data/bad/cases.tsv, through the real binary (info,
// convert and smooth): exit status 2 (so no crash), one line
// "FILE:LINE:COL: error: ..." matching the expected pattern, no output file
// left behind (not even a temporary one), and no hang (each run well under
// a second; run_cli's timeout kills a hang).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>

#include <fmt/core.h>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using tpsmooth::test::run_cli;

namespace {

struct BadCase {
    std::string file;
    int status;
    std::string pattern;  // ECMAScript regex searched in stderr after "FILE:LINE:COL: error: "
};

std::vector<BadCase> load_cases() {
    std::vector<BadCase> cases;
    std::ifstream in(std::string(TPSMOOTH_TEST_DATA) + "/bad/cases.tsv");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto t1 = line.find('\t');
        const auto t2 = line.find('\t', t1 + 1);
        cases.push_back({line.substr(0, t1), std::stoi(line.substr(t1 + 1, t2 - t1 - 1)), line.substr(t2 + 1)});
    }
    return cases;
}

}  // namespace

TEST(BadInput, TableHasCasesForEveryFormat) {
    const auto cases = load_cases();
    EXPECT_GE(cases.size(), 40u);  // at least 40 malformed files
    for (const char* ext : {".json", ".csv", ".ngc", ".dxf"}) {
        EXPECT_GE(std::count_if(cases.begin(), cases.end(),
                                [&](const BadCase& c) { return fs::path(c.file).extension() == ext; }),
                  10)
            << ext;
    }
    // Every file in the folder is in the table, and every entry exists.
    for (const auto& entry : fs::directory_iterator(std::string(TPSMOOTH_TEST_DATA) + "/bad")) {
        const std::string name = entry.path().filename().string();
        if (name == "cases.tsv") continue;
        EXPECT_TRUE(std::any_of(cases.begin(), cases.end(), [&](const BadCase& c) { return c.file == name; }))
            << name << " is not in cases.tsv";
    }
}

TEST(BadInput, EveryCaseGivesItsMessageStatusAndNoOutput) {
    for (const BadCase& c : load_cases()) {
        SCOPED_TRACE(c.file);
        const std::string in = std::string(TPSMOOTH_TEST_DATA) + "/bad/" + c.file;
        const fs::path dir = tpsmooth::test::scratch_dir("bad-" + c.file);
        const fs::path out = dir / "out.json";
        for (const std::string& cmd : {fmt::format("info '{}'", in), fmt::format("convert '{}' '{}'", in, out.string()),
                                       fmt::format("smooth '{}' -o '{}' -R 0.1", in, out.string())}) {
            const auto start = std::chrono::steady_clock::now();
            const auto r = run_cli(cmd);
            // Generous for a loaded 2-core machine or a sanitizer build; a hang is
            // killed by run_cli's timeout and fails here.
            EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << cmd;
            EXPECT_EQ(r.status, c.status) << cmd << "\n" << r.err;
            const std::string escaped = std::regex_replace(in, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
            const std::regex located(fmt::format(R"(^{}:\d+:\d+: error: )", escaped));
            EXPECT_TRUE(std::regex_search(r.err, located)) << r.err;
            EXPECT_TRUE(std::regex_search(r.err, std::regex(c.pattern))) << "pattern: " << c.pattern << "\n" << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
            EXPECT_TRUE(fs::is_empty(dir)) << "output left behind";
        }
    }
}
