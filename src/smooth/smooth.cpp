#include "tpsmooth/smooth/smooth.hpp"

#include <cmath>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "tpsmooth/smooth/optimal.hpp"
#include "tpsmooth/smooth/paper.hpp"

namespace tpsmooth::smooth {

std::optional<Method> method_from_name(const std::string& name) {
    if (name == "paper") return Method::paper;
    if (name == "optimal") return Method::optimal;
    return std::nullopt;
}

std::string method_name(Method m) { return m == Method::paper ? "paper" : "optimal"; }

SmoothResult smooth_path(const BSpline& input, Method method, const SmoothOptions& o) {
    if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance))
        throw InvalidArgument(fmt::format("tolerance {}, expected a positive finite number of mm", o.tolerance));
    if (method == Method::paper) {
        PaperOptions p;
        p.tolerance = o.tolerance;
        p.alpha = o.alpha;
        p.accuracy = o.accuracy;
        p.max_iterations = o.max_iterations;
        p.precision = o.precision;
        p.fix_ends = o.fix_ends.value_or(false);
        return smooth_paper(input, p);
    }
    OptimalOptions p;
    p.tolerance = o.tolerance;
    p.accuracy = o.accuracy;
    p.max_iterations = o.max_iterations;
    p.precision = o.precision;
    p.fix_ends = o.fix_ends.value_or(true);
    p.refine = o.refine;
    p.fix_tangents = o.fix_tangents;
    p.fix_joints = o.fix_joints;
    if (o.curvature_rounds) p.curvature_rounds = *o.curvature_rounds;
    p.curvature_round_steps = o.curvature_round_steps;
    return smooth_optimal(input, p);
}

}  // namespace tpsmooth::smooth
