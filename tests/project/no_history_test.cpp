// The tree speaks of the product: no development history in the README, the
// docs, the code, the tests or the benches (no "session", no issue numbers).
// Changes belong in CHANGELOG.md, measurements in docs/benchmarks.md and the
// commit messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

TEST(Project, NoDevelopmentHistoryInTheTree) {
    const fs::path root = TPSMOOTH_SOURCE_DIR;
    const std::regex history(R"(\bsessions?\b|\bissues?\s*#?\s*[0-9]+)", std::regex::icase);
    int files = 0;
    std::vector<fs::path> places{root / "README.md"};
    for (const char* dir : {"docs", "src", "include", "apps", "tests", "bench", "examples", "cmake"})
        places.push_back(root / dir);
    for (const fs::path& place : places) {
        std::vector<fs::path> found;
        if (fs::is_regular_file(place)) found.push_back(place);
        if (fs::is_directory(place))
            for (const auto& e : fs::recursive_directory_iterator(place))
                if (e.is_regular_file()) found.push_back(e.path());
        for (const fs::path& f : found) {
            const std::string ext = f.extension().string();
            if (ext != ".md" && ext != ".hpp" && ext != ".cpp" && ext != ".py" && ext != ".sh" && ext != ".cmake" &&
                ext != ".txt" && ext != ".ngc")
                continue;
            if (f.filename() == "no_history_test.cpp") continue;  // its own pattern
            std::ifstream in(f);
            std::string line;
            for (int n = 1; std::getline(in, line); ++n) {
                std::smatch m;
                if (std::regex_search(line, m, history))
                    ADD_FAILURE() << f.lexically_relative(root).string() << ":" << n << ": \"" << m.str() << "\"";
            }
            ++files;
        }
    }
    EXPECT_GT(files, 100);
}
