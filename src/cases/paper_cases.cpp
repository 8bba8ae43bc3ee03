#include "tpsmooth/cases/paper_cases.hpp"

#include <cmath>
#include <functional>
#include <numbers>

#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/curvature/curvature.hpp"

namespace tpsmooth::cases {
namespace {

using Profile = std::function<double(double)>;

// Points (x, f(x)) on [x0, x1]: `base_step` apart, refined to `fine_step`
// within `reach` of each feature centre, the step growing geometrically
// (factor 1.5) in between so that the interpolating spline does not ring
// where the spacing changes. This is how CAM systems sample: finer where the
// surface turns.
std::vector<Vec3> graded_points(const Profile& f, double x0, double x1, double base_step,
                                const std::vector<double>& centres, double fine_step, double reach) {
    auto step_at = [&](double x) {
        double step = base_step;
        for (double c : centres) {
            const double d = std::abs(x - c);
            double local = d <= reach ? fine_step : fine_step * std::pow(1.5, (d - reach) / (3.0 * fine_step));
            step = std::min(step, local);
        }
        return std::max(step, fine_step);
    };
    std::vector<Vec3> pts;
    for (double x = x0; x < x1 - 1e-9;) {
        pts.emplace_back(x, f(x), 0.0);
        x += step_at(x);
    }
    pts.emplace_back(x1, f(x1), 0.0);
    return pts;
}

double max_curvature(const BSpline& s) { return curvature_stats(s).maximum; }

// Bisection on a monotone parameter so that the path's maximum curvature hits
// `target`: the paper gives each case's maximum curvature, not its shape.
BSpline tune(const std::function<BSpline(double)>& make, double lo, double hi, double target, bool increasing) {
    for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        const bool above = max_curvature(make(mid)) > target;
        if (above == increasing)
            hi = mid;
        else
            lo = mid;
    }
    return make(0.5 * (lo + hi));
}

double bump(double x, double centre, double height, double width) {
    const double u = (x - centre) / width;
    return height * std::exp(-0.5 * u * u);
}

// Case 1: a gentle S-curve with straight run-in and run-out; low curvature
// everywhere (max 0.175 /mm).
BSpline case1() {
    auto make = [](double amplitude) {
        const double L = 200.0;
        auto f = [=](double x) {
            if (x <= 0 || x >= L) return 0.0;
            const double s = std::sin(std::numbers::pi * x / L);
            return amplitude * s * s * std::sin(2 * std::numbers::pi * x / (L / 3));
        };
        return interpolate_cubic(graded_points(f, -20, L + 20, 5.0, {}, 5.0, 0.0));
    };
    return tune(make, 0.5, 40.0, 0.175, true);
}

// Case 2: 376 mm, mostly a long gentle arc, with two tight features (fillets
// of about 0.11 mm radius: max 9 /mm) where the feedrate collapses.
BSpline case2() {
    auto make = [](double width) {
        const double L = 376.0;
        auto f = [=](double x) {
            const double arc = 25.0 * std::sin(std::numbers::pi * x / L);
            return arc + bump(x, 120, 0.6, width) - bump(x, 250, 0.6, width);
        };
        return interpolate_cubic(graded_points(f, 0, L, 8.0, {120, 250}, width, 2 * width));
    };
    return tune(make, 0.05, 5.0, 9.0, false);
}

// Case 3: 210 mm with many high-curvature ripples (max 28 /mm), like a path
// over a badly stitched surface.
BSpline case3() {
    auto make = [](double width) {
        const double L = 210.0;
        const std::vector<double> c{22, 41, 63, 80, 104, 121, 147, 166, 188};
        auto f = [=](double x) {
            double y = 12.0 * std::sin(2 * std::numbers::pi * x / 140.0);
            for (std::size_t i = 0; i < c.size(); ++i)
                y += bump(x, c[i], (i % 2 ? -0.45 : 0.35) * (1.0 + 0.1 * static_cast<double>(i % 3)),
                          width * (1.0 + 0.25 * static_cast<double>(i % 4)));
            return y;
        };
        return interpolate_cubic(graded_points(f, 0, L, 1.5, c, width, 2 * width));
    };
    return tune(make, 0.02, 5.0, 28.0, false);
}

// Case 4: a siping path on a snow-tire mould: a narrow zig-zag (teeth 3 mm
// high, 6 mm pitch) whose corners are rounded with small radii, sampled
// every 0.25 mm as a CAM system would and interpolated.
BSpline case4() {
    const double pitch = 6.0;
    const double height = 3.0;
    const double radius = 0.6;
    const int teeth = 10;
    // Corner vertices of the zig-zag.
    std::vector<Vec3> corners;
    corners.emplace_back(-6.0, 0.0, 0.0);
    for (int i = 0; i <= 2 * teeth; ++i)
        corners.emplace_back(0.5 * pitch * i, (i % 2) ? height : 0.0, 0.0);
    corners.emplace_back(0.5 * pitch * 2 * teeth + 6.0, 0.0, 0.0);
    // Fillet every interior corner with `radius`, then sample the result.
    std::vector<Vec3> pts;
    const double spacing = 0.25;       // on the fillets
    const double line_spacing = 0.25;  // on the straight flanks
    auto sample_line = [&](const Vec3& a, const Vec3& b) {
        const double len = (b - a).norm();
        const int n = std::max(1, static_cast<int>(std::ceil(len / line_spacing)));
        for (int k = 0; k < n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
    };
    Vec3 from = corners.front();
    for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
        const Vec3 c = corners[i];
        const Vec3 din = (c - corners[i - 1]).normalized();
        const Vec3 dout = (corners[i + 1] - c).normalized();
        const double turn = std::acos(std::clamp(din.dot(dout), -1.0, 1.0));
        const double cut = radius * std::tan(turn / 2);
        const Vec3 t0 = c - din * cut;
        const Vec3 t1 = c + dout * cut;
        sample_line(from, t0);
        // Arc from t0 to t1 around the fillet centre.
        const double side = din.x() * dout.y() - din.y() * dout.x() > 0 ? 1.0 : -1.0;
        const Vec3 normal(-din.y() * side, din.x() * side, 0.0);
        const Vec3 centre = t0 + normal * radius;
        const double a0 = std::atan2(t0.y() - centre.y(), t0.x() - centre.x());
        const int n = std::max(2, static_cast<int>(std::ceil(radius * turn / spacing)));
        for (int k = 0; k < n; ++k) {
            const double a = a0 + side * turn * k / n;
            pts.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a), 0.0);
        }
        from = t1;
    }
    sample_line(from, corners.back());
    pts.push_back(corners.back());
    return interpolate_cubic(pts);
}

