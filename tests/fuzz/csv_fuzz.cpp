// libFuzzer target: the CSV point-list reader, then the writer's output read back.
#include "fuzz_support.hpp"
#include "tpsmooth/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tpsmooth;
    io::Program program;
    if (!fuzz::accepted([&] { program = io::read_csv(fuzz::as_text(data, size), "fuzz.csv"); })) return 0;
    fuzz::check_program(program);
    fuzz::check_written_reads_back(
        program, [](std::ostream& out, const io::Program& p) { io::write_csv(out, p); },
        [](const std::string& text) { return io::read_csv(text, "written.csv"); });
    return 0;
}
