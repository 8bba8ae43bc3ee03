#pragma once
// DXF through dxflib: SPLINE entities (exact), LWPOLYLINE / POLYLINE / LINE
// chains (interpolated); writes SPLINE entities.
// Units: $INSUNITS 1 (inch) is converted to mm, 0 or absent is read as mm;
// the foot, cm, m, microinch, mil, micron and decimetre codes are converted
// too, any other code is a ParseError. Polylines with bulges keep their
// lines and arcs (arcs within tol::arc_to_cubic); without bulges they are
// interpolated through their vertices. Entities inside BLOCKS are ignored.
// Writing: R2000 (AC1015), $INSUNITS 4, numbers in shortest round-trip form.

#include <string>
#include <string_view>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io {

// Throws ParseError (the line of the offending group code) or IoError.
Program read_dxf(const std::string& path, const ReadOptions& options = {});
// The same from text in memory; `file_name` is used in error messages only.
Program read_dxf_text(std::string_view text, const std::string& file_name, const ReadOptions& options = {});

// Writes every pass as a SPLINE entity, atomically. Throws IoError.
void write_dxf(const std::string& path, const Program& program);

}  // namespace tpsmooth::io
