// libFuzzer target: the G-code reader, then the writer's output read back.
#include "fuzz_support.hpp"
#include "tpsmooth/io/gcode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tpsmooth;
    return fuzz::read_write_read(
        data, size, [](std::string_view text) { return io::read_gcode(text, "fuzz.ngc"); },
        [](std::ostream& out, const io::Program& p) { io::write_gcode(out, p); });
}
