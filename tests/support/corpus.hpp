#pragma once
// The shared corpus of real programs (../shared/corpus/real, read from
// there, never copied): its folder and its G-code programs.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

namespace tpsmooth::test {

inline const std::filesystem::path corpus_dir =
    std::filesystem::path(TPSMOOTH_SOURCE_DIR) / ".." / "shared" / "corpus" / "real";

// The file names of its programs (.ngc, .nc), sorted; {"missing"} when the
// folder is not there, so that the tests made of it fail saying so.
inline std::vector<std::string> corpus_programs() {
    if (!std::filesystem::exists(corpus_dir)) return {"missing"};
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(corpus_dir)) {
        const std::string ext = e.path().extension().string();
        if (ext == ".ngc" || ext == ".nc") out.push_back(e.path().filename().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

// A test name made of a file name (letters and digits only).
inline std::string test_name_of(std::string name) {
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

}  // namespace tpsmooth::test
