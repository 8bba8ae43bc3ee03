// Section 3.2: the perturbation loop of the paper's smoother, then the
// certification of its result (convex hull of the difference spline).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <fmt/core.h>

#include "bspline/basis.hpp"
#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/smooth/paper.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::smooth {
namespace {

// The nonzero basis functions at every sample, so that a spline on the
// input's knots is evaluated at all samples in O(samples * (p + 1)) from its
// control points alone.
struct SampleBasis {
    int degree = 0;
    std::vector<std::size_t> first;  // index of the first control point of sample j
    std::vector<double> values;      // (p + 1) basis values per sample
    // Point i's support [u_i, u_{i+p+1}] holds samples lo[i] .. hi[i] - 1
    // (samples are sorted, so they are contiguous).
    std::vector<std::size_t> lo, hi;

    std::size_t size() const { return first.size(); }

    SampleBasis(const BSpline& s, int precision) : degree(s.degree()) {
        const auto p = static_cast<std::size_t>(degree);
        const auto& u = s.knots();
        const std::vector<double> ts = precision_samples(s, precision);
        first.resize(ts.size());
        values.resize(ts.size() * (p + 1));
        lo.assign(s.size(), ts.size());
        hi.assign(s.size(), 0);
        for (std::size_t j = 0; j < ts.size(); ++j) {
            const double t = ts[j];
            const std::size_t k = find_span(u, degree, t);
            const tpsmooth::detail::BasisValues n = tpsmooth::detail::basis_derivatives(u, k, p, t, 0);
            std::copy_n(n.begin(), p + 1, values.begin() + static_cast<std::ptrdiff_t>(j * (p + 1)));
            first[j] = k - p;
            for (std::size_t i = k - p; i <= k; ++i) {
                lo[i] = std::min(lo[i], j);
                hi[i] = std::max(hi[i], j + 1);
            }
        }
    }

    // Values at the samples of the spline with control points c (XY).
    void eval(const std::vector<Vec3>& c, std::vector<Vec3>& out) const {
        const auto p1 = static_cast<std::size_t>(degree) + 1;
        out.resize(size());
        for (std::size_t j = 0; j < size(); ++j) {
            Vec3 v = Vec3::Zero();
            const double* n = &values[j * p1];
            for (std::size_t q = 0; q < p1; ++q) v += n[q] * c[first[j] + q];
            out[j] = v;
        }
    }

    // max over point i's samples of f.
    double support_max(const std::vector<double>& f, std::size_t i) const {
        double m = 0.0;
        for (std::size_t j = lo[i]; j < hi[i]; ++j) m = std::max(m, f[j]);
        return m;
    }
};

double max_of(const std::vector<double>& f) {
    double m = 0.0;
    for (double x : f) m = std::max(m, x);
    return m;
}

void norms(const std::vector<Vec3>& v, std::vector<double>& out) {
    out.resize(v.size());
    for (std::size_t j = 0; j < v.size(); ++j) out[j] = v[j].norm();
}

// Distance along unit `dv` from e to the line through l1, l2, if dv meets it.
std::optional<double> reach(const Vec3& e, const Vec3& dv, const Vec3& l1, const Vec3& l2) {
    const Vec3 line = l2 - l1;
    const Vec3 rel = e - l1;
    const double denom = dv.x() * line.y() - dv.y() * line.x();
    const double len = std::hypot(line.x(), line.y());
    if (!(std::abs(denom) > tol::straight_turn * len)) return std::nullopt;  // parallel
    const double t = -(rel.x() * line.y() - rel.y() * line.x()) / denom;
    return std::abs(t);
}

void check_options(const PaperOptions& o) {
    if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance))
        throw InvalidArgument(fmt::format("tolerance {} mm, expected a positive finite number", o.tolerance));
    if (!(o.alpha >= 0.0) || !std::isfinite(o.alpha))
        throw InvalidArgument(fmt::format("alpha {}, expected a finite number >= 0", o.alpha));
    if (!(o.accuracy >= 0.0) || !std::isfinite(o.accuracy))
        throw InvalidArgument(fmt::format("accuracy {}, expected a finite number >= 0", o.accuracy));
    if (o.max_iterations < 0)
        throw InvalidArgument(fmt::format("max iterations {}, expected >= 0", o.max_iterations));
    if (o.precision < 1)
        throw InvalidArgument(fmt::format("precision {}, expected at least 1 sample per span", o.precision));
}

}  // namespace

