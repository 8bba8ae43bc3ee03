#include "tpsmooth/feed/velocity_limit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "detail/large_buffer.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::feed {

double velocity_limit(double kappa, const FeedLimits& limits) {
    if (!(kappa > 0.0)) return limits.feed;
    return std::min({limits.feed, std::sqrt(limits.accel / kappa), std::cbrt(limits.jerk / (kappa * kappa))});
}

double corner_velocity_limit(double theta, double corner_tolerance, const FeedLimits& limits) {
    if (!(theta > 0.0)) return limits.feed;
    const double c = std::cos(0.5 * theta);
    if (!(c > 0.0) || !(corner_tolerance > 0.0)) return 0.0;
    const double r = corner_tolerance * c / (1.0 - c);  // inf when 1 - c rounds to 0
    return std::isfinite(r) ? velocity_limit(1.0 / r, limits) : limits.feed;
}

namespace detail {
namespace {


// One Bezier span with its first and second hodographs in power form
// (coefficients of u^k, u in [0, 1]), evaluated by Horner's rule: this is the
// planner's inner loop (each sample interval costs 10 speeds and a kappa),
// and Horner needs p multiply-adds per coordinate where de Casteljau needs
// p(p-1)/2 interpolations.
class SpanEval {
public:
    SpanEval(const Bezier& b) : t0_(b.t0), t1_(b.t1) {
        const int p = b.degree();
        std::array<Vec3, 8> h1{};  // Bezier points of the first hodograph
        for (int i = 0; i < p; ++i) h1[at(i)] = p * (b.points[at(i) + 1] - b.points[at(i)]);
        n1_ = p;
        power_form(h1, n1_, c1_);
        n2_ = std::max(p - 1, 0);
        for (int k = 1; k < n1_; ++k) c2_[at(k - 1)] = k * c1_[at(k)];  // derivative of the power form
    }
    double t_at(double u) const { return t0_ + u * (t1_ - t0_); }
    double speed(double u) const { return horner(c1_, n1_, u).norm(); }
    double kappa(double u) const {
        const Vec3 r1 = horner(c1_, n1_, u);
        const double sp = r1.norm();
        // tol::tiny_speed is per unit of the spline's own parameter.
        if (sp < tol::tiny_speed * (t1_ - t0_) || n2_ <= 0) return 0.0;
        const Vec3 r2 = horner(c2_, n2_, u);
        return r1.cross(r2).norm() / (sp * sp * sp);
    }
    // 5-point Gauss-Legendre arc length over [a, b].
    double length(double a, double b) const {
        static constexpr std::array<double, 5> x{0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                                 0.9061798459386640};
        static constexpr std::array<double, 5> w{0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                                 0.2369268850561891, 0.2369268850561891};
        const double h = 0.5 * (b - a), m = 0.5 * (a + b);
        double sum = 0.0;
        for (std::size_t i = 0; i < 5; ++i) sum += w[i] * speed(m + h * x[i]);
        return sum * h;
    }

private:
    static std::size_t at(int i) { return static_cast<std::size_t>(i); }
    // Bezier points q[0..n) of degree n-1 -> power coefficients:
    // c_k = C(n-1, k) sum_i (-1)^(k-i) C(k, i) q_i.
    static void power_form(const std::array<Vec3, 8>& q, int n, std::array<Vec3, 8>& c) {
        const int d = n - 1;
        for (int k = 0; k <= d; ++k) {
            Vec3 sum = Vec3::Zero();
            double binom_ki = 1.0;  // C(k, i)
            for (int i = 0; i <= k; ++i) {
                sum += ((k - i) % 2 == 0 ? binom_ki : -binom_ki) * q[at(i)];
                binom_ki = binom_ki * (k - i) / (i + 1);
            }
            double binom_dk = 1.0;  // C(d, k)
            for (int i = 0; i < k; ++i) binom_dk = binom_dk * (d - i) / (i + 1);
            c[at(k)] = binom_dk * sum;
        }
    }
    static Vec3 horner(const std::array<Vec3, 8>& c, int n, double u) {
        if (n <= 0) return Vec3::Zero();
        Vec3 r = c[at(n - 1)];
        for (int k = n - 2; k >= 0; --k) r = r * u + c[at(k)];
        return r;
    }
    double t0_, t1_;
    std::array<Vec3, 8> c1_{}, c2_{};
    int n1_ = 0, n2_ = 0;
};

struct LocalSample {
    double u, s, vlim;
};

class Sampler {
public:
    Sampler(const SpanEval& span, const FeedLimits& limits, const Resolution& res)
        : span_(span), limits_(limits), res_(res) {}

    double vlim(double u) const { return velocity_limit(span_.kappa(u), limits_); }

