#pragma once
// The tpsmooth-spline JSON format:
// {"format":"tpsmooth-spline","version":1,"units":"mm","degree":3,"knots":[...],
//  "control_points":[[x,y],...]}  or, for several passes, "paths":[{degree, knots, control_points},...].

#include <iosfwd>
#include <string>
#include <string_view>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io {

Program read_json(std::string_view text, const std::string& file_name);
void write_json(std::ostream& out, const Program& program);

}  // namespace tpsmooth::io
