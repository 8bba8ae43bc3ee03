// libFuzzer target: the G-code reader, then the writer's output read back:
// in the G5 form with the same passes; in the default G1 form at all (its
// pass count is not yet checked: tests/fuzz/known/README.md).
#include <sstream>

#include "fuzz_support.hpp"
#include "tpsmooth/io/gcode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tpsmooth;
    // Control flow bounded low, so that a loop that never ends is found as
    // the error at its line within the fuzzer's time limit.
    const auto read = [](std::string_view text) {
        return io::read_gcode(text, "fuzz.ngc", {.max_expanded_lines = 100'000});
    };
    const int r = fuzz::read_write_read(data, size, read, [](std::ostream& out, const io::Program& p) {
        io::write_gcode(out, p, {.gcode_style = io::GcodeStyle::g5});
    });
    io::Program program;
    if (!fuzz::accepted([&] { program = read(fuzz::as_text(data, size)); })) return r;
    std::ostringstream out;
    io::write_gcode(out, program);
    try {
        (void)read(out.str());
    } catch (const Error& e) {
        fuzz::violated(std::string("written program (G1) does not read back: ") + e.what());
    }
    return r;
}
