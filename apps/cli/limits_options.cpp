#include "limits_options.hpp"

#include <algorithm>

#include <fmt/core.h>

#include "input.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/machine_ini.hpp"

namespace tpsmooth::cli {

void add_limits_options(CLI::App& cmd, feed::FeedLimits& limits) {
    cmd.add_option("--feed", limits.feed, "Feedrate limit F (mm/s)")->check(positive_finite)->capture_default_str();
    cmd.add_option("--accel", limits.accel, "Acceleration limit A (mm/s^2)")
        ->check(positive_finite)
        ->capture_default_str();
    cmd.add_option("--jerk", limits.jerk, "Jerk limit J (mm/s^3)")->check(positive_finite)->capture_default_str();
}

void add_plan_options(CLI::App& cmd, feed::PlanOptions& options) {
    // 1 um: finer steps only multiply the samples (280 mm at 1e-6 mm: 2.8e8
    // samples: still sampling after 20 s), and vlim's own rule (1 % of its
    // chord) already halves where it bends.
    constexpr double min_resolution = 1e-3;
    cmd.add_option("--resolution", options.sampling.resolution,
                   "Largest arc-length step between vlim samples (mm, >= 0.001); steps are also halved while "
                   "vlim leaves its chord by more than 1 %")
        ->check(positive_finite)
        ->check(at_least(min_resolution, "mm, the finest step"))
        ->capture_default_str();
    cmd.add_option("--corner-tolerance", options.sampling.corner_tolerance,
                   "How far a corner (a tangent discontinuity) may be rounded, as a controller blends it (mm; "
                   "LinuxCNC's G64 P): the speed there is that of the largest arc within it; 0 stops at corners")
        ->check(finite_number)
        ->check(at_least(0.0, "mm"))
        ->capture_default_str();
}

feed::Machine ControllerOptions::machine(const feed::FeedLimits& limits) const {
    feed::Machine m;
    const bool ini = !machine_file.empty();
    if (ini) m = io::read_machine_ini_file(machine_file);
    if (!ini || (feed != nullptr && feed->count() > 0)) {
        m.max_velocity = limits.feed;
        if (!ini) m.axis_velocity.setConstant(limits.feed);
    }
    if (!ini || (accel != nullptr && accel->count() > 0)) {
        m.max_acceleration = limits.accel;
        if (!ini) m.axis_acceleration.setConstant(limits.accel);
        m.axis_acceleration = m.axis_acceleration.cwiseMin(limits.accel);
    }
    feed::validate(m);
    return m;
}

void add_controller_options(CLI::App& cmd, ControllerOptions& options) {
    cmd.add_option("--planner", options.planner,
                   "Whose machining time: linuxcnc (a model of LinuxCNC 2.9's planner; the default for G-code) or "
                   "scurve (the paper's jerk-limited planner; the default for other inputs)")
        ->check(CLI::IsMember({"linuxcnc", "scurve"}));
    cmd.add_option("--machine", options.machine_file,
                   "LinuxCNC INI file whose [TRAJ], [AXIS_X|Y|Z] and [EMCMOT] limits the linuxcnc planner uses "
                   "(--feed and --accel override them)")
        ->check(CLI::ExistingFile);
    options.feed = cmd.get_option_no_throw("--feed");
    options.accel = cmd.get_option_no_throw("--accel");
}

}  // namespace tpsmooth::cli
