#include "tpsmooth/io/gcode.hpp"

#include "tpsmooth/error.hpp"

namespace tpsmooth::io {
// Placeholder until the reader lands.
Program read_gcode(std::string_view, const std::string& file_name, const ReadOptions&) {
    throw Unsupported(file_name + ": G-code reading is not implemented yet");
}
void write_gcode(std::ostream&, const Program&, const WriteOptions&) {
    throw Unsupported("G-code writing is not implemented yet");
}
}  // namespace tpsmooth::io
