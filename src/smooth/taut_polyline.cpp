#include "smooth/taut_polyline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace tpsmooth::smooth::detail {
namespace {

// Bounds the merge's work: a segment replaces at most this many program
// moves (the pull then straightens what the merge could not).
constexpr std::size_t max_merged = 96;
constexpr int max_sweeps = 400;
// Bounds turning_vertices' work: a run on one line is at most this many moves.
constexpr std::size_t max_straight_run = 1024;

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return a + t * d;
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) { return (p - closest_on_segment(p, a, b)).norm(); }

struct Merged {
    std::vector<std::size_t> kept;
    std::vector<double> deviation;  // of each segment from the run it replaces
};

// Shortest subset polyline (ties: fewer segments) by dynamic programming
// over the segments valid within `merge`; a start's segments are tried
// until the first one that is not.
Merged merge_vertices(std::span<const Vec3> p, double merge) {
    const std::size_t n = p.size();
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<double> length(n, inf), dev(n, 0.0);
    std::vector<std::size_t> count(n, 0), from(n, 0);
    length[0] = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        for (std::size_t j = i + 1; j < n && j - i <= max_merged; ++j) {
            double d = 0.0;
            for (std::size_t k = i + 1; k < j && d <= merge; ++k) d = std::max(d, segment_distance(p[k], p[i], p[j]));
            if (d > merge) break;
            const double l = length[i] + (p[j] - p[i]).norm();
            if (l < length[j] || (l == length[j] && count[i] + 1 < count[j])) {
                length[j] = l, count[j] = count[i] + 1, from[j] = i, dev[j] = d;
            }
        }
    }
    Merged m;
    for (std::size_t j = n - 1;; j = from[j]) {
        m.kept.push_back(j);
        if (j == 0) break;
        m.deviation.push_back(dev[j]);
    }
    std::reverse(m.kept.begin(), m.kept.end());
    std::reverse(m.deviation.begin(), m.deviation.end());
    return m;
}

}  // namespace

std::vector<std::size_t> turning_vertices(std::span<const Vec3> points, double eta) {
    std::vector<std::size_t> kept{0};
    const std::size_t n = points.size();
    for (std::size_t j = 1; j < n; ++j) {
        // Extend the run from the last vertex kept while every vertex inside it
        // stays within eta of the segment to points[j + 1].
        if (j + 1 < n && j - kept.back() < max_straight_run) {
            bool within = true;
            for (std::size_t k = kept.back() + 1; k <= j && within; ++k)
                within = segment_distance(points[k], points[kept.back()], points[j + 1]) <= eta;
            if (within) continue;
        }
        kept.push_back(j);
    }
    return kept;
}

Vec3 pulled_vertex(const Vec3& home, const Vec3& a, const Vec3& b, double reach, const std::array<bool, 3>& fixed) {
    Vec3 q = closest_on_segment(home, a, b);
    const double r = (q - home).norm();
    if (r > reach) q = home + (q - home) * (reach / r);
    for (int k = 0; k < 3; ++k)
        if (fixed[k]) q[k] = home[k];
    return q;
}

namespace {

// Gauss-Seidel sweeps of pulled_vertex over the inner vertices until none
// moves more than `settled` mm; whether any moved.
bool sweep_vertices(std::vector<Vec3>& q, std::span<const Vec3> homes, std::span<const double> reach,
                    const std::array<bool, 3>& fixed, int sweeps, double settled) {
    bool any = false;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
        double moved = 0.0;
        for (std::size_t j = 1; j + 1 < q.size(); ++j) {
            const Vec3 p = pulled_vertex(homes[j], q[j - 1], q[j + 1], reach[j], fixed);
            moved = std::max(moved, (p - q[j]).norm());
            q[j] = p;
        }
        any = any || moved > 0.0;
        if (moved <= settled) break;
    }
    return any;
}

// A sweep moves a bend one vertex along: long straight runs are laid at once
// instead. From each vertex, the farthest vertex (up to max_merged on) whose
// segment passes within reach of every home between, in order along it;
// those vertices go onto it; the first run at most `first_run` long. Whether
// any moved.
bool straighten(std::vector<Vec3>& q, std::span<const Vec3> homes, std::span<const double> reach,
                const std::array<bool, 3>& fixed, std::size_t first_run) {
    const std::size_t n = q.size();
    // Where the vertices between i and k go on segment i-k; false where one
    // would leave its reach or the order.
    std::vector<Vec3> laid(max_merged + 1);
    const auto lay = [&](std::size_t i, std::size_t k) {
        const Vec3 d = q[k] - q[i];
        const double len2 = d.squaredNorm();
        if (!(len2 > 0.0)) return false;
        double last = 0.0;
        for (std::size_t j = i + 1; j < k; ++j) {
            const double t = std::clamp((homes[j] - q[i]).dot(d) / len2, 0.0, 1.0);
            Vec3 p = q[i] + t * d;
            for (int a = 0; a < 3; ++a)
                if (fixed[a]) p[a] = homes[j][a];
            if (t < last || (p - homes[j]).norm() > reach[j]) return false;
            last = t;
            laid[j - i] = p;
        }
        return true;
    };
    bool any = false;
    for (std::size_t i = 0; i + 2 < n;) {
        std::size_t best = i + 1;
        const std::size_t longest = i == 0 ? first_run : max_merged;
        for (std::size_t k = i + 2; k < n && k - i <= longest && lay(i, k); ++k) best = k;
        if (best > i + 1) {
            lay(i, best);
            for (std::size_t j = i + 1; j < best; ++j) any = any || q[j] != laid[j - i], q[j] = laid[j - i];
        }
        i = best;
    }
    return any;
}

}  // namespace

bool pull_vertices(std::vector<Vec3>& q, std::span<const Vec3> homes, std::span<const double> reach,
                   const std::array<bool, 3>& fixed, double band) {
    if (q.size() < 3) return false;
    const double settled = 1e-9 * band;
    bool any = false;
    for (int round = 0; round < 8; ++round) {
        any = sweep_vertices(q, homes, reach, fixed, 50, settled) || any;
        // Runs shifted by half every other round, so that their ends straighten too.
        if (!straighten(q, homes, reach, fixed, round % 2 ? max_merged / 2 : max_merged)) break;
        any = true;
    }
    return sweep_vertices(q, homes, reach, fixed, max_sweeps, settled) || any;
}

TautPolyline taut_polyline(std::span<const Vec3> program, double band, double merge) {
    Merged m = merge_vertices(program, merge);
    const std::size_t n = m.kept.size();
    TautPolyline out;
    std::vector<Vec3> homes;
    homes.reserve(n);
    for (const std::size_t k : m.kept) homes.push_back(program[k]);
    out.points = homes;
    std::vector<double> reach(n, 0.0);
    for (std::size_t j = 1; j + 1 < n; ++j) reach[j] = vertex_reach(band, m.deviation[j - 1], band, m.deviation[j]);
    std::array<bool, 3> constant{};
    for (int a = 0; a < 3; ++a)
        constant[a] = std::all_of(program.begin(), program.end(), [&](const Vec3& p) { return p[a] == program.front()[a]; });
    pull_vertices(out.points, homes, reach, constant, band);
    // The bound, from the vertices as they are.
    for (std::size_t s = 0; s + 1 < n; ++s) {
        const double e = std::max((out.points[s] - homes[s]).norm(), (out.points[s + 1] - homes[s + 1]).norm());
        out.deviation = std::max(out.deviation, m.deviation[s] + e);
    }
    out.kept = std::move(m.kept);
    out.merged = std::move(m.deviation);
    return out;
}

}  // namespace tpsmooth::smooth::detail
