#pragma once
// The controller model's time of a whole G-code program, rapids and dwells
// included, streamed: only the planner's segments are held, never the passes.

#include <cstddef>
#include <string>
#include <string_view>

#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/io/gcode.hpp"

namespace tpsmooth::io {

// The time of the program in file `path`; `motion_lines`: where to put the
// number of its lines that move the machine. Throws IoError and ParseError.
feed::ControllerTime gcode_file_time(const std::string& path, ReadOptions read, const feed::Machine& machine,
                                     std::size_t* motion_lines = nullptr);
// The same of a program's text (`path` names it in errors).
feed::ControllerTime gcode_text_time(std::string_view text, const std::string& path, ReadOptions read,
                                     const feed::Machine& machine, std::size_t* motion_lines = nullptr);

}  // namespace tpsmooth::io
