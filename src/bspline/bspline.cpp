#include "tpsmooth/bspline/bspline.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/core.h>

#include "tpsmooth/bspline/knots.hpp"
#include "detail/large_buffer.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth {
namespace {

using Local = std::array<Vec3, max_degree + 1>;

// de Boor on local points d[0..q] of span k (index into `u`, which is the knot
// vector seen by this degree-q curve).
Vec3 de_boor_local(Local d, const double* u, std::size_t k, int q, double t) {
    const auto qq = static_cast<std::size_t>(q);
    for (std::size_t r = 1; r <= qq; ++r) {
        for (std::size_t j = qq; j >= r; --j) {
            const double lo = u[j + k - qq];
            const double hi = u[j + 1 + k - r];
            const double alpha = (t - lo) / (hi - lo);
            d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
        }
    }
    return d[qq];
}

}  // namespace

BSpline::BSpline(int degree, std::vector<double> knots, std::vector<Vec3> control_points,
                 int dimension)
    : degree_(degree),
      dimension_(dimension),
      knots_(std::move(knots)),
      points_(std::move(control_points)) {
    if (dimension_ != 2 && dimension_ != 3)
        throw InvalidSpline(fmt::format("dimension {}, expected 2 or 3", dimension_));
    validate_knots(knots_, degree_, points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) {
        const Vec3& p = points_[i];
        if (!p.allFinite())
            throw InvalidSpline(fmt::format("control point {} ({}, {}, {}) is not finite, expected finite coordinates",
                                            i, p.x(), p.y(), p.z()));
        if (dimension_ == 2 && p.z() != 0.0)
            throw InvalidSpline(fmt::format("control point {} has z = {} in a 2-D spline, expected z = 0", i, p.z()));
    }
}

BSpline::BSpline(const BSpline& other)
    : degree_(other.degree_),
      dimension_(other.dimension_),
      knots_(detail::copy_large(other.knots_)),
      points_(detail::copy_large(other.points_)) {}

BSpline& BSpline::operator=(const BSpline& other) {
    if (this != &other) *this = BSpline(other);
    return *this;
}

BSpline BSpline::line(const Vec3& a, const Vec3& b, int dimension) {
    return BSpline(1, {0.0, 0.0, 1.0, 1.0}, {a, b}, dimension);
}

std::size_t BSpline::span_count() const { return breakpoints().size() - 1; }

std::vector<double> BSpline::breakpoints() const { return tpsmooth::breakpoints(knots_, degree_); }

bool BSpline::is_planar() const {
    const double z0 = points_.front().z();
    return std::all_of(points_.begin(), points_.end(),
                       [z0](const Vec3& p) { return std::abs(p.z() - z0) <= tol::planar_z; });
}

double BSpline::max_coordinate_magnitude() const {
    double far = 0.0;
    for (const Vec3& p : points_) far = std::max(far, p.cwiseAbs().maxCoeff());
    return far;
}

Vec3 BSpline::eval(double t) const {
    t = std::clamp(t, t_min(), t_max());
    const std::size_t k = find_span(knots_, degree_, t);
    const auto p = static_cast<std::size_t>(degree_);
    Local d;
    for (std::size_t j = 0; j <= p; ++j) d[j] = points_[k - p + j];
    return de_boor_local(d, knots_.data(), k, degree_, t);
}

std::vector<Vec3> BSpline::derivatives(double t, int order) const {
    t = std::clamp(t, t_min(), t_max());
    std::vector<Vec3> out(static_cast<std::size_t>(order) + 1, Vec3::Zero());
    const std::size_t k = find_span(knots_, degree_, t);
    const auto p = static_cast<std::size_t>(degree_);
    // Local derivative control points (NURBS Book eq. 3.8), differenced in place:
    // after r steps, d[0..p-r] are the control points of the r-th derivative
    // with global indices k-p .. k-r.
    Local d;
    for (std::size_t j = 0; j <= p; ++j) d[j] = points_[k - p + j];
    const int top = std::min(order, degree_);
    for (int r = 0; r <= top; ++r) {
        const auto rr = static_cast<std::size_t>(r);
        if (r > 0) {
            const double scale = static_cast<double>(degree_ - r + 1);
            for (std::size_t j = 0; j + rr <= p; ++j) {
                const std::size_t i = k - p + j;  // global index of the new point
                const double span = knots_[i + p + 1] - knots_[i + rr];
                d[j] = scale * (d[j + 1] - d[j]) / span;
            }
        }
        // The r-th derivative has degree p - r and sees the knots shifted by r.
        out[rr] = de_boor_local(d, knots_.data() + rr, k - rr, degree_ - r, t);
    }
    return out;
}

