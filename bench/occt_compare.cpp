// What a user has today against tpsmooth: OpenCASCADE's
// GeomAPI_PointsToBSpline fits the points of each of the five cases within
// Tol3D = R, in its approximation mode and in its smoothing mode (weights of
// length, curvature and torsion); tpsmooth's optimal method smooths the same
// path within R. Printed per case and tolerance, as a Markdown table: the
// paper's average curvature (curvature_stats: a mean over parameter-uniform
// samples per knot span, so it depends on where each curve's knots lie), the
// arc-length mean of curvature (integral kappa ds / L, the same for every
// parametrization of a shape, which is what makes curves with different knot
// vectors comparable), the maximum curvature, the distance from the original
// path — sampled (a lower bound of the truth) for OCCT, which gives no proof,
// certified for tpsmooth — and CPU.
//
// Built only when OpenCASCADE is found (`make occt-compare` installs it):
//   build/bin/tpsmooth_occt_compare examples/cases/*.json
#include <GeomAPI_PointsToBSpline.hxx>
#include <GeomAbs_Shape.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Standard_Failure.hxx>
#include <TColgp_Array1OfPnt.hxx>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "tpsmooth/curvature/arc_length_mean.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/io/json.hpp"
#include "tpsmooth/smooth/smooth.hpp"

using namespace tpsmooth;

namespace {

// The path's points as a CAM system would send them: the spline at its
// breakpoints and four points between each pair.
std::vector<Vec3> path_points(const BSpline& s) {
    std::vector<double> breaks;
    for (double k : s.knots())
        if (breaks.empty() || k > breaks.back()) breaks.push_back(k);
    std::vector<Vec3> out;
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i)
        for (int j = 0; j < 5; ++j) out.push_back(s.eval(breaks[i] + (breaks[i + 1] - breaks[i]) * j / 5.0));
    out.push_back(s.eval(breaks.back()));
    return out;
}

std::vector<Vec3> dense(const BSpline& s, int per_span = 64) {
    std::vector<Vec3> out;
    const auto& k = s.knots();
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
        if (!(k[i + 1] > k[i])) continue;
        for (int j = out.empty() ? 0 : 1; j <= per_span; ++j) out.push_back(s.eval(k[i] + (k[i + 1] - k[i]) * j / per_span));
    }
    return out;
}

double distance_to_segment(const Vec3& a, const Vec3& b, const Vec3& q) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    return (a + (len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0) * ab - q).norm();
}

double distance_to_polyline(const std::vector<Vec3>& poly, const Vec3& q) {
    double best = 1e300;
    for (std::size_t i = 0; i + 1 < poly.size(); ++i) best = std::min(best, distance_to_segment(poly[i], poly[i + 1], q));
    return best;
}

// Symmetric sampled (Hausdorff) distance between two dense polylines.
double sampled_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double worst = 0;
    for (const Vec3& q : a) worst = std::max(worst, distance_to_polyline(b, q));
    for (const Vec3& q : b) worst = std::max(worst, distance_to_polyline(a, q));
    return worst;
}

BSpline from_occt(const Geom_BSplineCurve& c) {
    std::vector<double> knots;
    for (int i = 1; i <= c.NbKnots(); ++i)
        for (int m = 0; m < c.Multiplicity(i); ++m) knots.push_back(c.Knot(i));
    std::vector<Vec3> points;
    for (int i = 1; i <= c.NbPoles(); ++i) points.emplace_back(c.Pole(i).X(), c.Pole(i).Y(), c.Pole(i).Z());
    return BSpline(c.Degree(), std::move(knots), std::move(points));
}

