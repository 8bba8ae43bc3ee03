#include "tpsmooth/feed/linuxcnc.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <array>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth::feed {
namespace {

// LinuxCNC 2.9's constants (tp/blendmath.h, tp/tp_types.h, the INI defaults).
constexpr double normal_ratio = 0.8660254037844386;  // BLEND_ACC_RATIO_NORMAL: sqrt(1 - 0.5^2)
constexpr double tangential_ratio = 0.5;             // BLEND_ACC_RATIO_TANGENTIAL
constexpr double kink_ratio = 0.1;                   // ARC_BLEND_KINK_RATIO
constexpr double min_segment_cycles = 1.02;          // TP_MIN_SEGMENT_CYCLES
constexpr double blend_gap_cycles = 4.0;             // ARC_BLEND_GAP_CYCLES
constexpr std::size_t max_merged_points = 100;       // canon's naive-CAM chain
constexpr int optimization_cutoff = 4;               // TP_OPTIMIZATION_CUTOFF
constexpr int biarcs_per_control_point = 4;          // canon's NURBS_FEED
constexpr double reversal_rad = 2.0 * std::numbers::pi / 180.0;
constexpr double angle_epsilon = 1e-6;  // TP_ANGLE_EPSILON: unit vectors this close to colinear are
constexpr double infinity = std::numeric_limits<double>::infinity();

// A segment of the planner's queue.
struct Segment {
    double length = 0.0;
    Vec3 t0 = Vec3::UnitX(), t1 = Vec3::UnitX();  // unit tangents at the start and the end
    double radius = infinity;                     // arcs and blends
    bool circular = false;
    Vec3 axis = Vec3::Zero();  // arcs: the unit normal of their plane
    bool blend = false;  // a blend arc: half the acceleration along it, always
    bool rapid = false;
    double target = 0.0;  // requested speed, capped by the machine along the segment
    double acc = 0.0;     // the axes' acceleration along the segment
    PathMode mode = PathMode::blend;
    double p = 0.0;
    double nominal = 0.0;  // length before blends trimmed it
    // The joint after this segment: its speed cap (0: a stop), and whether the
    // planner runs through it (TC_TERM_COND_TANGENT: a tangent joint, a kink
    // or a blend arc; not a stop or a parabolic blend); set while queuing.
    double joint_cap = 0.0;
    bool tangent = false;
    double tail_length = 0.0;  // its length while it was the queue's last segment
    // Kink reduction of the acceleration at the joint before and after this
    // segment (LinuxCNC's kink_accel_reduce_prev and kink_accel_reduce).
    double reduce_start = 0.0, reduce_end = 0.0;
    double acc_reduce() const { return std::max(reduce_start, reduce_end); }
    bool parabolic = false;   // a parabolic blend at either end halves the acceleration
};

// Speed (or acceleration) of the axes along a direction: the largest s with
// |d_i| s <= limit_i for every axis.
double along(const Vec3& d, const Vec3& limit) {
    double worst = 0.0;
    const double n = d.norm();
    if (!(n > 0.0)) return limit.minCoeff();
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(d[i]) / n / limit[i]);
    return worst > 0.0 ? 1.0 / worst : limit.minCoeff();
}

// The in-plane axes' smallest limit for an arc about `axis`.
double in_plane(const Vec3& axis, const Vec3& limit) {
    double m = infinity;
    for (int i = 0; i < 3; ++i)
        if (std::abs(axis[i]) < 1.0 - 1e-9) m = std::min(m, limit[i]);
    return std::isfinite(m) ? m : limit.minCoeff();
}

class Queue {
public:
    explicit Queue(const Machine& m) : m_(m) {}

