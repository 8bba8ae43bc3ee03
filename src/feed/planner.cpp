#include "tpsmooth/feed/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::feed {

Plan::Plan(std::vector<Segment> segments, std::vector<double> node_s)
    : segments_(std::move(segments)), node_s_(std::move(node_s)) {
    start_time_.reserve(segments_.size() + 1);
    start_time_.push_back(0.0);
    for (const Segment& g : segments_) start_time_.push_back(start_time_.back() + g.duration());
}

MotionState Plan::at(double t) const {
    if (segments_.empty()) return {};
    t = std::clamp(t, 0.0, time());
    auto it = std::upper_bound(start_time_.begin(), start_time_.end(), t);
    std::size_t k = static_cast<std::size_t>(it - start_time_.begin());
    k = std::min(k == 0 ? 0 : k - 1, segments_.size() - 1);
    MotionState m = segments_[k].at(t - start_time_[k]);
    m.s = std::min(m.s + node_s_[k], node_s_[k + 1]);
    return m;
}

double Plan::speed_at(double s) const {
    if (segments_.empty()) return 0.0;
    s = std::clamp(s, 0.0, length());
    auto it = std::upper_bound(node_s_.begin(), node_s_.end(), s);
    std::size_t k = static_cast<std::size_t>(it - node_s_.begin());
    k = std::min(k == 0 ? 0 : k - 1, segments_.size() - 1);
    return segments_[k].speed_at_distance(s - node_s_[k]);
}

std::vector<ProfileSample> Plan::sample(double dt) const {
    if (!(dt > 0.0) || !std::isfinite(dt)) throw InvalidArgument(fmt::format("sampling period {} s, expected a positive finite number", dt));
    std::vector<ProfileSample> out;
    const double total = time();
    const double count = std::floor(total / dt);
    if (!(count + 2.0 <= max_profile_samples))
        throw InvalidArgument(fmt::format("sampling period {} s over {:.6g} s of motion gives {:.3g} samples, expected "
                                          "at most {:.0e} (a longer period)",
                                          dt, total, count + 2.0, max_profile_samples));
    const auto steps = static_cast<std::size_t>(count);
    out.reserve(steps + 2);
    std::size_t k = 0;
    for (std::size_t i = 0; i <= steps; ++i) {
        const double t = static_cast<double>(i) * dt;
        if (t >= total && i > 0) break;
        while (k + 1 < segments_.size() && start_time_[k + 1] <= t) ++k;
        ProfileSample p{t, {}};
        if (!segments_.empty()) {
            p.state = segments_[k].at(t - start_time_[k]);
            p.state.s = std::min(p.state.s + node_s_[k], node_s_[k + 1]);
        }
        out.push_back(p);
    }
    // The end, exactly: at rest at the path's end.
    MotionState end;
    end.s = length();
    out.push_back({total, end});
    return out;
}

