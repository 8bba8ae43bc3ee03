#pragma once
// What a smoothing method returns: the smoothed path and how it stands
// against the tolerance band. Shared by the paper's method and the
// optimizing method.

#include <string>

#include "tpsmooth/bspline/bspline.hpp"

namespace tpsmooth::smooth {

struct SmoothResult {
    BSpline path;                      // the smoothed path (the input itself when reverted)
    int iterations = 0;                // iterations of the method's main loop
    double deviation_sampled = 0.0;    // max |Q(t) - P(t)| over the method's samples (mm)
    double deviation_certified = 0.0;  // proven bound of max_t |Q(t) - P(t)| (mm), <= tolerance
    double curvature_avg_before = 0.0; // curvature_stats(input, precision).average (1/mm)
    double curvature_avg_after = 0.0;  // same for `path`
    bool reverted = false;             // curvature went up: `path` is the input
    std::string note;                  // why the method stopped, and any fall-back taken
};

}  // namespace tpsmooth::smooth
