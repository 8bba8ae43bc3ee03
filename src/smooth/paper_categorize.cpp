// Section 3.3: endpoints, ripple points and smooth groups of a control polygon.
#include <cmath>

#include "tpsmooth/smooth/paper.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::smooth {
namespace {

int turn_at(const Vec3& prev, const Vec3& here, const Vec3& next) {
    const double ax = here.x() - prev.x(), ay = here.y() - prev.y();
    const double bx = next.x() - here.x(), by = next.y() - here.y();
    const double cross = ax * by - ay * bx;
    const double scale = std::hypot(ax, ay) * std::hypot(bx, by);
    // Relative test: the sine of the turning angle, so the answer does not
    // depend on the units or the spacing of the points.
    if (!(std::abs(cross) > tol::straight_turn * scale)) return 0;
    return cross > 0 ? 1 : -1;
}

}  // namespace

Categorization categorize(std::span<const Vec3> points) {
    const std::size_t n = points.size();
    Categorization c;
    c.category.assign(n, Category::straight);
    c.turn.assign(n, 0);
    c.group_of.assign(n, -1);
    if (n == 0) return c;
    c.category.front() = Category::endpoint;
    c.category.back() = Category::endpoint;
    if (n < 3) return c;
    for (std::size_t i = 1; i + 1 < n; ++i) c.turn[i] = turn_at(points[i - 1], points[i], points[i + 1]);

    std::size_t i = 1;
    while (i + 1 < n) {
        if (c.turn[i] == 0) {
            ++i;
            continue;
        }
        std::size_t j = i;  // [i, j] = maximal run with the same turn
        while (j + 2 < n && c.turn[j + 1] == c.turn[i]) ++j;
        const std::size_t m = j - i + 1;
        const bool has_opposite_neighbour = (i > 1 && c.turn[i - 1] == -c.turn[i]) ||
                                            (j + 2 < n && c.turn[j + 1] == -c.turn[i]);
        if (m == 1 && has_opposite_neighbour) {
            c.category[i] = Category::ripple;  // saw-tooth
        } else {
            // A run of two or more, or a lone turn between straight points
            // (a group of one: its single apex takes the ripple rule anyway).
            SmoothGroup g;
            g.first = i;
            g.last = j;
            g.turn = c.turn[i];
            g.apex1 = i + (m - 1) / 2;
            g.apex2 = i + m / 2;
            const int index = static_cast<int>(c.groups.size());
            for (std::size_t k = i; k <= j; ++k) {
                c.group_of[k] = index;
                if (k == g.apex1 || k == g.apex2) c.category[k] = Category::apex;
                else if (k == i) c.category[k] = Category::smooth_begin;
                else if (k == j) c.category[k] = Category::smooth_end;
                else c.category[k] = Category::smooth_middle;
            }
            c.groups.push_back(g);
        }
        i = j + 1;
    }
    return c;
}

}  // namespace tpsmooth::smooth
