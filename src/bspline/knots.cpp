#include "tpsmooth/bspline/knots.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth {

void validate_knots(std::span<const double> knots, int degree, std::size_t control_points) {
    if (degree < min_degree || degree > max_degree)
        throw InvalidSpline(fmt::format("degree {}, expected a degree from {} to {}", degree,
                                        min_degree, max_degree));
    const auto p = static_cast<std::size_t>(degree);
    if (control_points < p + 1)
        throw InvalidSpline(fmt::format(
            "{} control points for degree {}, expected at least degree + 1 = {}", control_points,
            degree, p + 1));
    if (knots.size() != control_points + p + 1)
        throw InvalidSpline(fmt::format(
            "{} knots for {} control points of degree {}, expected control points + degree + 1 = {}",
            knots.size(), control_points, degree, control_points + p + 1));
    for (std::size_t i = 0; i < knots.size(); ++i)
        if (!std::isfinite(knots[i]))
            throw InvalidSpline(fmt::format("knot {} is {}, expected a finite number", i, knots[i]));
    for (std::size_t i = 1; i < knots.size(); ++i)
        if (knots[i] < knots[i - 1])
            throw InvalidSpline(fmt::format(
                "knot {} ({}) < knot {} ({}), expected non-decreasing knots", i, knots[i], i - 1,
                knots[i - 1]));
    const double first = knots.front();
    const double last = knots.back();
    if (!(first < last))
        throw InvalidSpline(fmt::format(
            "all knots equal {}, expected a parameter range of positive length", first));
    for (std::size_t i = 1; i <= p; ++i) {
        if (knots[i] != first)
            throw InvalidSpline(fmt::format(
                "knot {} ({}) differs from knot 0 ({}), expected a clamped start (first {} knots equal)",
                i, knots[i], first, p + 1));
        const std::size_t j = knots.size() - 1 - i;
        if (knots[j] != last)
            throw InvalidSpline(fmt::format(
                "knot {} ({}) differs from the last knot ({}), expected a clamped end (last {} knots equal)",
                j, knots[j], last, p + 1));
    }
    if (knots[p + 1] == first)
        throw InvalidSpline(fmt::format(
            "start knot {} repeated more than degree + 1 = {} times, expected end multiplicity degree + 1",
            first, p + 1));
    if (knots[knots.size() - p - 2] == last)
        throw InvalidSpline(fmt::format(
            "end knot {} repeated more than degree + 1 = {} times, expected end multiplicity degree + 1",
            last, p + 1));
    // Interior multiplicity: runs of equal knots strictly inside the range.
    std::size_t i = p + 1;
    const std::size_t end = knots.size() - p - 1;
    while (i < end) {
        std::size_t j = i;
        while (j + 1 < end && knots[j + 1] == knots[i]) ++j;
        const std::size_t mult = j - i + 1;
        if (mult > p)
            throw InvalidSpline(fmt::format(
                "interior knot {} (index {}) has multiplicity {}, expected at most the degree {}",
                knots[i], i, mult, degree));
        i = j + 1;
    }
}

std::size_t find_span(std::span<const double> knots, int degree, double t) {
    const auto p = static_cast<std::size_t>(degree);
    const std::size_t n = knots.size() - p - 1;  // control points
    const auto first = knots.begin() + static_cast<std::ptrdiff_t>(p + 1);
    const auto last = knots.begin() + static_cast<std::ptrdiff_t>(n);
    if (first >= last) return p;
    const auto it = std::upper_bound(first, last, t);
    return static_cast<std::size_t>(it - knots.begin()) - 1;
}

std::vector<double> breakpoints(std::span<const double> knots, int degree) {
    const auto p = static_cast<std::size_t>(degree);
    std::vector<double> out;
    for (std::size_t i = p; i + p < knots.size(); ++i)
        if (out.empty() || knots[i] != out.back()) out.push_back(knots[i]);
    return out;
}

std::vector<double> clamped_knots(int degree, double t0, double t1,
                                  std::span<const double> interior, int multiplicity) {
    std::vector<double> k;
    k.reserve(static_cast<std::size_t>(2 * (degree + 1)) +
              interior.size() * static_cast<std::size_t>(multiplicity));
    k.insert(k.end(), static_cast<std::size_t>(degree + 1), t0);
    for (double u : interior) k.insert(k.end(), static_cast<std::size_t>(multiplicity), u);
    k.insert(k.end(), static_cast<std::size_t>(degree + 1), t1);
    return k;
}

int multiplicity(std::span<const double> knots, double u) {
    const auto [lo, hi] = std::equal_range(knots.begin(), knots.end(), u);
    return static_cast<int>(hi - lo);
}

}  // namespace tpsmooth