    void line(const Vec3& a, const Vec3& b, const Move& mv, bool rapid) {
        const Vec3 d = b - a;
        const double len = d.norm();
        if (len < 1e-9) return;
        Segment s;
        s.length = s.nominal = len;
        s.t0 = s.t1 = d / len;
        s.rapid = rapid;
        const double vmax = std::min(along(d, m_.axis_velocity), m_.max_velocity);
        s.target = rapid ? vmax : std::min(mv.feed, vmax);
        // The axes' limits along the line, not [TRAJ]'s: LinuxCNC 2.9 runs a
        // 45-degree line at sqrt(2) times the axes' acceleration (measured).
        s.acc = along(d, m_.axis_acceleration);
        add(s, mv);
    }

    // An arc (or helix) of radius r from a (tangent ta) to b (tangent tb).
    void arc(double length, const Vec3& ta, const Vec3& tb, double r, const Vec3& axis, const Move& mv) {
        if (length < 1e-9) return;
        Segment s;
        s.length = s.nominal = length;
        s.t0 = ta.normalized();
        s.t1 = tb.normalized();
        s.radius = r;
        s.circular = true;
        s.axis = axis.normalized();
        const double a = std::min(in_plane(axis, m_.axis_acceleration), m_.max_acceleration);
        const double vmax = std::min({in_plane(axis, m_.axis_velocity), m_.max_velocity, std::sqrt(a * normal_ratio * r)});
        s.target = std::min(mv.feed, vmax);
        s.acc = a;
        add(s, mv);
    }

    // The queue runs empty: a G64 segment ends on its parabolic term
    // condition, which halves its acceleration (measured: a 100 mm line takes
    // 1.050 s in G64, 1.025 s in G61, at 100 mm/s and 4000 mm/s^2).
    void stop() {
        if (!q_.empty() && !stopped_) {
            q_.back().joint_cap = 0.0;
            q_.back().tangent = false;
            if (q_.back().mode == PathMode::blend) q_.back().parabolic = true;
        }
        stopped_ = true;
    }

    std::vector<Segment> take() {
        stop();
        return std::move(q_);
    }

private:
    void add(Segment s, const Move& mv) {
        s.mode = mv.mode;
        s.p = mv.p;
        if (!q_.empty() && !stopped_) join(q_.back(), s);
        stopped_ = false;
        s.tail_length = s.length;
        q_.push_back(s);
        if (blend_) {
            // The blend arc goes between the trimmed previous segment and `s`.
            Segment arc = *blend_;
            blend_.reset();
            q_.insert(q_.end() - 1, arc);
        }
    }

