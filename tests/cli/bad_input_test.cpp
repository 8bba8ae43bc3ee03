// Every file in tests/data/bad/cases.tsv, through the real binary: exit
// status 2, "FILE:LINE:COL: error: ..." matching the expected pattern, and no
// output file left behind (not even a temporary one).
#include <gtest/gtest.h>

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
    EXPECT_GE(cases.size(), 20u);
    for (const char* ext : {".json", ".csv", ".ngc", ".dxf"}) {
        EXPECT_TRUE(std::any_of(cases.begin(), cases.end(),
                                [&](const BadCase& c) { return fs::path(c.file).extension() == ext; }))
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
        for (const std::string& cmd : {fmt::format("info '{}'", in), fmt::format("convert '{}' '{}'", in, out.string())}) {
            const auto r = run_cli(cmd);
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
