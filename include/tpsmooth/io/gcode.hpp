#pragma once
// G-code, the LinuxCNC / RS274NGC dialect: reader (program -> passes and
// verbatim lines) and writer (G5 cubic segments, G5.2 NURBS or G1 polylines).

#include <iosfwd>
#include <string>
#include <string_view>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io {

// `file_name` is used in error messages only. Throws ParseError.
Program read_gcode(std::string_view text, const std::string& file_name, const ReadOptions& options = {});

// Writes a whole program (verbatim lines in place, passes as motion).
void write_gcode(std::ostream& out, const Program& program, const WriteOptions& options = {});

}  // namespace tpsmooth::io