SmoothResult smooth_paper(const BSpline& input, const PaperOptions& options) {
    check_options(options);
    if (input.dimension() == 3 && !input.is_planar())
        throw Unsupported(
            "the paper's method works on planar paths, this pass has varying Z, expected a 2-D path "
            "or constant Z (use --method optimal)");

    const double rho = options.tolerance;
    const std::size_t n = input.size();
    const std::vector<Vec3>& p_pts = input.control_points();
    std::vector<Vec3> p_xy(n);
    for (std::size_t i = 0; i < n; ++i) p_xy[i] = Vec3(p_pts[i].x(), p_pts[i].y(), 0.0);
    // The tube's end normals come from the input polygon (section 3.3.1).
    const EndLegs legs{p_xy.size() > 1 ? Vec3(p_xy[1] - p_xy[0]) : Vec3::Zero(),
                       p_xy.size() > 1 ? Vec3(p_xy[n - 2] - p_xy[n - 1]) : Vec3::Zero()};

    const SampleBasis basis(input, options.precision);
    const std::size_t ns = basis.size();

    std::vector<Vec3> disp(n, Vec3::Zero());  // D_i = Q_i - P_i (eq. 2.5)
    std::vector<Vec3> q = p_xy;
    // Eigen vectors are not zeroed by default construction: say so.
    std::vector<Vec3> d_at(ns, Vec3::Zero()), tmp(ns, Vec3::Zero()), delta_at(ns, Vec3::Zero());
    std::vector<double> dev(ns, 0.0), dev_trial(ns), move_norm(ns);
    std::vector<double> sens(n, 1.0), applied(n, 0.0), m(n, 0.0);
    std::vector<Vec3> step(n, Vec3::Zero()), last_step(n, Vec3::Zero()), trial(n, Vec3::Zero());

    SmoothResult res{input, 0, 0.0, 0.0, 0.0, 0.0, false, ""};
    std::string stop = "reached the iteration limit";
    for (int it = 0; it < options.max_iterations; ++it) {
        // 1) categories and directions of the current polygon
        const Categorization cat = categorize(q);
        const std::vector<Vec3> dv = direction_vectors(q, cat, options.alpha, options.fix_ends, legs);

        // 2) sensitivity: spline move / control point move
        if (it == 0) {
            for (std::size_t i = 0; i < n; ++i) trial[i] = rho * dv[i];
            basis.eval(trial, tmp);
            norms(tmp, move_norm);
            for (std::size_t i = 0; i < n; ++i) sens[i] = basis.support_max(move_norm, i) / rho;
        } else {
            norms(delta_at, move_norm);
            for (std::size_t i = 0; i < n; ++i)
                if (applied[i] > 0.0) sens[i] = basis.support_max(move_norm, i) / applied[i];
        }
        for (double& s : sens) s = std::clamp(s, detail::min_sensitivity, 1.0);

        // 3) remaining distance to the band, rescaled into a move
        double largest = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double r = rho - basis.support_max(dev, i);
            m[i] = 0.0;
            if (dv[i].isZero() || r <= options.accuracy * rho) continue;
            m[i] = r / sens[i];
            const Category c = cat.category[i];
            std::optional<double> line;
            if (c == Category::endpoint && n >= 3)
                line = i == 0 ? reach(q[0], dv[0], q[1], q[2]) : reach(q[i], dv[i], q[i - 1], q[i - 2]);
            else if (c != Category::endpoint)
                line = reach(q[i], dv[i], q[i - 1], q[i + 1]);
            if (line) m[i] = std::min(m[i], 0.5 * *line);  // departure: see paper.hpp
            largest = std::max(largest, m[i]);
        }
        if (!(largest > 0.0)) {
            stop = "every point is within the accuracy of the band or has no direction";
            break;
        }

        // 4) apply all moves, halving the step while a sample leaves the band
        for (std::size_t i = 0; i < n; ++i) step[i] = m[i] * dv[i];
        double lambda = 1.0;
        bool inside = false;
        for (int h = 0; h <= detail::max_halvings; ++h) {
            for (std::size_t i = 0; i < n; ++i) trial[i] = disp[i] + lambda * step[i];
            basis.eval(trial, tmp);
            norms(tmp, dev_trial);
            if (max_of(dev_trial) <= rho) {
                inside = true;
                break;
            }
            lambda *= 0.5;
        }
        if (!inside) {
            stop = "the step stalled (no halving kept the samples in the band)";
            break;
        }
        for (std::size_t i = 0; i < n; ++i) {
            last_step[i] = lambda * step[i];
            disp[i] = trial[i];
            q[i] = p_xy[i] + disp[i];
            applied[i] = lambda * m[i];
        }
        for (std::size_t j = 0; j < ns; ++j) delta_at[j] = tmp[j] - d_at[j];
        d_at = tmp;
        dev = dev_trial;
        res.iterations = it + 1;
        norms(delta_at, move_norm);
        if (max_of(move_norm) < detail::stall_move * rho) {
            stop = "the step stalled";
            break;
        }
    }

    // Certification: the sampled loop proves nothing between samples.
    auto spline_of = [&](const std::vector<Vec3>& d) {
        std::vector<Vec3> pts(n);
        for (std::size_t i = 0; i < n; ++i) pts[i] = p_pts[i] + d[i];  // z restored exactly
        return input.with_control_points(std::move(pts));
    };
    auto bound_of = [&](const std::vector<Vec3>& d) {
        return max_norm_bound(difference(spline_of(d), input));
    };
    DeviationBound bound = bound_of(disp);
    std::string fallback;
    if (bound.certified > rho) {
        std::vector<Vec3> base(n);
        for (std::size_t i = 0; i < n; ++i) base[i] = disp[i] - last_step[i];
        if (bound_of(base).certified <= rho) {
            double lo = 0.0, hi = 1.0;  // largest fraction of the last step that holds
            for (int k = 0; k < 30; ++k) {
                const double mid = 0.5 * (lo + hi);
                for (std::size_t i = 0; i < n; ++i) trial[i] = base[i] + mid * last_step[i];
                if (bound_of(trial).certified <= rho) lo = mid;
                else hi = mid;
            }
            for (std::size_t i = 0; i < n; ++i) disp[i] = base[i] + lo * last_step[i];
            fallback = fmt::format("; last step scaled to {:.4g} to certify the band", lo);
        } else {
            // The bound is positively homogeneous in D: scaling D by
            // rho / bound lands on the band; a hair less absorbs rounding.
            double c = rho / bound.certified;
            for (int k = 0; k < 8; ++k) {
                for (std::size_t i = 0; i < n; ++i) trial[i] = c * disp[i];
                if (bound_of(trial).certified <= rho) break;
                c *= 1.0 - 1e-9 * static_cast<double>(1 << k);
            }
            disp = trial;
            fallback = fmt::format("; whole displacement scaled by {:.6g} to certify the band", c);
        }
        bound = bound_of(disp);
    }
    if (!(bound.certified <= rho)) {
        // Unreachable in exact arithmetic; never hand back a path outside the band.
        disp.assign(n, Vec3::Zero());
        bound = DeviationBound{};
        fallback += "; certification failed, displacement dropped";
    }

    res.path = spline_of(disp);
    basis.eval(disp, tmp);
    norms(tmp, dev);
    // Two evaluations of the same D (here and in the bound) round
    // differently by a few ulps; the bound is the proof, the sample cannot
    // exceed it.
    res.deviation_sampled = std::min(max_of(dev), bound.certified);
    res.deviation_certified = bound.certified;
    res.curvature_avg_before = curvature_stats(input, options.precision).average;
    res.curvature_avg_after = curvature_stats(res.path, options.precision).average;
    res.note = fmt::format("paper method: {} after {} iterations{}", stop, res.iterations, fallback);
    if (res.curvature_avg_after > res.curvature_avg_before) {
        res.note += fmt::format("; average curvature went up ({:.6g} -> {:.6g} 1/mm), input returned",
                                res.curvature_avg_before, res.curvature_avg_after);
        res.path = input;
        res.reverted = true;
        res.deviation_sampled = 0.0;
        res.deviation_certified = 0.0;
        res.curvature_avg_after = res.curvature_avg_before;
    }
    return res;
}

}  // namespace tpsmooth::smooth