BSpline BSpline::derivative() const {
    if (degree_ <= min_degree)
        throw InvalidSpline(fmt::format("derivative of a degree {} spline, expected degree >= 2", degree_));
    const std::size_t n = points_.size();
    const auto p = static_cast<std::size_t>(degree_);
    // At an interior knot of multiplicity = degree (a C0 joint) the derivative
    // jumps, which no valid clamped spline of degree - 1 can hold.
    for (std::size_t i = p + 1; i + p <= n; ++i)
        if (knots_[i] == knots_[i + p - 1])
            throw InvalidSpline(fmt::format(
                "derivative of a degree {} spline across knot {} of multiplicity {} (a C0 joint), expected "
                "interior multiplicities below the degree",
                degree_, knots_[i], degree_));
    std::vector<Vec3> q(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i)
        q[i] = static_cast<double>(degree_) * (points_[i + 1] - points_[i]) /
               (knots_[i + p + 1] - knots_[i + 1]);
    std::vector<double> u(knots_.begin() + 1, knots_.end() - 1);
    return BSpline(degree_ - 1, std::move(u), std::move(q), dimension_);
}

BSpline BSpline::insert_knot(double u, int times) const {
    if (times <= 0) return *this;
    if (!(u > t_min() && u < t_max()))
        throw InvalidArgument(fmt::format("knot insertion at {}, expected a value strictly inside ({}, {})",
                                          u, t_min(), t_max()));
    const int s = multiplicity(knots_, u);
    if (s + times > degree_)
        throw InvalidArgument(fmt::format(
            "inserting knot {} {} times onto multiplicity {}, expected a resulting multiplicity <= degree {}",
            u, times, s, degree_));
    // NURBS Book algorithm A5.1 (Boehm).
    const int p = degree_;
    const int n = static_cast<int>(points_.size()) - 1;
    const int k = static_cast<int>(find_span(knots_, degree_, u));
    const int r = times;
    std::vector<double> uq(knots_.size() + static_cast<std::size_t>(r));
    for (int i = 0; i <= k; ++i) uq[static_cast<std::size_t>(i)] = knots_[static_cast<std::size_t>(i)];
    for (int i = 1; i <= r; ++i) uq[static_cast<std::size_t>(k + i)] = u;
    for (int i = k + 1; i < static_cast<int>(knots_.size()); ++i)
        uq[static_cast<std::size_t>(i + r)] = knots_[static_cast<std::size_t>(i)];
    std::vector<Vec3> q(points_.size() + static_cast<std::size_t>(r));
    auto P = [&](int i) -> const Vec3& { return points_[static_cast<std::size_t>(i)]; };
    auto Q = [&](int i) -> Vec3& { return q[static_cast<std::size_t>(i)]; };
    auto U = [&](int i) { return knots_[static_cast<std::size_t>(i)]; };
    for (int i = 0; i <= k - p; ++i) Q(i) = P(i);
    for (int i = k - s; i <= n; ++i) Q(i + r) = P(i);
    Local R;
    for (int i = 0; i <= p - s; ++i) R[static_cast<std::size_t>(i)] = P(k - p + i);
    int L = 0;
    for (int j = 1; j <= r; ++j) {
        L = k - p + j;
        for (int i = 0; i <= p - j - s; ++i) {
            const double alpha = (u - U(L + i)) / (U(i + k + 1) - U(L + i));
            R[static_cast<std::size_t>(i)] =
                alpha * R[static_cast<std::size_t>(i + 1)] + (1.0 - alpha) * R[static_cast<std::size_t>(i)];
        }
        Q(L) = R[0];
        Q(k + r - j - s) = R[static_cast<std::size_t>(p - j - s)];
    }
    for (int i = L + 1; i < k - s; ++i) Q(i) = R[static_cast<std::size_t>(i - L)];
    return BSpline(degree_, std::move(uq), std::move(q), dimension_);
}

