#include "tpsmooth/feed/scurve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tpsmooth::feed {

Ramp Ramp::make(double v0, double v1, double accel, double jerk) {
    Ramp r;
    r.v0 = v0;
    r.v1 = v1;
    r.jerk = jerk;
    const double dv = std::abs(v1 - v0);
    if (dv * jerk >= accel * accel) {  // A is reached: |dv| >= A^2/J
        r.tj = accel / jerk;
        r.ta = dv / accel - accel / jerk;
        r.peak_accel = accel;
    } else {
        r.tj = std::sqrt(dv / jerk);
        r.ta = 0.0;
        r.peak_accel = jerk * r.tj;
    }
    return r;
}

MotionState Ramp::at(double tau) const {
    const double sg = v1 >= v0 ? 1.0 : -1.0;
    const double total = duration();
    tau = std::clamp(tau, 0.0, total);
    MotionState m;
    if (tau <= tj) {
        m.j = sg * jerk;
        m.a = sg * jerk * tau;
        m.v = v0 + 0.5 * sg * jerk * tau * tau;
        m.s = v0 * tau + sg * jerk * tau * tau * tau / 6.0;
    } else if (tau < tj + ta) {
        const double u = tau - tj;
        const double vj = v0 + 0.5 * sg * peak_accel * tj;
        const double sj = v0 * tj + sg * jerk * tj * tj * tj / 6.0;
        m.j = 0.0;
        m.a = sg * peak_accel;
        m.v = vj + sg * peak_accel * u;
        m.s = sj + vj * u + 0.5 * sg * peak_accel * u * u;
    } else {
        // The last phase mirrors the first about the end point: exact end state.
        const double w = total - tau;
        m.j = -sg * jerk;
        m.a = sg * jerk * w;
        m.v = v1 - 0.5 * sg * jerk * w * w;
        m.s = distance() - (v1 * w - sg * jerk * w * w * w / 6.0);
    }
    return m;
}

namespace {

// The tau in [0, hi] with c1 tau + c3 tau^3 / 6 = y, where the derivative
// c1 + c3 tau^2 / 2 (the speed of a jerk phase) is >= 0 on [0, hi]: Newton
// kept inside the bracket, a few steps from a close start.
double solve_jerk_phase(double c1, double c3, double y, double hi) {
    double lo = 0.0;
    // Start where Newton converges monotonically: from above when the cubic
    // is convex (both y/c1 and the pure-jerk time are above the root), from
    // below when it is concave (y/c1 is below it).
    double tau = c1 > 0.0 ? y / c1 : std::cbrt(6.0 * y / std::abs(c3));
    if (c3 > 0.0) tau = std::min(tau, std::cbrt(6.0 * y / c3));
    if (!(tau > lo && tau < hi)) tau = 0.5 * (lo + hi);
    for (int k = 0; k < 100; ++k) {
        const double f = c1 * tau + c3 * tau * tau * tau / 6.0 - y;
        if (f == 0.0) return tau;
        (f > 0.0 ? hi : lo) = tau;
        const double fp = c1 + 0.5 * c3 * tau * tau;
        double next = fp > 0.0 ? tau - f / fp : lo - 1.0;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket
        if (std::abs(next - tau) <= 4.0 * std::numeric_limits<double>::epsilon() * tau || next == tau) return next;
        tau = next;
    }
    return tau;
}

}  // namespace

Ramp::Position Ramp::position_at_distance(double x) const {
    const double total = duration();
    const double d = distance();
    if (x <= 0.0) return {0.0, v0};
    if (x >= d) return {total, v1};
    // The three phases in distance: jerk, constant acceleration, jerk
    // (mirrored about the end), each solved for its own local time.
    const double sg = v1 >= v0 ? 1.0 : -1.0;
    const double s1 = v0 * tj + sg * jerk * tj * tj * tj / 6.0;
    const double vj = v0 + 0.5 * sg * peak_accel * tj;
    const double s2 = s1 + vj * ta + 0.5 * sg * peak_accel * ta * ta;
    if (x <= s1) {
        const double tau = solve_jerk_phase(v0, sg * jerk, x, tj);
        return {tau, v0 + 0.5 * sg * jerk * tau * tau};
    }
    if (x <= s2 && ta > 0.0) {
        // vj u + sg a u^2 / 2 = x - s1: the root without cancellation.
        const double y = x - s1;
        const double v = std::sqrt(std::max(0.0, vj * vj + 2.0 * sg * peak_accel * y));
        const double u = vj + v > 0.0 ? 2.0 * y / (vj + v) : 0.0;
        return {tj + u, v};
    }
    const double w = solve_jerk_phase(v1, -sg * jerk, d - x, tj);
    return {total - w, v1 - 0.5 * sg * jerk * w * w};
}

double Ramp::time_at_distance(double x) const { return position_at_distance(x).tau; }

