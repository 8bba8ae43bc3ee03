#include "tpsmooth/io/dxf.hpp"

#include "tpsmooth/error.hpp"

namespace tpsmooth::io {
// Placeholder until the reader lands.
Program read_dxf(const std::string& path, const ReadOptions&) {
    throw Unsupported(path + ": DXF reading is not implemented yet");
}
void write_dxf(const std::string&, const Program&) { throw Unsupported("DXF writing is not implemented yet"); }
}  // namespace tpsmooth::io