std::pair<BSpline, BSpline> BSpline::split_at(double u) const {
    const std::array<double, 1> cut{u};
    std::vector<BSpline> pieces = split_at_each(cut);
    return {std::move(pieces[0]), std::move(pieces[1])};
}

std::vector<BSpline> BSpline::split_at_each(std::span<const double> cuts) const {
    for (std::size_t j = 0; j < cuts.size(); ++j) {
        if (!(cuts[j] > t_min() && cuts[j] < t_max()))
            throw InvalidArgument(fmt::format("split at {}, expected a value strictly inside ({}, {})", cuts[j],
                                              t_min(), t_max()));
        if (j > 0 && !(cuts[j] > cuts[j - 1]))
            throw InvalidArgument(fmt::format("split {} at {} <= split {} at {}, expected increasing parameters", j,
                                              cuts[j], j - 1, cuts[j - 1]));
    }
    std::vector<double> extra;
    for (const double u : cuts)
        for (int m = multiplicity(knots_, u); m < degree_; ++m) extra.push_back(u);
    const BSpline c = refine(extra);
    const auto& k = c.knots_;
    const auto& p = c.points_;
    const auto d = static_cast<std::size_t>(degree_);
    // Each cut u now occupies k[first .. first + degree - 1], and the curve
    // passes through p[first - 1] there, the point both pieces share.
    std::vector<BSpline> pieces;
    pieces.reserve(cuts.size() + 1);
    std::size_t from = 0;  // `first` of the previous cut (0: the start)
    auto search = k.begin();
    for (std::size_t j = 0; j <= cuts.size(); ++j) {
        const bool last = j == cuts.size();
        std::size_t to = k.size();
        if (!last) {
            search = std::lower_bound(search, k.end(), cuts[j]);
            to = static_cast<std::size_t>(search - k.begin());
        }
        std::vector<double> knots;
        if (j > 0) knots.assign(d + 1, cuts[j - 1]);
        const std::size_t knot_begin = j > 0 ? from + d : 0;
        const std::size_t knot_end = last ? k.size() : to + d;
        knots.insert(knots.end(), k.begin() + static_cast<std::ptrdiff_t>(knot_begin),
                     k.begin() + static_cast<std::ptrdiff_t>(knot_end));
        if (!last) knots.push_back(cuts[j]);
        const std::size_t point_begin = j > 0 ? from - 1 : 0;
        const std::size_t point_end = last ? p.size() : to;
        std::vector<Vec3> points(p.begin() + static_cast<std::ptrdiff_t>(point_begin),
                                 p.begin() + static_cast<std::ptrdiff_t>(point_end));
        pieces.emplace_back(degree_, std::move(knots), std::move(points), dimension_);
        from = to;
    }
    return pieces;
}

