#include "tpsmooth/smooth/corner_rounding.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/core.h>

#include "io/gcode/lexer.hpp"
#include "tpsmooth/bspline/interpolate.hpp"

namespace tpsmooth::smooth {

namespace {

constexpr double same_point = 1e-9;         // mm: a joint the two passes share
constexpr double max_turn = 170.0 * std::numbers::pi / 180.0;  // sharper: hardly any arc fits
constexpr double min_turn = 1e-3;           // rad: a joint this straight is no corner
constexpr double leg_share = 0.45;          // of a leg the arc may take (the corner at its other end takes as much)
constexpr double min_share_of_r = 0.1;      // a corner rounded within less than R/10 gains too little
constexpr double faster = 1.0 - 1e-4;       // beyond the model's rounding of equal geometry

Vec3 flat(const Vec3& p) { return Vec3(p.x(), p.y(), 0.0); }

feed::Move arc_move(const Vec3& start, const Vec3& end, const Vec3& center, bool ccw) {
    feed::Move m;
    m.kind = feed::MoveKind::arc;
    m.start = start;
    m.end = end;
    m.center = center;
    m.axis = ccw ? Vec3::UnitZ() : Vec3(-Vec3::UnitZ());
    const Vec3 r0 = flat(start - center), r1 = flat(end - center);
    double sweep = std::atan2(r0.x() * r1.y() - r0.y() * r1.x(), r0.dot(r1));
    if (!ccw) sweep = -sweep;
    m.sweep = sweep < 0.0 ? sweep + 2.0 * std::numbers::pi : sweep;
    return m;
}

// The parameters of a degree-1 polyline's vertices (its inner knots and ends).
std::vector<double> vertex_parameters(const BSpline& polyline) {
    const auto& u = polyline.knots();
    return std::vector<double>(u.begin() + 1, u.end() - 1);
}

// The pass rebuilt on new points as the G-code reader builds a G1 run, its
// inner lines moved to the parameters of the same vertices.
void rebuild(io::Pass& pass, const std::vector<Vec3>& points) {
    const std::vector<double> old_u = vertex_parameters(*pass.programmed);
    pass.programmed = polyline(points, 3);
    pass.path = interpolate_cubic(points, 3);
    const std::vector<double> new_u = vertex_parameters(*pass.programmed);
    for (io::Pass::InnerLine& line : pass.inner_lines) {
        const auto at = std::lower_bound(old_u.begin(), old_u.end(), line.t - 1e-12);
        const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(at - old_u.begin()), new_u.size() - 1);
        line.t = new_u[k];
    }
}

}  // namespace

std::optional<CornerArc> corner_arc(const Vec3& a, const Vec3& v, const Vec3& b, double deviation,
                                    double max_trim_a, double max_trim_b, double min_deviation) {
    if (a.z() != v.z() || b.z() != v.z()) return std::nullopt;
    const Vec3 da = flat(v - a), db = flat(b - v);
    if (!(da.norm() > 0.0) || !(db.norm() > 0.0)) return std::nullopt;
    const Vec3 ta = da.normalized(), tb = db.normalized();
    const double cross = ta.x() * tb.y() - ta.y() * tb.x();
    const double turn = std::atan2(std::abs(cross), ta.dot(tb));
    if (!(turn > min_turn) || turn > max_turn) return std::nullopt;
    // Per mm of deviation: the radius (the arc is nearest the legs' far side
    // on the bisector, r (1 - cos(turn/2)) from them) and how much of each leg it takes.
    const double c = std::cos(turn / 2.0);
    const double r1 = 1.0 / (1.0 - c);
    const double trim1 = r1 * std::tan(turn / 2.0);
    const double dev = std::min({deviation, max_trim_a / trim1, max_trim_b / trim1});
    if (!(dev >= min_deviation) || !(dev > 0.0)) return std::nullopt;
    const double r = r1 * dev, trim = trim1 * dev;
    const Vec3 inside = (tb - ta).normalized();  // the bisector, into the corner
    CornerArc arc;
    arc.start = v - ta * trim;
    arc.end = v + tb * trim;
    arc.move = arc_move(arc.start, arc.end, v + inside * (r / c), cross > 0.0);
    arc.radius = r;
    arc.deviation = dev;
    arc.turn = turn;
    return arc;
}