double Ramp::distance_at_speed(double v) const {
    const bool rising = v1 >= v0;
    const double sg = rising ? 1.0 : -1.0;
    // Speed change from v0, clamped to the ramp's.
    const double dv = std::clamp(sg * (v - v0), 0.0, std::abs(v1 - v0));
    const double dv_jerk = 0.5 * peak_accel * tj;  // change over one jerk phase
    if (dv <= dv_jerk) {
        const double tau = jerk > 0.0 ? std::sqrt(2.0 * dv / jerk) : 0.0;
        return v0 * tau + sg * jerk * tau * tau * tau / 6.0;
    }
    const double s1 = v0 * tj + sg * jerk * tj * tj * tj / 6.0;
    const double vj = v0 + sg * dv_jerk;
    if (dv <= dv_jerk + peak_accel * ta) {
        const double u = peak_accel > 0.0 ? (dv - dv_jerk) / peak_accel : 0.0;
        return s1 + vj * u + 0.5 * sg * peak_accel * u * u;
    }
    // The last jerk phase, timed back from the end: v = v1 - sg J w^2 / 2.
    const double rest = std::max(0.0, std::abs(v1 - v0) - dv);
    const double w = jerk > 0.0 ? std::sqrt(2.0 * rest / jerk) : 0.0;
    return distance() - (v1 * w - sg * jerk * w * w * w / 6.0);
}

double ramp_distance(double v0, double v1, const FeedLimits& limits) {
    return Ramp::make(v0, v1, limits.accel, limits.jerk).distance();
}

double reach(double v0, double d, const FeedLimits& limits) {
    const double A = limits.accel, J = limits.jerk;
    if (d <= 0.0) return v0;
    const double dv_star = A * A / J;  // smallest change that reaches A
    const double d_star = (2.0 * v0 + dv_star) * A / J;
    double dv = 0.0;
    if (d <= d_star) {
        // d = (2 v0 + dv) sqrt(dv / J); with x = sqrt(dv): x^3 + 2 v0 x - d sqrt(J) = 0,
        // one real root (hyperbolic form of Cardano, no cancellation).
        const double p = 2.0 * v0, q = d * std::sqrt(J);
        double x = 0.0;
        if (p <= 0.0) {
            x = std::cbrt(q);
        } else {
            const double r = std::sqrt(p / 3.0);
            x = 2.0 * r * std::sinh(std::asinh(1.5 * q / (p * r)) / 3.0);
        }
        for (int k = 0; k < 2; ++k) {  // Newton polish
            const double f = x * x * x + p * x - q, fp = 3.0 * x * x + p;
            if (fp > 0.0) x -= f / fp;
        }
        dv = x * x;
    } else {
        // d = (2 v0 + dv)/2 (dv/A + A/J): dv^2/(2A) + dv (v0/A + A/(2J)) + v0 A/J - d = 0.
        const double a = 0.5 / A, b = v0 / A + 0.5 * A / J, c = v0 * A / J - d;
        dv = -2.0 * c / (b + std::sqrt(b * b - 4.0 * a * c));
    }
    return v0 + std::max(0.0, dv);
}

Segment Segment::make(double v0, double v1, double length, double cap, const FeedLimits& limits) {
    Segment g;
    g.length = length;
    g.v0 = v0;
    g.v1 = v1;
    const double vm = std::max(v0, v1);
    cap = std::max(cap, vm);
    auto need = [&](double vp) { return ramp_distance(v0, vp, limits) + ramp_distance(vp, v1, limits); };
    double vp = cap;
    if (need(cap) > length) {
        // need() increases with vp: bisect to the last representable feasible speed.
        double lo = vm, hi = cap;
        for (int k = 0; k < 200; ++k) {
            const double mid = 0.5 * (lo + hi);
            if (mid <= lo || mid >= hi) break;
            if (need(mid) <= length)
                lo = mid;
            else
                hi = mid;
        }
        vp = lo;
    }
    g.vp = vp;
    g.up = Ramp::make(v0, vp, limits.accel, limits.jerk);
    g.down = Ramp::make(vp, v1, limits.accel, limits.jerk);
    g.cruise = std::max(0.0, length - g.up.distance() - g.down.distance());
    return g;
}

double Segment::duration() const {
    return up.duration() + (vp > 0.0 ? cruise / vp : 0.0) + down.duration();
}

MotionState Segment::at(double tau) const {
    const double t_up = up.duration();
    const double t_cruise = vp > 0.0 ? cruise / vp : 0.0;
    if (tau <= t_up) return up.at(tau);
    if (tau <= t_up + t_cruise) return {up.distance() + vp * (tau - t_up), vp, 0.0, 0.0};
    MotionState m = down.at(tau - t_up - t_cruise);
    m.s += up.distance() + cruise;
    return m;
}

bool Segment::faster_than(double x, double v) const {
    const double d_up = up.distance();
    // The speed rises from v0 with x on the way up and falls to v1 on the way down.
    if (x <= d_up) return v < v0 || (v < vp && x > up.distance_at_speed(v));
    if (x <= d_up + cruise) return vp > v;
    return v < v1 || (v < vp && x - d_up - cruise < down.distance_at_speed(v));
}

double Segment::speed_at_distance(double x) const {
    const double d_up = up.distance();
    if (x <= d_up) return up.position_at_distance(x).v;
    if (x <= d_up + cruise) return vp;
    return down.position_at_distance(x - d_up - cruise).v;
}

}  // namespace tpsmooth::feed
