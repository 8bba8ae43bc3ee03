// make_raster LINES FILE: writes the scale benchmark's generated G1 raster
// (bench/raster_program.hpp) for timing `tpsmooth smooth` end to end.
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "raster_program.hpp"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: make_raster LINES FILE\n");
        return 2;
    }
    const auto lines = std::strtoull(argv[1], nullptr, 10);
    std::ofstream out(argv[2], std::ios::binary);
    out << tpsmooth::bench::raster_program(static_cast<std::size_t>(lines));
    return out ? 0 : 1;
}