double corner_rounding_bound(int decimals, bool inch) {
    // Each written number within half a unit of its last decimal: the start
    // (as the pass before wrote it), the centre (that start plus I J) and
    // the end each within sqrt(2) of that, the arc as run within 4 such steps.
    return 4.0 * std::sqrt(2.0) * 0.5 * std::pow(10.0, -decimals) * (inch ? 25.4 : 1.0);
}

std::vector<std::string> corner_lines(const CornerArc& arc, bool inch, int decimals) {
    const double scale = inch ? 1.0 / 25.4 : 1.0;
    const double unit = std::pow(10.0, decimals);
    const auto rounded = [&](double units) { return std::round(units * unit) / unit; };
    const auto number = [&](double units) { return io::detail::format_number(rounded(units), decimals); };
    const feed::Move& m = arc.move;
    return {fmt::format("{} X{} Y{} I{} J{}", m.axis.z() > 0.0 ? "G3" : "G2", number(m.end.x() * scale),
                        number(m.end.y() * scale), number((m.center.x() - m.start.x()) * scale),
                        number((m.center.y() - m.start.y()) * scale)),
            "G1"};
}

bool is_g1_pass(const io::Pass& pass) {
    if (!pass.programmed || pass.programmed->degree() != 1 || pass.keep_reason || pass.moves.empty()) return false;
    return std::all_of(pass.moves.begin(), pass.moves.end(),
                       [](const feed::Move& m) { return m.kind == feed::MoveKind::line; });
}

void end_pass_at(io::Pass& pass, const Vec3& end) {
    std::vector<Vec3> points = pass.programmed->control_points();
    points.back() = end;
    rebuild(pass, points);
    pass.moves.back().end = end;
    pass.source_lines.clear();
    pass.cut_short = true;
}

void start_pass_at(io::Pass& pass, const Vec3& start) {
    std::vector<Vec3> points = pass.programmed->control_points();
    points.front() = start;
    rebuild(pass, points);
    pass.moves.front().start = start;
    pass.gcode.start_position = start;
}

CornerRounder::CornerRounder(CornerOptions options, std::function<void(io::GcodeItem&&)> emit)
    : options_(std::move(options)), emit_(std::move(emit)) {}

void CornerRounder::push(io::GcodeItem&& item) {
    if (auto* pass = std::get_if<io::Pass>(&item)) {
        io::Pass next = std::move(*pass);
        double cut = 0.0;
        if (held_) {
            const Vec3 joint = next.programmed ? next.programmed->control_points().front() : Vec3::Zero();
            round(next);
            if (next.programmed) cut = (next.programmed->control_points().front() - joint).norm();
            emit_(std::move(*held_));
        }
        held_ = std::move(next);
        held_start_cut_ = cut;
        return;
    }
    finish();
    emit_(std::move(item));
}

void CornerRounder::finish() {
    if (held_) emit_(std::move(*held_));
    held_.reset();
}

