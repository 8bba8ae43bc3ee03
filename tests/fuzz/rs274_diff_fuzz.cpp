// libFuzzer target with LinuxCNC's interpreter as the oracle: the fuzzer's
// bytes choose a program of the language the reader follows (parameters,
// expressions, a subroutine, loops, branches, arcs in three planes;
// tests/support/random_program.hpp), rs274 -g runs it, and the reader must
// agree: refuse what rs274 refuses, and otherwise tell every move rs274
// makes, in order, at the same end point. rs274 is a process per input
// (tens of inputs a second), so the target explores structure, not bytes.
#include <fuzzer/FuzzedDataProvider.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.hpp"
#include "support/random_program.hpp"
#include "support/rs274_canon.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tpsmooth;
    FuzzedDataProvider bytes(data, size);
    const test::Choices choices{[&](int n) { return bytes.ConsumeIntegralInRange<int>(0, n - 1); },
                                [&](double a, double b) { return a + (b - a) * bytes.ConsumeProbability<double>(); }};
    const std::string text = test::random_program(choices, 1 + bytes.ConsumeIntegralInRange<int>(0, 15));
    namespace fs = std::filesystem;
    static const fs::path work = fs::temp_directory_path() / ("tpsmooth-rs274-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(work);
    { std::ofstream(work / "gen.ngc") << text; }
    const test::Canon canon = test::canon_of(work / "gen.ngc", work);
    test::Comparison c;
    try {
        c = test::compare_with_canon(text, "gen.ngc", canon, {.max_expanded_lines = 100'000});
    } catch (const ParseError& e) {
        if (canon.status == 0) fuzz::violated(std::string("rs274 runs it, the reader refuses: ") + e.what() + "\n" + text);
        return 0;
    }
    if (canon.status != 0) fuzz::violated("rs274 refuses it, the reader reads it:\n" + text);
    if (c.matched != c.ours) fuzz::violated("a move the reader tells is not rs274's: " + c.first_miss + "\n" + text);
    if (c.matched != c.canon) {
        std::string missed;
        for (const std::string& m : c.passed_over) missed += "  " + m + "\n";
        fuzz::violated("a move rs274 makes is not told by the reader:\n" + missed + text);
    }
    return 0;
}
