#pragma once
// CSV point lists: "x,y" or "x,y,z" per line, an optional header line; the
// points are interpolated by a cubic B-spline (chord-length parameters).
// Writing samples nothing: it lists the control points? No: it writes the
// points the spline passes through at its knots (see csv.cpp).

#include <iosfwd>
#include <string>
#include <string_view>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io {

Program read_csv(std::string_view text, const std::string& file_name);
void write_csv(std::ostream& out, const Program& program);

}  // namespace tpsmooth::io