namespace {

// The nodes of the plan: sample indices with a = 0, their speeds, and the
// cap (largest allowed peak speed) of the segment after each.
struct Nodes {
    std::vector<std::size_t> idx;
    std::vector<double> v;
    std::vector<double> cap;  // idx.size() - 1 values
};

// Speeds the S-curves can join: each node no faster than its segments' caps,
// and every pair of neighbours within one ramp of each other (forward then
// backward pass; the test "ramp fits the distance" is symmetric, so two
// passes reach the fixed point).
void propagate(Nodes& n, const VelocityLimitCurve& c, const FeedLimits& limits) {
    const std::size_t m = n.idx.size();
    for (std::size_t k = 0; k < m; ++k) {
        if (k > 0) n.v[k] = std::min(n.v[k], n.cap[k - 1]);
        if (k + 1 < m) n.v[k] = std::min(n.v[k], n.cap[k]);
    }
    for (std::size_t k = 0; k + 1 < m; ++k)
        n.v[k + 1] = std::min(n.v[k + 1], reach(n.v[k], c.s[n.idx[k + 1]] - c.s[n.idx[k]], limits));
    for (std::size_t k = m - 1; k > 0; --k)
        n.v[k - 1] = std::min(n.v[k - 1], reach(n.v[k], c.s[n.idx[k]] - c.s[n.idx[k - 1]], limits));
}

// Four running maxima: std::max_element kept its one maximum on the stack
// (a store and a reload per sample, the planner's hottest loop on 10^5-span
// paths). The maximum of positive numbers is the same in any order.
double max_vlim(const VelocityLimitCurve& c, std::size_t a, std::size_t b) {
    const double* v = c.vlim.data();
    double m0 = v[a], m1 = v[a], m2 = v[a], m3 = v[a];
    std::size_t i = a + 1;
    for (; i + 3 <= b; i += 4) {
        m0 = std::max(m0, v[i]);
        m1 = std::max(m1, v[i + 1]);
        m2 = std::max(m2, v[i + 2]);
        m3 = std::max(m3, v[i + 3]);
    }
    for (; i <= b; ++i) m0 = std::max(m0, v[i]);
    return std::max(std::max(m0, m1), std::max(m2, m3));
}
double min_vlim(const VelocityLimitCurve& c, std::size_t a, std::size_t b) {
    return *std::min_element(c.vlim.begin() + static_cast<std::ptrdiff_t>(a),
                             c.vlim.begin() + static_cast<std::ptrdiff_t>(b) + 1);
}

// An upper bound of the segment's speed at distance x, cheap to evaluate:
// the peak speed, and what |a| <= A allows from either end (v^2 grows by at
// most 2 A per mm). Samples whose vlim is above it need no exact speed.
double speed_bound(const Segment& g, double x) {
    const double A2 = 2.0 * std::max(g.up.peak_accel, g.down.peak_accel);  // the segment's largest |a|, twice
    return std::min({g.vp, std::sqrt(g.v0 * g.v0 + A2 * x), std::sqrt(g.v1 * g.v1 + A2 * (g.length - x))});
}

// A sample that may exceed vlim, from cheap tests alone: the speed bound
// (with a margin for rounding), then the closed-form faster_than with a
// margin for its own rounding. Returns the bound, 0 when the sample is under.
double may_exceed(const Segment& g, double x, double limit) {
    const double bound = speed_bound(g, x) * (1.0 + 1e-9);
    if (bound < limit || !g.faster_than(x, limit * (1.0 - 1e-9))) return 0.0;
    return bound;
}

double vlim_with_margin(double vlim) { return vlim * (1.0 + tol::feed_vlim_rel); }

// True when the sample exceeds vlim, with its exact speed (a cubic solve) in v.
bool above_vlim(const Segment& g, double x, double vlim, double& v) {
    const double limit = vlim_with_margin(vlim);
    if (may_exceed(g, x, limit) == 0.0) return false;
    v = g.speed_at_distance(x);
    return v > limit;
}

struct Violation {
    std::size_t sample = 0;
    double ratio = 1.0;  // vlim / v at the worst sample, < 1
};

// The worst sample of a segment above vlim (lowest vlim / v, the first of
// equals), if any. The exact speed is needed only where vlim / bound, a lower
// bound of the ratio, does not rule the sample out: first at the sample with
// the lowest such bound, which sets a good worst early, then wherever the
// bound is not above the worst so far. Same answer as solving every sample.
std::optional<Violation> check(const Segment& g, const VelocityLimitCurve& c, std::size_t a, std::size_t b) {
    struct Candidate {
        std::size_t sample;
        double low;  // vlim / bound <= vlim / v
    };
    thread_local std::vector<Candidate> candidates;  // reused: one check per segment per round
    candidates.clear();
    std::size_t seed = 0;
    for (std::size_t m = a + 1; m < b; ++m) {
        const double bound = may_exceed(g, c.s[m] - c.s[a], vlim_with_margin(c.vlim[m]));
        if (bound == 0.0) continue;
        candidates.push_back({m, c.vlim[m] / bound});
        if (candidates.back().low < candidates[seed].low) seed = candidates.size() - 1;
    }
    if (candidates.empty()) return std::nullopt;
    std::optional<Violation> worst;
    auto consider = [&](std::size_t m) {
        const double v = g.speed_at_distance(c.s[m] - c.s[a]);
        if (!(v > vlim_with_margin(c.vlim[m]))) return;
        const double r = c.vlim[m] / v;
        if (!worst || r < worst->ratio || (r == worst->ratio && m < worst->sample)) worst = Violation{m, r};
    };
    consider(candidates[seed].sample);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
        if (k == seed || (worst && candidates[k].low > worst->ratio)) continue;
        consider(candidates[k].sample);
    }
    return worst;
}

