#pragma once
// The limits of a LinuxCNC machine from its INI file: [TRAJ]
// MAX_LINEAR_VELOCITY and MAX_LINEAR_ACCELERATION, [AXIS_X|Y|Z] MAX_VELOCITY
// and MAX_ACCELERATION (or the matching [JOINT_0|1|2] ones), [EMCMOT]
// SERVO_PERIOD (ns), [TRAJ] ARC_BLEND_OPTIMIZATION_DEPTH, in the units of
// [TRAJ] LINEAR_UNITS (mm or inch), returned in mm and s.

#include <string>
#include <string_view>

#include "tpsmooth/feed/linuxcnc.hpp"

namespace tpsmooth::io {

// `file_name` names the text in messages. Throws ParseError (FILE:LINE:COL).
feed::Machine read_machine_ini(std::string_view text, const std::string& file_name);
// Throws IoError, ParseError.
feed::Machine read_machine_ini_file(const std::string& path);

}  // namespace tpsmooth::io
