#pragma once
// The feed planner's flags, shared by every command that plans motion:
// --feed --accel --jerk (mm, s; the paper's defaults) and --resolution.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "tpsmooth/feed/limits.hpp"
#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/feed/planner.hpp"
#include "tpsmooth/io/format.hpp"

namespace tpsmooth::cli {

// --feed F (mm/s), --accel A (mm/s^2), --jerk J (mm/s^3): positive finite.
void add_limits_options(CLI::App& cmd, feed::FeedLimits& limits);
// --resolution: the largest arc-length step of the vlim samples (mm).
void add_plan_options(CLI::App& cmd, feed::PlanOptions& options);

// --planner linuxcnc|scurve and --machine FILE.ini: whose time a command
// reports. linuxcnc (the default for G-code) is the model of LinuxCNC 2.9's
// planner (feed/linuxcnc.hpp) under the INI's limits, or --feed and --accel
// as the path's and every axis's limits; both override the INI's.
struct ControllerOptions {
    std::string planner;  // empty: linuxcnc for G-code input, scurve otherwise
    std::string machine_file;
    const CLI::Option* feed = nullptr;
    const CLI::Option* accel = nullptr;

    bool linuxcnc(bool gcode_input) const { return planner.empty() ? gcode_input : planner == "linuxcnc"; }
    // The machine the model runs: throws IoError/ParseError for a bad INI.
    feed::Machine machine(const feed::FeedLimits& limits) const;
};
// Call after add_limits_options (it looks up --feed and --accel).
void add_controller_options(CLI::App& cmd, ControllerOptions& options);

}  // namespace tpsmooth::cli