    // Decides the joint between the queue's last segment `p` and `c`
    // (tpSetupTangent, tpCheckBlendArcType, tpChooseBestBlend).
    void join(Segment& p, Segment& c) {
        p.joint_cap = 0.0;
        p.tangent = false;
        if (p.rapid != c.rapid || p.mode == PathMode::exact_path) return;
        const double cos_turn = std::clamp(p.t1.dot(c.t0), -1.0, 1.0);
        if ((p.t1 + c.t0).squaredNorm() < reversal_rad * reversal_rad) return;
        const double v = std::min(p.target, c.target);
        const Vec3 a_axes = m_.axis_acceleration;
        const double a_inst = v / m_.servo_period + c.acc;
        const Vec3 diff = a_inst * (c.t0 - p.t1);
        double step = 0.0;
        for (int i = 0; i < 3; ++i) step = std::max(step, std::abs(diff[i]) / a_axes[i]);
        if (p.circular || c.circular) step /= tangential_ratio;
        if (step < kink_ratio) {
            p.joint_cap = v;
            p.tangent = true;
            p.reduce_end = c.reduce_start = step;
            return;
        }
        const double kink_vel = v * kink_ratio / step;
        // It stays where the kink is run through (and in G61); tpChooseBestBlend
        // removes it for a blend arc or a parabolic blend.
        p.reduce_end = c.reduce_start = kink_ratio;
        if (p.mode == PathMode::exact_stop) return;

        // Tangent blend arc (blendmath.c, blendComputeParameters).
        const double theta = std::acos(-cos_turn) / 2.0;  // half the angle between the segments
        const double phi = std::numbers::pi - 2.0 * theta;
        // A blend arc is an arc: the in-plane axes' limit binds it as it binds
        // the program's arcs (120 chords on a 200 mm radius braking along their
        // blends: 0.476 s on LinuxCNC, 0.471 s at the lines' own limits).
        const Vec3 normal = p.t1.cross(c.t0);
        const double a_max = std::min({p.acc, c.acc, normal.norm() > 1e-12 ? in_plane(normal.normalized(), m_.axis_acceleration)
                                                                           : m_.axis_acceleration.minCoeff()});
        const double a_n = normal_ratio * a_max;
        std::optional<Segment> arc;
        const double tol_p = p.p > 0 ? p.p : 0.25 * p.nominal;
        const double tol_c = c.p > 0 ? c.p : 0.25 * c.nominal;
        const double tol = std::min({tol_p, tol_c, 0.25 * p.nominal, 0.25 * c.nominal});
        const double l1 = p.circular ? 2.0 / 3.0 * p.length : std::min(p.length, 0.5 * p.nominal);
        const double l2 = c.circular ? c.length / 3.0 : 0.5 * c.length;
        const bool arc_arc_sharp = p.circular && c.circular && theta < std::numbers::pi / 12.0;
        // A blend with an arc lies in the arc's plane: LinuxCNC makes none
        // where the turn leaves it (blendInit3FromLineArc, ...: "not
        // coplanar"; a plunge into an XY arc is blended parabolically).
        bool coplanar = true;
        if (normal.norm() > 1e-12) {
            const Vec3 binormal = normal.normalized();
            for (const Segment* s : {&p, &c})
                if (s->circular) coplanar = coplanar && std::abs(binormal.dot(s->axis)) > 1.0 - angle_epsilon;
        }
        if (theta > 1e-6 && std::numbers::pi / 2.0 - theta > 1e-6 && !arc_arc_sharp && coplanar) {
            const double h = tol / (1.0 - std::sin(theta));
            const double d_geom = std::min({l1, l2, std::cos(theta) * h});
            const double r_geom = std::tan(theta) * d_geom;
            const double v_goal = std::max(p.target, c.target);
            const double v_plan = std::min(std::sqrt(a_n * r_geom), v_goal);
            const double a_p = 0.5 * a_max;
            const double t = std::min(std::sqrt(2.0 * a_p * d_geom), v_plan) / a_p;
            const double r_blend = std::min(t * v_plan / phi, r_geom);
            const double r_plan = std::max(v_plan * v_plan / a_n, r_blend);
            const double d_plan = r_plan / std::tan(theta);
            const double s_arc = r_plan * phi;
            if (r_plan >= 1e-12 && s_arc >= 1e-6 && d_plan <= l1 * (1 + 1e-9) && d_plan <= l2 * (1 + 1e-9)) {
                Segment b;
                b.length = b.nominal = s_arc;
                b.t0 = p.t1;
                b.t1 = c.t0;
                b.radius = r_plan;
                b.circular = true;
                b.blend = true;
                b.target = v_plan;
                b.acc = a_max;
                b.mode = c.mode;
                b.p = c.p;
                b.joint_cap = infinity;  // tangent to c
                b.tangent = true;
                arc = b;
                arc->length = s_arc;
                arc->nominal = d_plan;  // reused below: the length each side gives up
            }
        }
        // Parabolic blend (tpComputeBlendVelocity), judged at half its speed.
        double parabolic = infinity;
        for (const Segment* s : {&p, &c}) {
            const double a = 0.5 * s->acc;
            const double l = 0.5 * s->length;
            const double vi = std::min(std::sqrt(a * l), s->target);
            const double t = std::min(l / vi, vi / a);
            parabolic = std::min(parabolic, std::min(vi, t * a));
        }
        if (c.p > 0 || p.p > 0) {
            const double tol_pb = std::min(p.p > 0 ? p.p : infinity, c.p > 0 ? c.p : infinity);
            parabolic = std::min(parabolic, 2.0 * std::sqrt(0.5 * a_max * tol_pb / std::max(std::cos(theta), 1e-9)));
        }
        const double parabolic_vel = 0.5 * parabolic;
        const double arc_vel = arc ? arc->target : 0.0;
        // The arc wherever it runs the kink faster: LinuxCNC took it over the
        // parabolic blend this estimates faster at 135 and 150 degrees (its
        // legs kept their whole acceleration: measured, 30 mm legs at 400 mm/s).
        if (arc && arc_vel >= kink_vel) {
            const double d = arc->nominal;
            arc->nominal = arc->length;
            p.reduce_end = c.reduce_start = 0.0;
            p.length -= d;
            c.length -= d;
            p.joint_cap = infinity;
            p.tangent = true;
            // A previous line left shorter than a few servo cycles at the blend's
            // speed is absorbed into the arc (blendCheckConsume).
            if (!p.circular && p.length / std::max(arc_vel, 1e-9) < blend_gap_cycles * m_.servo_period &&
                q_.size() >= 2 && q_[q_.size() - 2].joint_cap > 0.0) {
                arc->length += p.length;
                arc->nominal = arc->length;
                p.length = 0.0;
            }
            blend_ = *arc;
            return;
        }
        if (kink_vel >= parabolic_vel) {
            p.joint_cap = kink_vel;
            p.tangent = true;
            return;
        }
        p.joint_cap = parabolic_vel;
        p.reduce_end = c.reduce_start = 0.0;
        p.parabolic = true;
        c.parabolic = true;
    }