    // Appends samples of (ua, ub], halving while the interval is too long or
    // vlim too far from linear across it.
    void emit(std::vector<LocalSample>& out, double ua, double va, double ub, double vb, double sa, double len,
              int depth) const {
        const double um = 0.5 * (ua + ub);
        const double vm = vlim(um);
        const double left = span_.length(ua, um), right = span_.length(um, ub);
        const double vmax = std::max({va, vb, vm});
        const bool split = depth < 48 && len > res_.min_step &&
                           (len > res_.resolution ||
                            std::abs(vm - 0.5 * (va + vb)) > res_.rel_change * vmax);
        if (split) {
            emit(out, ua, va, um, vm, sa, left, depth + 1);
            emit(out, um, vm, ub, vb, sa + left, right, depth + 1);
        } else {
            out.push_back({um, sa + left, vm});
            out.push_back({ub, sa + left + right, vb});
        }
    }

    // Golden-section search for the largest kappa in [a, b] (a curvature peak
    // bracketed by samples), to tol::feed_peak_u in u.
    double peak(double a, double b) const {
        const double g = 0.6180339887498949;
        double c = b - g * (b - a), d = a + g * (b - a);
        double kc = span_.kappa(c), kd = span_.kappa(d);
        while (b - a > tol::feed_peak_u) {
            if (kc > kd) {
                b = d;
                d = c;
                kd = kc;
                c = b - g * (b - a);
                kc = span_.kappa(c);
            } else {
                a = c;
                c = d;
                kc = kd;
                d = a + g * (b - a);
                kd = span_.kappa(d);
            }
        }
        return 0.5 * (a + b);
    }

private:
    const SpanEval& span_;
    const FeedLimits& limits_;
    const Resolution& res_;
};

}  // namespace
}  // namespace detail

VelocityLimitCurve sample_velocity_limit(const BSpline& path, const FeedLimits& limits, const Resolution& res) {
    validate(limits);
    VelocityLimitCurve curve;
    const std::vector<Bezier> spans = path.to_bezier();
    std::vector<detail::LocalSample> local;
    // At least 8 samples a span, on a wiggly path ~45: the storage grows 2.5x
    // at a time on advised huge pages (large_buffer.hpp), since on this kind
    // of machine the page faults of growing by doubling on 4 KiB pages were
    // a third of planning a 10^5-span path (BM_Plan).
    const auto room = [&](std::size_t more) {
        if (curve.s.size() + more <= curve.s.capacity()) return;
        const std::size_t n = 2 * (curve.s.size() + more);
        tpsmooth::detail::reserve_large(curve.s, n, false);
        tpsmooth::detail::reserve_large(curve.vlim, n, false);
        tpsmooth::detail::reserve_large(curve.t, n, false);
    };
    room(spans.size() * 12 + 1);
    double s0 = 0.0;
    for (std::size_t k = 0; k < spans.size(); ++k) {
        const detail::SpanEval span(spans[k]);
        const detail::Sampler sampler(span, limits, res);
        local.clear();
        local.push_back({0.0, 0.0, sampler.vlim(0.0)});
        constexpr int initial = 4;
        for (int i = 0; i < initial; ++i) {
            const double ua = static_cast<double>(i) / initial, ub = static_cast<double>(i + 1) / initial;
            const detail::LocalSample a = local.back();
            sampler.emit(local, ua, a.vlim, ub, sampler.vlim(ub), a.s, span.length(ua, ub), 0);
        }
        // Curvature peaks between samples: locate and add them.
        for (std::size_t i = 1; i + 1 < local.size(); ++i) {
            const double v = local[i].vlim;
            if (!(v < limits.feed) || !(v < local[i - 1].vlim) || !(v <= local[i + 1].vlim)) continue;
            const double u = sampler.peak(local[i - 1].u, local[i + 1].u);
            const double vu = sampler.vlim(u);
            if (!(vu < v) || u == local[i].u) continue;
            const std::size_t at = u < local[i].u ? i : i + 1;
            const detail::LocalSample& before = local[at - 1];
            const detail::LocalSample peak{u, before.s + span.length(before.u, u), vu};
            local.insert(local.begin() + static_cast<std::ptrdiff_t>(at), peak);
            ++i;
        }
        room(local.size());
        for (std::size_t i = 0; i < local.size(); ++i) {
            if (i == 0 && k > 0) {
                // The joint: keep the smaller limit of the two sides, and of
                // the corner when the tangent turns there.
                const Vec3 a = polygon_direction(spans[k - 1].points, false), b = polygon_direction(spans[k].points, true);
                double corner = limits.feed;
                if (a.norm() > 0.0 && b.norm() > 0.0) {
                    const double theta = std::atan2(a.cross(b).norm(), a.dot(b));
                    corner = corner_velocity_limit(theta, res.corner_tolerance, limits);
                }
                curve.vlim.back() = std::min({curve.vlim.back(), local[0].vlim, corner});
                continue;
            }
            curve.s.push_back(s0 + local[i].s);
            curve.vlim.push_back(local[i].vlim);
            curve.t.push_back(span.t_at(local[i].u));
        }
        s0 += local.back().s;
    }
    return curve;
}

}  // namespace tpsmooth::feed
