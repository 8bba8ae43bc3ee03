// The fuzz targets' own checks, replayed by the ordinary test suite (g++, no
// libFuzzer) on the committed seed corpus and on every input a fuzzer ever
// crashed on (tests/fuzz/regressions): a bug found once stays fixed even
// where clang is not installed. A violated check aborts the test binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#define LLVMFuzzerTestOneInput fuzz_gcode_one
#include "gcode_fuzz.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_dxf_one
#include "dxf_fuzz.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_json_one
#include "json_fuzz.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_csv_one
#include "csv_fuzz.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_smooth_one
#include "smooth_fuzz.cpp"
#undef LLVMFuzzerTestOneInput

namespace {

namespace fs = std::filesystem;
using Target = int (*)(const std::uint8_t*, std::size_t);

// Every file of tests/fuzz/corpus/NAME and tests/fuzz/regressions/NAME.
std::vector<fs::path> inputs_of(const std::string& name) {
    std::vector<fs::path> files;
    for (const char* kind : {"corpus", "regressions"}) {
        const fs::path dir = fs::path(TPSMOOTH_SOURCE_DIR) / "tests" / "fuzz" / kind / name;
        if (!fs::is_directory(dir)) continue;
        for (const auto& entry : fs::directory_iterator(dir))
            if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::size_t replay(const std::string& name, Target target) {
    const std::vector<fs::path> files = inputs_of(name);
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        std::ifstream in(file, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        EXPECT_EQ(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
    }
    return files.size();
}

// The corpus holds a few dozen seeds per target; fewer means it went missing.
TEST(FuzzReplay, Gcode) { EXPECT_GE(replay("gcode", fuzz_gcode_one), 20u); }
TEST(FuzzReplay, Dxf) { EXPECT_GE(replay("dxf", fuzz_dxf_one), 20u); }
TEST(FuzzReplay, Json) { EXPECT_GE(replay("json", fuzz_json_one), 20u); }
TEST(FuzzReplay, Csv) { EXPECT_GE(replay("csv", fuzz_csv_one), 20u); }
TEST(FuzzReplay, Smooth) { EXPECT_GE(replay("smooth", fuzz_smooth_one), 20u); }

}  // namespace