    const Machine& m_;
    std::vector<Segment> q_;
    std::optional<Segment> blend_;
    bool stopped_ = true;
};

// The time of a segment of length L from v0 to v1, accelerating at a up to vmax.
double trapezoid_time(double L, double v0, double v1, double vmax, double a) {
    if (!(L > 0.0)) return 0.0;
    const double peak_sq = a * L + 0.5 * (v0 * v0 + v1 * v1);
    if (peak_sq <= vmax * vmax) {
        const double peak = std::sqrt(peak_sq);
        return (2.0 * peak - v0 - v1) / a;
    }
    const double ramps = (2.0 * vmax * vmax - v0 * v0 - v1 * v1) / (2.0 * a);
    return (vmax - v0) / a + (vmax - v1) / a + (L - ramps) / vmax;
}

// One arc of the biarcs canon makes of a G5, G5.1 or G5.2 move (NURBS_FEED):
// from a to b through mid, with the curve's tangents at its ends and its
// radius at its middle.
struct SplinePiece {
    Vec3 a, mid, b, ta, tb;
    double length = 0.0, radius = 0.0;
};

std::vector<SplinePiece> spline_pieces(const Move& mv) {
    const std::size_t n = mv.control_points.size();
    const std::size_t order = static_cast<std::size_t>(mv.degree) + 1;
    if (n < order) return {};
    std::vector<double> knots;
    for (std::size_t i = 0; i < n + order; ++i)
        knots.push_back(i < order ? 0.0 : i < n ? static_cast<double>(i - order + 1) : static_cast<double>(n - order + 1));
    const BSpline s(mv.degree, std::move(knots), mv.control_points, 3);
    const std::size_t steps = n * biarcs_per_control_point;
    const double t0 = s.t_min(), t1 = s.t_max();
    // Each step becomes a biarc: two arcs.
    std::vector<SplinePiece> pieces;
    for (std::size_t k = 0; k < 2 * steps; ++k) {
        const double a = t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(2 * steps);
        const double b = t0 + (t1 - t0) * static_cast<double>(k + 1) / static_cast<double>(2 * steps);
        SplinePiece p{s.eval(a), s.eval(0.5 * (a + b)), s.eval(b), s.derivative_at(a, 1), s.derivative_at(b, 1)};
        if (p.ta.norm() < 1e-12 || p.tb.norm() < 1e-12) continue;
        p.length = (p.b - p.a).norm();
        const double kappa = curvature(s, 0.5 * (a + b));
        p.radius = kappa > 1e-12 ? 1.0 / kappa : 1e12;
        pieces.push_back(p);
    }
    return pieces;
}

