// libFuzzer target: the DXF reader (our scan, then dxflib) on text in memory.
#include "fuzz_support.hpp"
#include "tpsmooth/io/dxf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tpsmooth;
    io::Program program;
    if (!fuzz::accepted([&] { program = io::read_dxf_text(fuzz::as_text(data, size), "fuzz.dxf"); })) return 0;
    fuzz::check_program(program);
    return 0;
}
