#pragma once
// The shortest polyline found within a band of a programmed G1 polyline:
// where the feed, not the acceleration, sets a pass's time (engraving,
// PCB isolation, finishing at a modest feed), the time is the length, and
// a spline smoothed for curvature leaves most of the band unused. Internal
// to smooth.
//
// Two steps, each with its own proof:
// 1. Merge: the program's vertices are thinned to the subset whose polyline
//    is shortest (ties: fewer moves) where every dropped vertex lies within
//    `merge` of the segment that replaces it. The segment and the run it
//    replaces are then within that vertex distance d of each other both
//    ways: the distance to a segment is convex, so each point of the run is
//    within d of the segment; the run is connected from one end of the
//    segment to the other, so its projection covers the segment, and each
//    point of the segment has a point of the run within d.
// 2. Pull: each kept vertex except the ends moves towards the line of its
//    neighbours, by at most what its two segments leave of `band` (band -
//    the larger d). A point of a moved segment is the same blend of its
//    moved ends as of the unmoved ones, so it lies within the larger move of
//    the unmoved segment, which lies within d of the program.
// So the polyline is within max over segments of (d + larger end move) of
// the program, both ways: the bound returned, computed from the final
// vertices.

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "tpsmooth/geometry.hpp"

namespace tpsmooth::smooth::detail {

struct TautPolyline {
    std::vector<std::size_t> kept;  // the program's vertices the polyline's follow, first and last included
    std::vector<Vec3> points;       // the polyline's vertices, one per kept vertex
    std::vector<double> merged;     // each segment's merge deviation d, mm
    double deviation = 0.0;         // proven bound of the distance between it and the program, both ways, mm
};

// How far a vertex between two segments may move: what the band of each
// leaves beside its merge deviation, the smaller, a hair inside so that
// rounding of the move stays inside.
inline double vertex_reach(double band_before, double merged_before, double band_after, double merged_after) {
    return std::max(0.0, std::min(band_before - merged_before, band_after - merged_after) * (1.0 - 1e-12));
}

// Pulls the inner vertices of `q` (the ends stay): each to the point within
// reach[j] of homes[j] nearest the segment between its neighbours, over and
// over, with straight runs laid at once, until they settle (1e-9 of `band`).
// Axes flagged in `fixed` stay at the homes' values. Whether any moved.
bool pull_vertices(std::vector<Vec3>& q, std::span<const Vec3> homes, std::span<const double> reach,
                   const std::array<bool, 3>& fixed, double band);

// The vertices of `points` that stay when runs lying within `eta` of the
// segment between their ends are replaced by it (the first and last
// included): the polyline through them is within `eta` of `points`, both
// ways (the merge of step 1).
std::vector<std::size_t> turning_vertices(std::span<const Vec3> points, double eta);

// The point within `reach` of `home` nearest the segment a-b (where the sum
// of the distances to a and b is smallest, or nearly), with the axes flagged
// in `fixed` left at home's value: a vertex of the pull.
Vec3 pulled_vertex(const Vec3& home, const Vec3& a, const Vec3& b, double reach, const std::array<bool, 3>& fixed);

// `program` has at least two vertices; 0 <= merge < band. An axis constant
// over the program stays exactly constant; the ends stay where they are.
TautPolyline taut_polyline(std::span<const Vec3> program, double band, double merge);

}  // namespace tpsmooth::smooth::detail