void queue_arc(Queue& q, const Move& mv) {
    const Vec3 n = mv.axis.normalized();
    const Vec3 rel = mv.start - mv.center;
    const Vec3 radial = rel - rel.dot(n) * n;
    const double r = radial.norm();
    if (!(r > 0.0)) return;
    const Vec3 u0 = radial / r;
    const double sweep = mv.sweep;
    const double h = (mv.end - mv.start).dot(n);
    const Vec3 u1 = std::cos(sweep) * u0 + std::sin(sweep) * n.cross(u0);
    const double planar = r * sweep;
    const Vec3 ta = planar * n.cross(u0) + h * n;
    const Vec3 tb = planar * n.cross(u1) + h * n;
    const double length = std::hypot(planar, h);
    const double pitch = sweep > 0 ? h / sweep : 0.0;
    q.arc(length, ta, tb, (r * r + pitch * pitch) / r, n, mv);
}

// Canon runs a G17 arc in G64 with Q > 0 whose chord lies within Q of it
// (r (1 - cos(sweep / 2)) < Q) as two G1 moves through its middle, which
// then chain like any other (emccanon.cc's ARC_FEED).
std::optional<std::array<Move, 2>> arc_as_lines(const Move& mv) {
    if (mv.kind != MoveKind::arc || mv.mode != PathMode::blend || !(mv.q > 0.0)) return std::nullopt;
    const Vec3 n = mv.axis.normalized();
    if (std::abs(std::abs(n.z()) - 1.0) > 1e-12) return std::nullopt;
    const Vec3 rel = mv.start - mv.center;
    const Vec3 radial = rel - rel.dot(n) * n;
    const double r = radial.norm();
    if (!(r * (1.0 - std::cos(0.5 * mv.sweep)) < mv.q)) return std::nullopt;
    const double half = 0.5 * mv.sweep;
    Vec3 mid = mv.center + std::cos(half) * radial + std::sin(half) * n.cross(radial);
    mid.z() = 0.5 * (mv.start.z() + mv.end.z());
    std::array<Move, 2> lines{mv, mv};
    for (Move& l : lines) l.kind = MoveKind::line;
    lines[0].end = lines[1].start = mid;
    return lines;
}

// Canon's naive-CAM chain: a run of G1 moves in G64 with Q > 0 goes to the
// planner as one line while every point of it lies within Q of that line.
class MergeChain {
public:
    bool empty() const { return points_.empty(); }
    const std::vector<Vec3>& points() const { return points_; }
    const Move& move() const { return move_; }

    // Whether `mv` (a G1 move in G64 with Q > 0) extends the chain: every end
    // so far within Q of the segment from the chain's start to mv's end
    // (emccanon.cc's linkable), at most 100 ends, not back at the start.
    bool accepts(const Move& mv) const {
        // A G64 line between them flushes the chain (SET_MOTION_CONTROL_MODE).
        if (mv.feed != move_.feed || mv.q != move_.q || mv.p != move_.p || points_.size() > max_merged_points + 1 ||
            (mv.start - points_.back()).norm() > 1e-9 || mv.end == points_.front())
            return false;
        for (std::size_t k = 1; k < points_.size(); ++k)
            if (segment_distance(points_[k], points_.front(), mv.end) > mv.q) return false;
        return true;
    }
    void add(const Move& mv) {
        if (points_.empty()) points_.push_back(mv.start);
        points_.push_back(mv.end);
        move_ = mv;
    }
    void clear() { points_.clear(); }

