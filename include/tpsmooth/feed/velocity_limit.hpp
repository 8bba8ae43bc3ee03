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
    // Not a step: how far a corner may be rounded (mm), for
    // corner_velocity_limit at every tangent discontinuity of the path.
    double corner_tolerance = 0.01;
};

// The speed at a corner turning by theta (radians) without curvature (a
// tangent discontinuity at a knot): a controller blends it within its path
// tolerance (LinuxCNC's G64 P), and the largest arc that stays within
// `corner_tolerance` of the corner point has radius
// r = tolerance cos(theta/2) / (1 - cos(theta/2)); the limit is vlim on
// curvature 1/r. 0 when theta is a reversal or the tolerance is 0 (the tool
// stops), F when the corner is too slight to matter.
double corner_velocity_limit(double theta, double corner_tolerance, const FeedLimits& limits);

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
// interval). At a knot where the curvature jumps the smaller limit is kept;
// where the tangent turns, corner_velocity_limit too.
VelocityLimitCurve sample_velocity_limit(const BSpline& path, const FeedLimits& limits,
                                         const Resolution& resolution = {});

}  // namespace tpsmooth::feed