template <class F>
auto timed(F&& f, double& seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = f();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

struct Fit {
    std::string name;
    std::optional<BSpline> path;  // empty: OCCT reported failure
    double seconds = 0;
    std::optional<double> certified;  // tpsmooth only
};

// OCCT's degree range ends at 7, tpsmooth's largest degree.
constexpr int occt_max_degree = 7;

std::vector<Fit> fits(const BSpline& in, double R) {
    const std::vector<Vec3> p = path_points(in);
    TColgp_Array1OfPnt pts(1, static_cast<int>(p.size()));
    for (std::size_t i = 0; i < p.size(); ++i) pts.SetValue(static_cast<int>(i) + 1, gp_Pnt(p[i].x(), p[i].y(), p[i].z()));
    std::vector<Fit> out;
    auto occt = [&](std::string name, auto&& make) {
        Fit f{std::move(name), std::nullopt, 0, std::nullopt};
        try {
            const GeomAPI_PointsToBSpline fit = timed(make, f.seconds);
            if (fit.IsDone()) f.path = from_occt(*fit.Curve());
        } catch (const Standard_Failure&) {
        }
        out.push_back(std::move(f));
    };
    occt("OCCT approximation", [&] { return GeomAPI_PointsToBSpline(pts, 3, occt_max_degree, GeomAbs_C2, R); });
    for (const auto& w : {std::array<double, 3>{0.4, 0.2, 0.4}, std::array<double, 3>{0.0, 1.0, 0.0}}) {
        occt(fmt::format("OCCT smoothing {}/{}/{}", w[0], w[1], w[2]),
             [&] { return GeomAPI_PointsToBSpline(pts, w[0], w[1], w[2], occt_max_degree, GeomAbs_C2, R); });
    }
    for (const int rounds : {40, 0}) {  // 40: the default for one path
        smooth::SmoothOptions o;
        o.tolerance = R;
        o.curvature_rounds = rounds;
        Fit f{fmt::format("tpsmooth optimal, {} rounds", rounds), std::nullopt, 0, std::nullopt};
        const smooth::SmoothResult r = timed([&] { return smooth::smooth_path(in, smooth::Method::optimal, o); }, f.seconds);
        f.path = r.path;
        f.certified = r.deviation_certified;
        out.push_back(std::move(f));
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::puts("| case | R mm | method | control points | paper avg curvature % improvement | "
              "arc-length mean curvature 1/mm | arc-length mean % improvement | turning rad | length mm | "
              "max curvature 1/mm | "
              "distance mm | in band | CPU s |");
    std::puts("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (int a = 1; a < argc; ++a) {
        const std::string file = argv[a];
        const io::Program program = io::read_json(io::read_file(file), file);
        const BSpline& in = program.passes.at(0).path;
        const CurvatureStats before = curvature_stats(in);
        const ArcLengthCurvature before_arc = arc_length_curvature(in);
        fmt::print("| {} | — | original path | {} | 0 | {:.5f} | 0 | {:.4f} | {:.3f} | {:.4g} | 0 | — | — |\n", file,
                   in.control_points().size(), before_arc.mean, before_arc.turning, before_arc.length,
                   before.maximum);
        const std::vector<Vec3> original = dense(in);
        for (const double R : {0.025, 0.125, 0.25}) {
            for (const Fit& f : fits(in, R)) {
                if (!f.path) {
                    fmt::print("| {} | {} | {} | — | fit failed | — | — | — | — | — | — | — | {:.3f} |\n", file, R, f.name,
                               f.seconds);
                    continue;
                }
                const CurvatureStats st = curvature_stats(*f.path);
                const double gain = 100.0 * (1.0 - st.average / before.average);
                const ArcLengthCurvature arc = arc_length_curvature(*f.path);
                const double arc_gain = 100.0 * (1.0 - arc.mean / before_arc.mean);
                const double d = f.certified ? *f.certified : sampled_distance(dense(*f.path), original);
                fmt::print(
                    "| {} | {} | {} | {} | {:.2f} | {:.5f} | {:.2f} | {:.4f} | {:.3f} | {:.4g} | {:.5f} {} | {} | {:.3f} |\n",
                    file, R, f.name, f.path->control_points().size(), gain, arc.mean, arc_gain, arc.turning, arc.length,
                    st.maximum, d, f.certified ? "certified" : "sampled", d <= R ? "yes" : "**no**", f.seconds);
            }
        }
    }
}