    // The largest distance of its points from the line segment that replaces
    // them; every point of either lies that close to the other (the chain is
    // a connected path from one end of the segment to the other).
    double deviation() const {
        double worst = 0.0;
        for (std::size_t k = 1; k + 1 < points_.size(); ++k)
            worst = std::max(worst, segment_distance(points_[k], points_.front(), points_.back()));
        return worst;
    }

private:
    static double segment_distance(const Vec3& x, const Vec3& a, const Vec3& b) {
        const Vec3 d = b - a;
        const double len_sq = d.squaredNorm();
        const double t = len_sq > 0.0 ? std::clamp((x - a).dot(d) / len_sq, 0.0, 1.0) : 0.0;
        return (x - (a + t * d)).norm();
    }
    std::vector<Vec3> points_;
    Move move_;
};

bool merges(const Move& mv) { return mv.kind == MoveKind::line && mv.mode == PathMode::blend && mv.q > 0.0; }

// Sends moves on as canon does: G1 moves, and arcs canon runs as two of
// them, in chains, each handed to `emit` when it ends (a move that cannot
// chain is a chain of its own); any other move ends the chain and is left to
// the caller (add returns false).
class LineMerger {
public:
    explicit LineMerger(std::function<void(const MergeChain&)> emit) : emit_(std::move(emit)) {}
    bool add(const Move& mv) {
        if (const auto lines = arc_as_lines(mv)) {
            for (const Move& l : *lines) add(l);
            return true;
        }
        if (mv.kind != MoveKind::line) {
            flush();
            return false;
        }
        if (!chain_.empty() && (!merges(mv) || !chain_.accepts(mv))) flush();
        chain_.add(mv);
        if (!merges(mv)) flush();
        return true;
    }
    void flush() {
        if (chain_.points().size() >= 2) emit_(chain_);
        chain_.clear();
    }
    const MergeChain& open() const { return chain_; }

private:
    std::function<void(const MergeChain&)> emit_;
    MergeChain chain_;
};

// A spline's biarcs as canon sends them on: in G64 with Q > 0 each arc
// whose chord lies within Q of it (r (1 - cos(sweep / 2)) < Q) as two G1
// moves through its middle, which chain with the lines around them, as
// ARC_FEED runs a programmed arc (02_arcs_g5 in G64 P0.04 Q0.04: 52 lines
// and one arc in canon's motion log, 129 arcs in Q0).
void queue_spline(Queue& q, LineMerger& merger, const Move& mv) {
    const bool convert = mv.mode == PathMode::blend && mv.q > 0.0;
    Move line = mv;  // the move's feed and modes, without its control points
    line.kind = MoveKind::line;
    line.control_points.clear();
    for (const SplinePiece& p : spline_pieces(mv)) {
        const Vec3 ta = p.ta.normalized(), tb = p.tb.normalized();
        const double sweep = std::atan2(ta.cross(tb).norm(), ta.dot(tb));
        if (convert && p.radius * (1.0 - std::cos(0.5 * sweep)) < mv.q) {
            line.start = p.a, line.end = p.mid;
            merger.add(line);
            line.start = p.mid, line.end = p.b;
            merger.add(line);
            continue;
        }
        merger.flush();
        q.arc(p.length, p.ta, p.tb, p.radius, Vec3::UnitZ(), mv);
    }
}

}  // namespace

void validate(const Machine& m) {
    const auto ok = [](double v) { return v > 0.0 && std::isfinite(v); };
    if (!ok(m.max_velocity) || !ok(m.max_acceleration) || !ok(m.servo_period) || m.lookahead < 1 ||
        !ok(m.axis_velocity.minCoeff()) || !ok(m.axis_acceleration.minCoeff()) ||
        !std::isfinite(m.axis_velocity.maxCoeff()) || !std::isfinite(m.axis_acceleration.maxCoeff()))
        throw InvalidArgument("machine limits must be positive and finite (velocities, accelerations, servo period)");
}

