// libFuzzer target: the CSV point-list reader, then the writer's output read back.
#include "fuzz_support.hpp"
#include "tpsmooth/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tpsmooth;
    return fuzz::read_write_read(
        data, size, [](std::string_view text) { return io::read_csv(text, "fuzz.csv"); },
        [](std::ostream& out, const io::Program& p) { io::write_csv(out, p); });
}
