// DXF, public face: read_dxf, read_dxf_text and write_dxf over the parts in
// io/dxf/dxf_parts.hpp (scan, entities, reader, writer).
#include "tpsmooth/io/dxf.hpp"

#include <string>
#include <string_view>

#include "io/dxf/dxf_parts.hpp"
#include "tpsmooth/io/atomic_file.hpp"

namespace tpsmooth::io {

Program read_dxf(const std::string& path, const ReadOptions& options) {
    return read_dxf_text(read_file(path), path, options);
}

Program read_dxf_text(std::string_view text, const std::string& path, const ReadOptions&) {
    return detail::dxf::read_document(text, path);
}

void write_dxf(const std::string& path, const Program& program) {
    write_path_atomically(path, [&](const std::string& tmp) { detail::dxf::write_file(tmp, path, program); });
}

}  // namespace tpsmooth::io