void CornerRounder::round(io::Pass& next) {
    io::Pass& prev = *held_;
    if (!is_g1_pass(prev) || !is_g1_pass(next)) return;
    const io::GcodeState& s = prev.gcode;
    const io::GcodeState& t = next.gcode;
    if (s.incremental || t.incremental || s.plane != 170 || t.plane != 170 || s.inch != t.inch) return;
    const feed::Move& last = prev.moves.back();
    const feed::Move& first = next.moves.front();
    if (last.feed != first.feed || last.mode != first.mode || last.p != first.p || last.q != first.q) return;
    const std::vector<Vec3>& pa = prev.programmed->control_points();
    const std::vector<Vec3>& pb = next.programmed->control_points();
    const Vec3 a = pa[pa.size() - 2], v = pa.back(), b = pb[1];
    if ((pb.front() - v).norm() > same_point) return;
    if ((last.start - a).norm() > same_point || (last.end - v).norm() > same_point) return;
    if ((first.start - v).norm() > same_point || (first.end - b).norm() > same_point) return;

    const double R = options_.tolerance;
    // The decimals of the arc: the unit's usual ones, more while rounding
    // would take over a twentieth of R.
    int decimals = s.inch ? 5 : 4;
    while (decimals < 8 && corner_rounding_bound(decimals, s.inch) > R / 20.0) ++decimals;
    const double blend = options_.path_control ? options_.blend : 0.0;
    const double room = R - blend - corner_rounding_bound(decimals, s.inch);
    const double leg_a = (v - a).norm() + (pa.size() == 2 ? held_start_cut_ : 0.0);
    std::optional<CornerArc> arc =
        corner_arc(a, v, b, room, leg_share * leg_a, leg_share * (b - v).norm(), min_share_of_r * R);
    if (!arc) return;
    // The arc's ends on the grid of its decimals: the legs end and start
    // there as written, with no digits beyond the arc's own (the start within
    // half a unit per axis, as corner_rounding_bound counts it).
    const double per_mm = std::pow(10.0, decimals) / (s.inch ? 25.4 : 1.0);
    const auto on_grid = [&](Vec3 q) {
        for (int k = 0; k < 2; ++k) q[k] = std::round(q[k] * per_mm) / per_mm;
        return q;
    };
    arc->start = arc->move.start = on_grid(arc->start);
    arc->end = arc->move.end = on_grid(arc->end);

    // Judged on the model: the two legs with the corner blended as widely
    // as R allows (LinuxCNC's blend arc, tangent to both legs, comes within
    // P of the corner and P cos(turn/2) of the legs) against the legs cut
    // short and the arc, blended within what the passes around them use.
    const auto in_mode = [&](feed::Move m, double p) {
        if (options_.path_control) m.mode = feed::PathMode::blend, m.p = p, m.q = 0.0;
        return m;
    };
    const double widest = R / std::cos(arc->turn / 2.0);
    const std::vector<feed::Move> sharp{in_mode(last, widest), in_mode(first, widest)};
    std::vector<feed::Move> round_moves{in_mode(last, blend)};
    round_moves.back().end = arc->start;
    feed::Move turn = arc->move;
    turn.feed = last.feed;
    turn.line = prev.source_line_end;
    turn.mode = last.mode, turn.p = last.p, turn.q = last.q;
    round_moves.push_back(in_mode(turn, blend));
    round_moves.push_back(in_mode(first, blend));
    round_moves.back().start = arc->end;
    const double t_sharp = feed::linuxcnc_time(sharp, options_.machine).motion;
    const double t_round = feed::linuxcnc_time(round_moves, options_.machine).motion;
    if (!(t_round < t_sharp * faster)) return;

    end_pass_at(prev, arc->start);
    start_pass_at(next, arc->end);
    io::Pass corner{BSpline::line(arc->start, arc->end, 3), prev.source_line_end};
    corner.corner = true;
    corner.source_line_end = prev.source_line_end;
    corner.gcode = s;
    corner.gcode.start_position = arc->start;
    corner.gcode.feed_word_in_pass = false;
    corner.gcode.motion_after = 10;  // the bare G1 after the arc
    corner.moves.assign(round_moves.begin() + 1, round_moves.end() - 1);
    corner.source_lines = corner_lines(*arc, s.inch, decimals);
    corner.write_source = true;
    if (options_.path_control) corner.source_blend = feed::BlendTolerance{blend, 0.0};
    emit_(std::move(prev));
    held_.reset();
    held_.emplace(std::move(corner));
    ++rounded_;
}

}  // namespace tpsmooth::smooth
