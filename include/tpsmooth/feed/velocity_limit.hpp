#pragma once
// The velocity limit curve vlim(s) = min(F, sqrt(A/kappa), cbrt(J/kappa^2))
// of a path, sampled adaptively in arc length.

#include <cstddef>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/feed/limits.hpp"

namespace tpsmooth::feed {

// How finely vlim is sampled. Every knot span gets at least 8 intervals
// (4 uniform in the parameter, each halved once to test it); an interval is
// halved again while it is longer than `resolution` in arc length or while
// vlim at its midpoint is off the chord of its ends by more than
// `rel_change` of the largest of the three values, down to `min_step`. Each interior
// local minimum of the samples (a curvature peak) is then located inside its
// span by golden-section search on kappa and added as a sample.
struct Resolution {
    double resolution = 0.5;   // largest arc-length step, mm
    double rel_change = 0.01;  // largest distance of vlim from its chord, relative
    double min_step = 1e-6;    // no halving below this arc length, mm
};

// Steady motion at speed v on curvature kappa has normal acceleration
// kappa v^2 and normal jerk kappa^2 v^3: vlim keeps both within A and J.
double velocity_limit(double kappa, const FeedLimits& limits);

struct VelocityLimitCurve {
    std::vector<double> s;     // arc length of each sample, increasing, from 0
    std::vector<double> vlim;  // vlim at each sample, mm/s
    std::vector<double> t;     // spline parameter of each sample
    double length() const { return s.empty() ? 0.0 : s.back(); }
};

// Samples vlim along `path` (arc length by 5-point Gauss-Legendre per sample
// interval). At a knot where the curvature jumps the smaller limit is kept.
VelocityLimitCurve sample_velocity_limit(const BSpline& path, const FeedLimits& limits,
                                         const Resolution& resolution = {});

}  // namespace tpsmooth::feed
