#pragma once
// The clamped B-spline value type: degree 1..7, 2-D or 3-D control points.
// A BSpline is never invalid: the constructor throws InvalidSpline.

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "tpsmooth/bspline/bezier.hpp"
#include "tpsmooth/geometry.hpp"

namespace tpsmooth {

inline constexpr int min_degree = 1;
inline constexpr int max_degree = 7;

class BSpline {
public:
    // dimension is 2 (z of every point must be 0) or 3. Throws InvalidSpline.
    BSpline(int degree, std::vector<double> knots, std::vector<Vec3> control_points,
            int dimension = 2);
    // Copies of long splines take storage on huge pages (detail::copy_large):
    // the optimizer copies a 10^6-point path several times, and 4 KiB page
    // faults were a tenth of its run on a virtual machine.
    BSpline(const BSpline& other);
    BSpline& operator=(const BSpline& other);
    BSpline(BSpline&&) noexcept = default;
    BSpline& operator=(BSpline&&) noexcept = default;
    ~BSpline() = default;

    // The chord-free straight spline from a to b, degree 1.
    static BSpline line(const Vec3& a, const Vec3& b, int dimension = 2);

    int degree() const { return degree_; }
    int dimension() const { return dimension_; }
    const std::vector<double>& knots() const { return knots_; }
    const std::vector<Vec3>& control_points() const { return points_; }
    std::size_t size() const { return points_.size(); }
    double t_min() const { return knots_[static_cast<std::size_t>(degree_)]; }
    double t_max() const { return knots_[points_.size()]; }
    // Number of non-empty knot spans (= Bezier segments).
    std::size_t span_count() const;
    // Distinct knot values of the range, first and last included.
    std::vector<double> breakpoints() const;
    Vec3 front() const { return points_.front(); }
    Vec3 back() const { return points_.back(); }
    // True when every control point has the same z (within tol::planar_z).
    bool is_planar() const;
    // The largest |x|, |y| or |z| of a control point: by the convex hull
    // property no point of the curve lies farther out on any axis.
    double max_coordinate_magnitude() const;

    // Point at t (de Boor); t is clamped to [t_min, t_max].
    Vec3 eval(double t) const;
    // Derivatives 0..order at t (result[k] = k-th derivative); order >= 0.
    std::vector<Vec3> derivatives(double t, int order) const;
    Vec3 derivative_at(double t, int k) const { return derivatives(t, k)[static_cast<std::size_t>(k)]; }

    // The derivative curve (degree - 1 >= 1 required, else InvalidSpline).
    BSpline derivative() const;
    // Boehm knot insertion; the curve is unchanged.
    BSpline insert_knot(double u, int times = 1) const;
    // The two pieces either side of the interior parameter u, on [t_min, u]
    // and [u, t_max] (u raised to multiplicity = degree first): exactly the
    // curve, other knots kept. Throws InvalidArgument when u is not interior.
    std::pair<BSpline, BSpline> split_at(double u) const;
    // The pieces between consecutive cut parameters (strictly increasing,
    // interior), each cut raised to multiplicity = degree: split_at at every
    // cut in one knot refinement, O(control points + cuts), where splitting
    // the rest again at each cut copied it every time. Throws InvalidArgument
    // as split_at.
    std::vector<BSpline> split_at_each(std::span<const double> cuts) const;
    // Insert every knot of `extra` (sorted, inside the range).
    BSpline refine(std::span<const double> extra) const;
    // The Bezier segments, one per non-empty span, in order.
    std::vector<Bezier> to_bezier() const;
    // Same curve, degree raised by `times`; interior knots of the result have
    // multiplicity raised so that the new spline equals the old one.
    BSpline elevate_degree(int times = 1) const;
    // Same curve traversed backwards (parameter t -> t_min + t_max - t).
    BSpline reversed() const;
    // Same knots and degree, new control points (count must match).
    BSpline with_control_points(std::vector<Vec3> points) const;
    // Same curve, parameter range mapped affinely to [t0, t1].
    BSpline reparameterized(double t0, double t1) const;
    // Dimension changed to 3 (or to 2 when every z is 0).
    BSpline with_dimension(int dimension) const;

private:
    int degree_;
    int dimension_;
    std::vector<double> knots_;
    std::vector<Vec3> points_;
};

// A from the Bezier segments `segments` (contiguous parameter ranges, same
// degree, each starting where the previous one ends): C0 joints, interior knot
// multiplicity = degree.
BSpline from_bezier(std::span<const Bezier> segments, int dimension);

// Join splines end to start into one spline (parameters continue; joints get
// multiplicity = degree so each piece keeps its shape exactly). Degrees are
// raised to the largest one. Throws InvalidArgument on an empty list.
BSpline concatenate(std::span<const BSpline> pieces);

}  // namespace tpsmooth
