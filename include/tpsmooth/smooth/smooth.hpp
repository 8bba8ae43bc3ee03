#pragma once
// One entry point for every smoothing method, so that commands choose the
// method by name.

#include <optional>
#include <string>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/smooth/result.hpp"

namespace tpsmooth::smooth {

enum class Method { paper, optimal };

// "paper" or "optimal"; std::nullopt otherwise.
std::optional<Method> method_from_name(const std::string& name);
std::string method_name(Method m);

struct SmoothOptions {
    double tolerance = 0.0;      // R, mm (> 0, finite)
    double alpha = 9.5;          // paper: eq. 3.7
    double accuracy = 0.01;      // both: stop within accuracy * R of the band / relative change
    int max_iterations = 1000;
    int precision = 5;           // samples per knot span
    std::optional<bool> fix_ends;  // default: paper moves them (eq. 3.4), optimal keeps them
    int refine = 0;              // optimal: extra knots per span
    bool fix_tangents = false;   // optimal: keep the end tangents
    // Optimal: keep every joint of full knot multiplicity (where one G-code
    // move meets the next: a corner, or a tangent joint) with both of its
    // legs, so corners keep their place and angle and tangent joints stay tangent.
    bool fix_joints = false;
    // Optimal: rounds of the curvature stage after the energy solve. Unset:
    // the optimal method's own default for one path; whole programs
    // (smooth/program.hpp) default to 0, the energy stage alone, which
    // machines faster (cases 3 and 4 at R = 0.25) and costs 4-6x less CPU
    // (README, smooth).
    std::optional<int> curvature_rounds;
    int curvature_round_steps = 0;  // optimal: Newton steps per curvature round, 0 = centred (OptimalOptions)
};

// Throws InvalidArgument for a tolerance that is not positive and finite,
// Unsupported when the method cannot take the path (the paper's method on a
// non-planar 3-D pass).
SmoothResult smooth_path(const BSpline& input, Method method, const SmoothOptions& options);

}  // namespace tpsmooth::smooth
