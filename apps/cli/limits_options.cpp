#include "limits_options.hpp"

#include "input.hpp"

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

}  // namespace tpsmooth::cli