// Case 5: a straight line interpolated through 39 points 1 mm apart (41
// control points), two of which are noise bumps (0.4 mm up, 0.3 mm down):
// the spline deviates from the line by up to 0.4 mm and rings around them.
BSpline case5() {
    std::vector<Vec3> pts;
    for (int i = 0; i < 39; ++i) {
        double y = 0.0;
        if (i == 12) y = 0.4;
        if (i == 26) y = -0.3;
        pts.emplace_back(1.0 * i, y, 0.0);
    }
    return interpolate_cubic(pts);
}

}  // namespace

std::vector<TestCase> paper_cases() {
    std::vector<TestCase> out;
    out.push_back({"case1-simple.json", "Test Case 1: Simple",
                   "gentle S-curve with straight run-in and run-out, max curvature 0.175 /mm", case1()});
    out.push_back({"case2-medium.json", "Test Case 2: Medium",
                   "376 mm gentle arc with two tight features, max curvature 9 /mm", case2()});
    out.push_back({"case3-complex.json", "Test Case 3: Complex",
                   "210 mm wave with nine high-curvature ripples, max curvature 28 /mm", case3()});
    out.push_back({"case4-snow-tire.json", "Test Case 4: Snow Tire",
                   "siping zig-zag (3 mm teeth, 6 mm pitch) with 0.6 mm corner radii, sampled every 0.25 mm",
                   case4()});
    out.push_back({"case5-line.json", "Test Case 5: Line",
                   "straight line through 39 points 1 mm apart with two noise bumps (+0.4 mm, -0.3 mm), 41 control points", case5()});
    return out;
}

}  // namespace tpsmooth::cases
