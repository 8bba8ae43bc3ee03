// libFuzzer target: the tpsmooth-spline JSON reader, then the writer's output read back.
#include "fuzz_support.hpp"
#include "tpsmooth/io/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tpsmooth;
    io::Program program;
    if (!fuzz::accepted([&] { program = io::read_json(fuzz::as_text(data, size), "fuzz.json"); })) return 0;
    fuzz::check_program(program);
    fuzz::check_written_reads_back(
        program, [](std::ostream& out, const io::Program& p) { io::write_json(out, p); },
        [](const std::string& text) { return io::read_json(text, "written.json"); });
    return 0;
}
