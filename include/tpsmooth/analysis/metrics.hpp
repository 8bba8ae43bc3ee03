#pragma once
// The figures every report gives of a path: length, curvature average and
// maximum, and the planned machining time and average feedrate.

#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/feed/planner.hpp"

namespace tpsmooth::analysis {

struct PathMetrics {
    double length = 0.0;         // mm
    double curvature_avg = 0.0;  // 1/mm, the paper's average (precision samples per span)
    double curvature_max = 0.0;  // 1/mm
    double time = 0.0;           // s, rest to rest under the feed limits
    double feedrate_avg = 0.0;   // mm/s, length / time
    double vlim_min = 0.0;       // mm/s, smallest velocity limit
    double vlim_min_s = 0.0;     // mm, where along the path
    int curvature_samples = 0;   // how many samples the average is over (for weighted totals)
};

struct MetricsOptions {
    int precision = 5;
    feed::FeedLimits limits;
    feed::PlanOptions plan;
};

PathMetrics measure(const BSpline& path, const MetricsOptions& options = {});

// Totals over several passes: lengths and times add, the curvature average is
// the mean over all samples, maxima are maxima, feedrate = length / time.
PathMetrics total(const std::vector<PathMetrics>& passes);

}  // namespace tpsmooth::analysis
