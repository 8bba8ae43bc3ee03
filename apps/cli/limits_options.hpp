#pragma once
// The feed planner's flags, shared by every command that plans motion:
// --feed --accel --jerk (mm, s; the paper's defaults) and --resolution.

#include <CLI/CLI.hpp>

#include "tpsmooth/feed/limits.hpp"
#include "tpsmooth/feed/planner.hpp"

namespace tpsmooth::cli {

// --feed F (mm/s), --accel A (mm/s^2), --jerk J (mm/s^3): positive finite.
void add_limits_options(CLI::App& cmd, feed::FeedLimits& limits);
// --resolution: the largest arc-length step of the vlim samples (mm).
void add_plan_options(CLI::App& cmd, feed::PlanOptions& options);

}  // namespace tpsmooth::cli
