#pragma once
// Machine limits of the feed planner: feedrate, acceleration, jerk (mm, s).

namespace tpsmooth::feed {

// Defaults are the paper's trajectory generator (section 4).
struct FeedLimits {
    double feed = 400.0;     // F, mm/s
    double accel = 4000.0;   // A, mm/s^2
    double jerk = 20000.0;   // J, mm/s^3
};

// Throws InvalidArgument unless every limit is positive and finite.
void validate(const FeedLimits& limits);

}  // namespace tpsmooth::feed
