#pragma once
// Rounding the corner between two straight G1 legs inside the band: the
// largest arc tangent to both legs that stays within R of them, where the
// controller's model runs it faster than the controller's own blend of the
// corner within R (LinuxCNC 2.9's blend arc with P = R / cos(turn/2) is as
// large, so that is rare at a lone corner: 39 corners of a real engraving).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tpsmooth/feed/linuxcnc.hpp"
#include "tpsmooth/feed/move.hpp"
#include "tpsmooth/geometry.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/io/program.hpp"

namespace tpsmooth::smooth {

// The arc that replaces the corner at `v` between the leg from `a` to `v`
// and the leg from `v` to `b` (in a plane of constant z).
struct CornerArc {
    Vec3 start;       // on leg a-v, where the arc leaves it (tangent)
    Vec3 end;         // on leg v-b, where it joins it (tangent)
    feed::Move move;  // the arc, turning with the corner
    double radius = 0.0;     // mm
    double deviation = 0.0;  // largest distance of the arc from the legs, mm (closed form)
    double turn = 0.0;       // of the corner, rad
};

// The arc tangent to both legs whose distance from them is `deviation` mm
// (reached on the bisector): radius = deviation / (1 - cos(turn / 2)), taking
// radius tan(turn / 2) of each leg. None when the legs do not turn (or turn
// back), are not in one plane of constant z, or when the arc would take
// more than `max_trim_a` of leg a-v or `max_trim_b` of leg v-b (mm from v):
// the deviation is then made smaller to fit, down to `min_deviation`.
std::optional<CornerArc> corner_arc(const Vec3& a, const Vec3& v, const Vec3& b, double deviation,
                                    double max_trim_a, double max_trim_b, double min_deviation);

// The G2/G3 line of the arc, in the program's units, with `decimals`
// decimals, its centre written from its start; then a bare G1 (the legs'
// mode). What the controller runs is within corner_rounding_bound of it.
std::vector<std::string> corner_lines(const CornerArc& arc, bool inch, int decimals);

// How far the arc as written may lie from the exact one, mm: the rounding of
// its start, centre and end to `decimals` decimals.
double corner_rounding_bound(int decimals, bool inch);

// Whether the leg of a pass made of G1 moves alone can be cut short.
bool is_g1_pass(const io::Pass& pass);
// A G1 pass (is_g1_pass) that now ends at `end` / starts at `start`, a point
// on its last / first leg: its polyline, the cubic through it, its moves and
// the parameters of its inner lines follow. A pass cut at its end loses its
// own lines (the last one goes elsewhere); one cut at its start keeps them
// (in absolute distance mode its first line runs to the same point).
void end_pass_at(io::Pass& pass, const Vec3& end);
void start_pass_at(io::Pass& pass, const Vec3& start);

struct CornerOptions {
    double tolerance = 0.0;  // R, mm
    // The controller's blending (G64 P, mm) at the joints of the passes
    // around the arc; it counts against R. 0 with path_control false.
    double blend = 0.0;
    bool path_control = true;  // the arc runs in G64 P<blend> Q0; false: the program's own mode
    feed::Machine machine;     // the controller that judges whether rounding is faster
};

// Rounds, in a stream of G-code items, each corner between two passes that
// follow one another directly (no line between them), both of G1 moves
// alone, in G17 and absolute distance mode, at one feed and in a plane of
// constant z, where the controller's model runs the rounded corner faster
// than the corner blended within the whole of R. The arc comes as a pass of
// its own between the two (io::Pass::corner). Items come out in order.
class CornerRounder {
public:
    CornerRounder(CornerOptions options, std::function<void(io::GcodeItem&&)> emit);
    void push(io::GcodeItem&& item);
    void finish();  // passes on the pass still held
    std::size_t rounded() const { return rounded_; }

private:
    void round(io::Pass& next);
    CornerOptions options_;
    std::function<void(io::GcodeItem&&)> emit_;
    std::optional<io::Pass> held_;
    double held_start_cut_ = 0.0;  // how much of its first leg the held pass lost to the corner before it
    std::size_t rounded_ = 0;
};

}  // namespace tpsmooth::smooth