BSpline BSpline::refine(std::span<const double> extra) const {
    if (extra.empty()) return *this;
    for (std::size_t j = 0; j < extra.size(); ++j) {
        if (!(extra[j] > t_min() && extra[j] < t_max()))
            throw InvalidArgument(fmt::format("refinement knot {} ({}), expected a value strictly inside ({}, {})",
                                              j, extra[j], t_min(), t_max()));
        if (j > 0 && extra[j] < extra[j - 1])
            throw InvalidArgument(fmt::format("refinement knot {} ({}) < knot {} ({}), expected sorted knots",
                                              j, extra[j], j - 1, extra[j - 1]));
    }
    // NURBS Book algorithm A5.4: linear in the number of control points + knots.
    const int p = degree_;
    const int n = static_cast<int>(points_.size()) - 1;
    const int m = n + p + 1;
    const int r = static_cast<int>(extra.size()) - 1;
    const int a = static_cast<int>(find_span(knots_, degree_, extra.front()));
    const int b = static_cast<int>(find_span(knots_, degree_, extra.back())) + 1;
    std::vector<Vec3> q(static_cast<std::size_t>(n + r + 2));
    std::vector<double> ub(static_cast<std::size_t>(m + r + 2));
    auto P = [&](int i) -> const Vec3& { return points_[static_cast<std::size_t>(i)]; };
    auto Q = [&](int i) -> Vec3& { return q[static_cast<std::size_t>(i)]; };
    auto U = [&](int i) { return knots_[static_cast<std::size_t>(i)]; };
    auto UB = [&](int i) -> double& { return ub[static_cast<std::size_t>(i)]; };
    auto X = [&](int i) { return extra[static_cast<std::size_t>(i)]; };
    for (int j = 0; j <= a - p; ++j) Q(j) = P(j);
    for (int j = b - 1; j <= n; ++j) Q(j + r + 1) = P(j);
    for (int j = 0; j <= a; ++j) UB(j) = U(j);
    for (int j = b + p; j <= m; ++j) UB(j + r + 1) = U(j);
    int i = b + p - 1;
    int k = b + p + r;
    for (int j = r; j >= 0; --j) {
        while (X(j) <= U(i) && i > a) {
            Q(k - p - 1) = P(i - p - 1);
            UB(k) = U(i);
            --k;
            --i;
        }
        Q(k - p - 1) = Q(k - p);
        for (int l = 1; l <= p; ++l) {
            const int ind = k - p + l;
            double alfa = UB(k + l) - X(j);
            if (alfa == 0.0) {
                Q(ind - 1) = Q(ind);
            } else {
                alfa /= (UB(k + l) - U(i - p + l));
                Q(ind - 1) = alfa * Q(ind - 1) + (1.0 - alfa) * Q(ind);
            }
        }
        UB(k) = X(j);
        --k;
    }
    return BSpline(degree_, std::move(ub), std::move(q), dimension_);
}

std::vector<Bezier> BSpline::to_bezier() const {
    // NURBS Book algorithm A5.6: all segments in one linear sweep.
    const int p = degree_;
    const int m = static_cast<int>(knots_.size()) - 1;
    auto U = [&](int i) { return knots_[static_cast<std::size_t>(i)]; };
    std::vector<Bezier> out;
    out.reserve(span_count());
    std::array<double, max_degree + 1> alphas{};
    int a = p;
    int b = p + 1;
    Bezier cur;
    cur.points.assign(points_.begin(), points_.begin() + p + 1);
    cur.t0 = U(a);
    Bezier next;
    next.points.resize(static_cast<std::size_t>(p + 1));
    while (b < m) {
        const int i = b;
        while (b < m && U(b + 1) == U(b)) ++b;
        const int mult = b - i + 1;
        if (mult < p) {
            const double numer = U(b) - U(a);
            for (int j = p; j > mult; --j) alphas[static_cast<std::size_t>(j - mult - 1)] = numer / (U(a + j) - U(a));
            const int r = p - mult;
            for (int j = 1; j <= r; ++j) {
                const int save = r - j;
                const int s = mult + j;
                for (int kk = p; kk >= s; --kk) {
                    const double alpha = alphas[static_cast<std::size_t>(kk - s)];
                    cur.points[static_cast<std::size_t>(kk)] =
                        alpha * cur.points[static_cast<std::size_t>(kk)] +
                        (1.0 - alpha) * cur.points[static_cast<std::size_t>(kk - 1)];
                }
                if (b < m) next.points[static_cast<std::size_t>(save)] = cur.points[static_cast<std::size_t>(p)];
            }
        }
        cur.t1 = U(b);
        out.push_back(cur);
        if (b < m) {
            for (int j = p - mult; j <= p; ++j)
                next.points[static_cast<std::size_t>(j)] = points_[static_cast<std::size_t>(b - p + j)];
            next.t0 = U(b);
            std::swap(cur, next);
            a = b;
            ++b;
        }
    }
    return out;
}

BSpline from_bezier(std::span<const Bezier> segments, int dimension) {
    if (segments.empty()) throw InvalidArgument("no Bezier segments, expected at least one");
    const int q = segments.front().degree();
    std::vector<double> interior;
    std::vector<Vec3> pts;
    pts.reserve(segments.size() * static_cast<std::size_t>(q) + 1);
    for (std::size_t s = 0; s < segments.size(); ++s) {
        const Bezier& b = segments[s];
        if (b.degree() != q)
            throw InvalidSpline(fmt::format("Bezier segment {} has degree {}, expected {}", s, b.degree(), q));
        if (s > 0) interior.push_back(b.t0);
        pts.insert(pts.end(), b.points.begin() + (s == 0 ? 0 : 1), b.points.end());
    }
    auto knots = clamped_knots(q, segments.front().t0, segments.back().t1, interior, q);
    return BSpline(q, std::move(knots), std::move(pts), dimension);
}

