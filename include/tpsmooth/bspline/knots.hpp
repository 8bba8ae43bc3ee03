#pragma once
// Knot vector checks and queries for clamped B-splines.

#include <cstddef>
#include <span>
#include <vector>

namespace tpsmooth {

// Throws InvalidSpline naming the first broken rule: size = control points +
// degree + 1, finite, non-decreasing, clamped (end multiplicity degree + 1),
// interior multiplicity <= degree, non-empty parameter range.
void validate_knots(std::span<const double> knots, int degree, std::size_t control_points);

// Index i with knots[i] <= t < knots[i+1] among degree <= i < n (n = control
// points); t is clamped to the parameter range, and t = end maps to the last
// non-empty span.
std::size_t find_span(std::span<const double> knots, int degree, double t);

// The distinct knot values of the range, each once, ascending: the break
// points between non-empty spans (first and last included).
std::vector<double> breakpoints(std::span<const double> knots, int degree);

// Clamped knot vector for the given interior breakpoints, each repeated
// `multiplicity` times, over [t0, t1].
std::vector<double> clamped_knots(int degree, double t0, double t1,
                                  std::span<const double> interior, int multiplicity = 1);

// How many times u occurs in the knot vector. Knots compare exactly: a
// span is empty only when its two knots are equal.
int multiplicity(std::span<const double> knots, double u);

}  // namespace tpsmooth
