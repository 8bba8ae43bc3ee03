#pragma once
// CSV point lists: "x,y" or "x,y,z" per line, an optional header line (the
// first line, when it is not numeric), '#' comment lines. An empty line ends
// a pass: several blocks are several passes. Each block is interpolated by a
// cubic B-spline through its points (chord-length parameters).
// Writing lists, for each pass, the curve points at its breakpoints: exact for
// splines that came from CSV (they pass through those points with those
// parameters), a re-interpolation for any other spline.

#include <iosfwd>
#include <string>
#include <string_view>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io {

// Throws ParseError.
Program read_csv(std::string_view text, const std::string& file_name);
void write_csv(std::ostream& out, const Program& program);

}  // namespace tpsmooth::io