BSpline BSpline::elevate_degree(int times) const {
    if (times <= 0) return *this;
    if (degree_ + times > max_degree)
        throw InvalidArgument(fmt::format("degree elevation to {}, expected at most {}", degree_ + times, max_degree));
    auto segs = to_bezier();
    for (Bezier& b : segs)
        for (int t = 0; t < times; ++t) b = b.elevated();
    return from_bezier(segs, dimension_);
}

BSpline BSpline::reversed() const {
    const double a = t_min();
    const double b = t_max();
    std::vector<double> u(knots_.rbegin(), knots_.rend());
    for (double& x : u) x = a + b - x;
    // a + b - b need not round to a: keep the clamped ends bit-exact.
    const auto p = static_cast<std::size_t>(degree_);
    for (std::size_t i = 0; i <= p; ++i) {
        u[i] = a;
        u[u.size() - 1 - i] = b;
    }
    std::vector<Vec3> q(points_.rbegin(), points_.rend());
    return BSpline(degree_, std::move(u), std::move(q), dimension_);
}

BSpline BSpline::with_control_points(std::vector<Vec3> points) const {
    if (points.size() != points_.size())
        throw InvalidSpline(fmt::format("{} control points, expected {} to match the knots", points.size(),
                                        points_.size()));
    return BSpline(degree_, detail::copy_large(knots_), std::move(points), dimension_);
}

BSpline BSpline::reparameterized(double t0, double t1) const {
    if (!(t1 > t0))
        throw InvalidArgument(fmt::format("parameter range [{}, {}], expected t1 > t0", t0, t1));
    const double a = t_min();
    const double scale = (t1 - t0) / (t_max() - a);
    std::vector<double> u = knots_;
    for (double& x : u) x = t0 + (x - a) * scale;
    // Keep the clamped ends bit-exact.
    const auto p = static_cast<std::size_t>(degree_);
    for (std::size_t i = 0; i <= p; ++i) {
        u[i] = t0;
        u[u.size() - 1 - i] = t1;
    }
    return BSpline(degree_, std::move(u), points_, dimension_);
}

BSpline BSpline::with_dimension(int dimension) const {
    return BSpline(degree_, knots_, points_, dimension);
}

BSpline concatenate(std::span<const BSpline> pieces) {
    if (pieces.empty()) throw InvalidArgument("nothing to concatenate, expected at least one spline");
    int q = 0;
    int dim = 2;
    for (const BSpline& s : pieces) {
        q = std::max(q, s.degree());
        dim = std::max(dim, s.dimension());
    }
    std::vector<double> knots;
    std::vector<Vec3> pts;
    double t = pieces.front().t_min();
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        BSpline s = pieces[i].elevate_degree(q - pieces[i].degree());
        const double len = s.t_max() - s.t_min();
        s = s.reparameterized(t, t + len);
        const auto& u = s.knots();
        const auto qq = static_cast<std::size_t>(q);
        if (i == 0) {
            knots.assign(u.begin(), u.end() - static_cast<std::ptrdiff_t>(qq + 1));
            pts.assign(s.control_points().begin(), s.control_points().end());
        } else {
            // Joint knot t with multiplicity q: one copy of the clamped end of
            // the previous piece is dropped, the first point is shared.
            knots.insert(knots.end(), qq, t);
            knots.insert(knots.end(), u.begin() + static_cast<std::ptrdiff_t>(qq + 1),
                         u.end() - static_cast<std::ptrdiff_t>(qq + 1));
            pts.insert(pts.end(), s.control_points().begin() + 1, s.control_points().end());
        }
        t += len;
    }
    knots.insert(knots.end(), static_cast<std::size_t>(q) + 1, t);
    return BSpline(q, std::move(knots), std::move(pts), dim);
}

}  // namespace tpsmooth