struct LinuxcncTimer::State {
    explicit State(const Machine& m)
        : machine(m), queue(machine), merger([this](const MergeChain& c) {
              queue.line(c.points().front(), c.points().back(), c.move(), false);
          }) {}
    Machine machine;
    Queue queue;
    LineMerger merger;
    double dwell = 0.0;
};

LinuxcncTimer::LinuxcncTimer(const Machine& machine) {
    validate(machine);
    state_ = std::make_unique<State>(machine);
}

LinuxcncTimer::~LinuxcncTimer() = default;

void LinuxcncTimer::add(const Move& mv) {
    Queue& queue = state_->queue;
    if (mv.kind == MoveKind::spline) {
        queue_spline(queue, state_->merger, mv);
        return;
    }
    if (state_->merger.add(mv)) return;
    switch (mv.kind) {
        case MoveKind::rapid: queue.line(mv.start, mv.end, mv, true); break;
        case MoveKind::line: break;  // the merger's
        case MoveKind::arc: queue_arc(queue, mv); break;
        case MoveKind::spline: break;  // above
        case MoveKind::dwell: queue.stop(); state_->dwell += mv.seconds; break;
        case MoveKind::stop: queue.stop(); break;
    }
}

ControllerTime linuxcnc_time(std::span<const Move> moves, const Machine& machine) {
    LinuxcncTimer timer(machine);
    for (const Move& m : moves) timer.add(m);
    return timer.finish();
}

struct MergeDeviation::State {
    double q = 0.0;
    double largest = 0.0;
    LineMerger merger{[this](const MergeChain& c) { largest = std::max(largest, c.deviation()); }};
};

MergeDeviation::MergeDeviation(double q) : state_(std::make_unique<State>()) { state_->q = q; }
MergeDeviation::~MergeDeviation() = default;
MergeDeviation::MergeDeviation(MergeDeviation&&) noexcept = default;
MergeDeviation& MergeDeviation::operator=(MergeDeviation&&) noexcept = default;

void MergeDeviation::add(const Move& move) {
    State& st = *state_;
    Move mv = move;
    mv.mode = PathMode::blend;
    mv.p = 0.0;  // one G64 P Q for all the moves
    mv.q = st.q;
    // A converted arc bulges from its two lines by r (1 - cos(sweep / 4)),
    // under Q / 4; splines run as biarcs, each arc maybe converted: 2 Q.
    if (mv.kind == MoveKind::spline) st.largest = std::max(st.largest, 2.0 * st.q);
    if (mv.kind == MoveKind::arc && arc_as_lines(mv)) {
        const Vec3 n = mv.axis.normalized();
        const Vec3 rel = mv.start - mv.center;
        const double r = (rel - rel.dot(n) * n).norm();
        st.largest = std::max(st.largest, st.q + r * (1.0 - std::cos(0.25 * mv.sweep)));
    }
    st.merger.add(mv);
}

double MergeDeviation::largest() const { return std::max(state_->largest, state_->merger.open().deviation()); }

double blended_deviation_bound(std::span<const Move> moves, double p, double q) {
    MergeDeviation merged(q);
    for (const Move& mv : moves) merged.add(mv);
    return p + merged.largest();
}

