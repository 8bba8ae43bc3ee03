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
    cmd.add_option("--resolution", options.sampling.resolution,
                   "Largest arc-length step between vlim samples (mm); steps are also halved while vlim "
                   "leaves its chord by more than 1 %")
        ->check(positive_finite)
        ->capture_default_str();
}

}  // namespace tpsmooth::cli
