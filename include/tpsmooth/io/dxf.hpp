#pragma once
// DXF through dxflib: SPLINE entities (exact), LWPOLYLINE / POLYLINE / LINE
// chains (interpolated); writes SPLINE entities.

#include <string>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io {

// Throws ParseError (the line of the offending group code) or IoError.
Program read_dxf(const std::string& path, const ReadOptions& options = {});

// Writes every pass as a SPLINE entity, atomically. Throws IoError.
void write_dxf(const std::string& path, const Program& program);

}  // namespace tpsmooth::io