ControllerTime LinuxcncTimer::finish() {
    const Machine& machine = state_->machine;
    ControllerTime result;
    result.dwell = state_->dwell;
    state_->merger.flush();
    std::vector<Segment> segs = state_->queue.take();
    // Segments a blend arc consumed stay in `segs` (length 0): each was the
    // queue's tail once, and its look-ahead walk counts.
    const std::size_t n = segs.size();
    const auto present = [&](std::size_t k) { return segs[k].length > 1e-12; };
    const auto speed_cap = [&](const Segment& s, double length) {
        return std::min(s.target, length / (min_segment_cycles * machine.servo_period));
    };

    // Speed and acceleration caps of each segment as the planner finalizes it.
    std::vector<double> vmax(n), acc(n);
    for (std::size_t k = 0; k < n; ++k) {
        Segment& s = segs[k];
        double v = speed_cap(s, s.length);
        double a = s.acc * (1.0 - s.acc_reduce());
        if (s.parabolic) a *= 0.5;
        if (s.circular) {
            // Arcs, blend arcs and the program's alike, keep BLEND_ACC_RATIO_NORMAL
            // of the acceleration (halved by a parabolic blend) for the turn and
            // BLEND_ACC_RATIO_TANGENTIAL along, whatever their speed (measured:
            // arcs of 10-100 mm radius at 100 and 400 mm/s start at 2000 mm/s^2,
            // after a parabolic blend at 1000).
            v = std::min(v, std::sqrt(normal_ratio * a * s.radius));
            a *= tangential_ratio;
        }
        vmax[k] = v;
        acc[k] = a;
    }

    // LinuxCNC's look-ahead (tpRunOptimization), run as each move enters the
    // queue: from the new, unfinished tail back, each tangent joint gets the
    // speed from which the machine can still stop by the tail. A walk skips
    // the first joint that is not tangent and ends at the second, after
    // `lookahead` + 1 steps, or once more than TP_OPTIMIZATION_CUTOFF of the
    // segments it passed were already at their limit. A joint no later walk
    // reaches keeps its speed: a run of short moves slows down before the
    // long move that follows it (measured: 45 chords of 0.7 mm at 263 mm/s
    // slow to 133 mm/s six chords before a 60 mm line).
    std::vector<double> joint(n, 0.0);
    std::vector<char> at_max(n, 0);
    std::vector<std::ptrdiff_t> before(n, -1);  // the segment queued before, consumed ones left out
    std::ptrdiff_t last = -1;
    for (std::size_t k = 0; k < n; ++k) {
        before[k] = last;
        if (present(k)) last = static_cast<std::ptrdiff_t>(k);
        if (!segs[k].tangent) joint[k] = segs[k].joint_cap;  // a stop, or half the parabolic blend's speed
    }
    for (std::size_t t = 0; t < n; ++t) {
        const Segment& tail = segs[t];
        if (tail.blend || !(tail.tail_length > 1e-12)) continue;  // blend arcs are queued with the move after them
        auto c = static_cast<std::ptrdiff_t>(t);
        int peaks = 0;
        bool passed_non_tangent = false;
        for (int x = 1; x < machine.lookahead + 2; ++x) {
            const std::ptrdiff_t p = before[static_cast<std::size_t>(c)];
            if (p < 0) break;
            const auto pk = static_cast<std::size_t>(p), ck = static_cast<std::size_t>(c);
            if (!segs[pk].tangent) {
                if (passed_non_tangent) break;
                passed_non_tangent = true;
                c = p;
                continue;
            }
            const double limit = std::min({vmax[pk], segs[pk].joint_cap, x == 1 ? speed_cap(tail, tail.tail_length) : vmax[ck]});
            if (x == 1) {
                // The tail may still lose up to half its length to a blend.
                joint[pk] = std::min(limit, std::sqrt(acc[ck] * tail.tail_length));
            } else {
                const double back = std::sqrt(joint[ck] * joint[ck] + 2.0 * acc[ck] * segs[ck].length);
                if (back >= limit) at_max[pk] = 1;
                joint[pk] = std::min(back, limit);
            }
            if (at_max[ck] && ++peaks > optimization_cutoff) break;
            c = p;
        }
    }

    // Forward: what the machine can reach, and the time of each segment.
    double v0 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        if (!present(k)) continue;
        ++result.segments;
        const double v1 = std::min(joint[k], std::sqrt(v0 * v0 + 2.0 * acc[k] * segs[k].length));
        result.motion += trapezoid_time(segs[k].length, v0, v1, std::max({vmax[k], v0, v1}), acc[k]);
        v0 = v1;
    }
    return result;
}

}  // namespace tpsmooth::feed
