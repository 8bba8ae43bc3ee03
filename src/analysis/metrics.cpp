#include "tpsmooth/analysis/metrics.hpp"

#include <algorithm>
#include <limits>

#include "tpsmooth/curvature/curvature.hpp"

namespace tpsmooth::analysis {

PathMetrics measure(const BSpline& path, const MetricsOptions& options) {
    PathMetrics m;
    const CurvatureStats k = curvature_stats(path, options.precision);
    m.curvature_avg = k.average;
    m.curvature_max = k.maximum;
    m.curvature_samples = static_cast<int>(path.span_count()) * options.precision + 1;
    const feed::PlanResult plan = feed::plan(path, options.limits, options.plan);
    m.length = plan.length;
    m.time = plan.time;
    m.feedrate_avg = plan.feedrate_avg;
    m.vlim_min = plan.vlim_min;
    m.vlim_min_s = plan.vlim_min_s;
    return m;
}

PathMetrics total(const std::vector<PathMetrics>& passes) {
    PathMetrics t;
    double weighted = 0.0;
    t.vlim_min = std::numeric_limits<double>::infinity();
    double s0 = 0.0;
    for (const PathMetrics& p : passes) {
        t.length += p.length;
        t.time += p.time;
        weighted += p.curvature_avg * p.curvature_samples;
        t.curvature_samples += p.curvature_samples;
        t.curvature_max = std::max(t.curvature_max, p.curvature_max);
        if (p.vlim_min < t.vlim_min) {
            t.vlim_min = p.vlim_min;
            t.vlim_min_s = s0 + p.vlim_min_s;
        }
        s0 += p.length;
    }
    if (passes.empty()) t.vlim_min = 0.0;
    t.curvature_avg = t.curvature_samples > 0 ? weighted / t.curvature_samples : 0.0;
    t.feedrate_avg = t.time > 0 ? t.length / t.time : 0.0;
    return t;
}

}  // namespace tpsmooth::analysis