// True when the segment stays under vlim at samples [from, to] (offsets from a).
bool fits(const Segment& g, const VelocityLimitCurve& c, std::size_t a, std::size_t from, std::size_t to) {
    double v = 0.0;
    for (std::size_t m = from; m <= to; ++m)
        if (above_vlim(g, c.s[m] - c.s[a], c.vlim[m], v)) return false;
    return true;
}

// The highest speed for one end node of segment [a, b] (the other end and
// the cap fixed) under which the samples [from, to] are not exceeded:
// bisection, since a slower end only lowers the ramp out of it.
double fitting_end_speed(bool at_start, double v_this, double v_other, double cap, const VelocityLimitCurve& c,
                         std::size_t a, std::size_t b, std::size_t from, std::size_t to, const FeedLimits& limits) {
    const double D = c.s[b] - c.s[a];
    auto ok = [&](double v) {
        const Segment g = at_start ? Segment::make(v, v_other, D, cap, limits) : Segment::make(v_other, v, D, cap, limits);
        return fits(g, c, a, from, to);
    };
    double lo = 0.0, hi = v_this;
    if (ok(hi)) return hi;
    for (int k = 0; k < 50 && hi - lo > 1e-12 * v_this; ++k) {
        const double mid = 0.5 * (lo + hi);
        (ok(mid) ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace

Plan plan_velocity_limit(const VelocityLimitCurve& c, const FeedLimits& limits, const PlanOptions& options,
                         int* iterations) {
    validate(limits);
    const std::size_t n = c.s.size();
    if (n < 2) return {};
    // Start from the ends alone, at rest, with the cap the largest vlim; the
    // local minima of vlim that the motion would cross become nodes below,
    // one per offending segment per round. (The paper keeps every local
    // extreme, but with a = 0 at each node the many shallow minima of a real
    // path, down to the wobble of an arc's cubic approximation, would stop
    // the acceleration every span.)
    Nodes nodes;
    nodes.idx = {0, n - 1};
    nodes.v = {0.0, 0.0};
    nodes.cap = {max_vlim(c, 0, n - 1)};
    std::vector<Segment> segs;
    std::vector<char> dirty;
    std::vector<double> prev_v0, prev_v1, prev_cap;
    std::vector<std::size_t> inserts;  // new node samples of a round, ascending
    // The node arrays of the next round, swapped with the current ones: kept
    // across rounds, so a split copies each segment once into memory already
    // mapped (new vectors per round, grown by doubling, spent a fifth of
    // planning a 10^5-span path in copies and page faults).
    Nodes next;
    std::vector<Segment> next_segs;
    std::vector<double> n_v0, n_v1, n_cap;
    int round = 0;
    for (;; ++round) {
        propagate(nodes, c, limits);
        const std::size_t m = nodes.idx.size() - 1;
        // Only segments whose ends or cap changed need a new check.
        if (round == 0) {
            segs.resize(m);
            prev_v0.assign(m, -1.0);
            prev_v1.assign(m, -1.0);
            prev_cap.assign(m, -1.0);
        }
        dirty.assign(m, 0);
        for (std::size_t k = 0; k < m; ++k) {
            if (prev_v0[k] == nodes.v[k] && prev_v1[k] == nodes.v[k + 1] && prev_cap[k] == nodes.cap[k])
                continue;
            prev_v0[k] = nodes.v[k];
            prev_v1[k] = nodes.v[k + 1];
            prev_cap[k] = nodes.cap[k];
            segs[k] = Segment::make(nodes.v[k], nodes.v[k + 1], c.s[nodes.idx[k + 1]] - c.s[nodes.idx[k]],
                                    nodes.cap[k], limits);
            dirty[k] = 1;
        }
        const bool fallback = round >= options.max_iterations;
        bool any = false;
        inserts.clear();
        for (std::size_t k = 0; k < m; ++k) {
            if (!dirty[k]) continue;
            const std::size_t a = nodes.idx[k], b = nodes.idx[k + 1];
            const auto bad = check(segs[k], c, a, b);
            if (!bad) continue;
            any = true;
            prev_v0[k] = -1.0;  // checked again next round, whatever the repair
            const Segment& g = segs[k];
            if (fallback) {
                // Guaranteed: no speed of the segment exceeds its cap.
                nodes.cap[k] = std::min(nodes.cap[k], min_vlim(c, a, b));
                continue;
            }
            // Walk downhill in vlim from the worst sample to the local
            // minimum that causes it.
            std::size_t j = bad->sample;
            for (;;) {
                const double here = c.vlim[j];
                if (j - 1 > a && c.vlim[j - 1] < here && (j + 1 >= b || c.vlim[j - 1] <= c.vlim[j + 1]))
                    --j;
                else if (j + 1 < b && c.vlim[j + 1] < here)
                    ++j;
                else
                    break;
            }
            const bool drains_to_a = j == a + 1 && c.vlim[a] < c.vlim[j];
            const bool drains_to_b = j + 1 == b && c.vlim[b] < c.vlim[j];
            const double lower = bad->ratio * (1.0 - 1e-9);
            if (!drains_to_a && !drains_to_b) {
                inserts.push_back(j);  // the minimum becomes a node, a = 0 there (paper)
            } else if (drains_to_a && nodes.v[k] > 0.0) {
                // The ramp out of node a outruns vlim on the rise after a
                // (a = 0 at a): lower a just enough for that rise.
                std::size_t top = a + 1;
                while (top + 1 < b && c.vlim[top + 1] >= c.vlim[top]) ++top;
                nodes.v[k] = std::min(nodes.v[k] * lower, fitting_end_speed(true, nodes.v[k], nodes.v[k + 1], nodes.cap[k], c, a, b, a + 1, top, limits));
            } else if (drains_to_b && nodes.v[k + 1] > 0.0) {
                std::size_t top = b - 1;
                while (top - 1 > a && c.vlim[top - 1] >= c.vlim[top]) --top;
                nodes.v[k + 1] = std::min(nodes.v[k + 1] * lower, fitting_end_speed(false, nodes.v[k + 1], nodes.v[k], nodes.cap[k], c, a, b, top, b - 1, limits));
            } else {
                const double x = c.s[bad->sample] - c.s[a];
                if (x >= g.up.distance() && x <= g.up.distance() + g.cruise)
                    nodes.cap[k] = std::min(nodes.cap[k], c.vlim[bad->sample]);
                else
                    inserts.push_back(bad->sample);
            }
        }
        if (!any) break;
        if (!inserts.empty()) {
            // Split the segments that got new nodes; the others keep their
            // checked state so that a round costs only what changed.
            const std::size_t count = nodes.idx.size() + inserts.size();
            auto make_room = [count](auto& v) {  // with room for later rounds' nodes
                v.clear();
                if (v.capacity() < count) v.reserve(2 * count);
            };
            for (auto* v : {&next.v, &next.cap, &n_v0, &n_v1, &n_cap}) make_room(*v);
            make_room(next.idx);
            make_room(next_segs);
            std::size_t j = 0;
            for (std::size_t k = 0; k < nodes.idx.size(); ++k) {
                next.idx.push_back(nodes.idx[k]);
                next.v.push_back(nodes.v[k]);
                if (k + 1 == nodes.idx.size()) break;
                const double cap = nodes.cap[k];
                std::size_t from = nodes.idx[k];
                const bool split = j < inserts.size() && inserts[j] < nodes.idx[k + 1];
                while (j < inserts.size() && inserts[j] < nodes.idx[k + 1]) {
                    const std::size_t at = inserts[j++];
                    next.cap.push_back(std::min(cap, max_vlim(c, from, at)));
                    next.idx.push_back(at);
                    next.v.push_back(std::min(cap, c.vlim[at]));
                    next_segs.emplace_back();
                    n_v0.push_back(-1.0), n_v1.push_back(-1.0), n_cap.push_back(-1.0);
                    from = at;
                }
                next.cap.push_back(split ? std::min(cap, max_vlim(c, from, nodes.idx[k + 1])) : cap);
                next_segs.push_back(split ? Segment{} : segs[k]);
                n_v0.push_back(split ? -1.0 : prev_v0[k]);
                n_v1.push_back(split ? -1.0 : prev_v1[k]);
                n_cap.push_back(split ? -1.0 : prev_cap[k]);
            }
            std::swap(nodes, next);
            segs.swap(next_segs);
            prev_v0.swap(n_v0);
            prev_v1.swap(n_v1);
            prev_cap.swap(n_cap);
        }
    }
    if (iterations) *iterations = round;
    std::vector<double> node_s;
    node_s.reserve(nodes.idx.size());
    for (std::size_t i : nodes.idx) node_s.push_back(c.s[i]);
    return Plan(std::move(segs), std::move(node_s));
}

PlanResult plan(const BSpline& path, const FeedLimits& limits, const PlanOptions& options) {
    validate(limits);
    PlanResult r;
    r.vlim = sample_velocity_limit(path, limits, options.sampling);
    r.plan = plan_velocity_limit(r.vlim, limits, options, &r.iterations);
    r.length = r.vlim.length();
    r.time = r.plan.time();
    r.feedrate_avg = r.time > 0.0 ? r.length / r.time : 0.0;
    const auto it = std::min_element(r.vlim.vlim.begin(), r.vlim.vlim.end());
    if (it != r.vlim.vlim.end()) {
        const auto i = static_cast<std::size_t>(it - r.vlim.vlim.begin());
        r.vlim_min = *it;
        r.vlim_min_s = r.vlim.s[i];
        r.vlim_min_t = r.vlim.t[i];
    }
    r.nodes = r.plan.node_s().size();
    return r;
}

double acceleration_only_time(const VelocityLimitCurve& c, const FeedLimits& limits) {
    const std::size_t n = c.s.size();
    if (n < 2) return 0.0;
    const double A = limits.accel;
    std::vector<double> u(c.vlim);
    u.front() = 0.0;
    u.back() = 0.0;
    // Samples on a zero-length stretch can be out of order by rounding: a
    // negative ds would make the square roots NaN.
    const auto gap = [&](std::size_t k) { return std::max(0.0, c.s[k + 1] - c.s[k]); };
    for (std::size_t k = 0; k + 1 < n; ++k) u[k + 1] = std::min(u[k + 1], std::sqrt(u[k] * u[k] + 2.0 * A * gap(k)));
    for (std::size_t k = n - 1; k > 0; --k) u[k - 1] = std::min(u[k - 1], std::sqrt(u[k] * u[k] + 2.0 * A * gap(k - 1)));
    double t = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
        // Full acceleration from u[k] meets full braking to u[k+1] at speed vc.
        const double ds = gap(k);
        const double vc = std::sqrt(0.5 * (u[k] * u[k] + u[k + 1] * u[k + 1]) + A * ds);
        t += (2.0 * vc - u[k] - u[k + 1]) / A;
    }
    return t;
}

}  // namespace tpsmooth::feed
