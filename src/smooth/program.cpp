#include "tpsmooth/smooth/program.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/core.h>

#include "tpsmooth/band/difference.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "io/curve_rounding.hpp"
#include "smooth/taut_polyline.hpp"

namespace tpsmooth::smooth {

double default_allowance(double tolerance) { return std::max(io::min_chord, tolerance / 10.0); }

PassUnsupported::PassUnsupported(std::size_t pass, const std::string& message)
    : Unsupported(message), pass_(pass) {}

Unsupported at_pass(const std::string& input, const PassUnsupported& e, std::size_t source_line) {
    return Unsupported(source_line ? fmt::format("{}:{}:1", input, source_line) : fmt::format("{}: pass {}", input, e.pass() + 1),
                       e.what());
}

void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn) {
    if (n == 0) return;
    std::size_t threads = jobs > 0 ? static_cast<std::size_t>(jobs) : std::max(1u, std::thread::hardware_concurrency());
    threads = std::min(threads, n);
    // Each index is claimed once and its result lands in its own slot, so the
    // order in which threads finish never shows in the output.
    std::vector<std::exception_ptr> errors(n);
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t i = next++; i < n; i = next++) {
            try {
                fn(i);
            } catch (...) {
                errors[i] = std::current_exception();
            }
        }
    };
    if (threads == 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        pool.reserve(threads);
        for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
        for (std::thread& t : pool) t.join();
    }
    for (const std::exception_ptr& e : errors) {
        if (e) std::rethrow_exception(e);
    }
}

struct OrderedPipeline::Task {
    std::function<void()> work;
    std::function<void()> then;
    std::size_t bytes = 0;
    bool done = false;  // guarded by Shared::mutex
    std::exception_ptr error;
};

struct OrderedPipeline::Shared {
    std::mutex mutex;
    std::condition_variable queued;  // work for the threads, or stop
    std::condition_variable done;    // a task's work finished
    std::deque<std::shared_ptr<Task>> work;
    bool stop = false;
};

OrderedPipeline::OrderedPipeline(int jobs, std::size_t window, std::size_t budget)
    : shared_(std::make_shared<Shared>()), window_(std::max<std::size_t>(window, 1)), budget_(budget) {
    const std::size_t threads = jobs > 0 ? static_cast<std::size_t>(jobs) : std::max(1u, std::thread::hardware_concurrency());
    if (threads <= 1) return;
    for (std::size_t t = 0; t < threads; ++t) {
        threads_.emplace_back([shared = shared_] {
            for (;;) {
                std::shared_ptr<Task> task;
                {
                    std::unique_lock lock(shared->mutex);
                    shared->queued.wait(lock, [&] { return shared->stop || !shared->work.empty(); });
                    if (shared->stop) return;
                    task = std::move(shared->work.front());
                    shared->work.pop_front();
                }
                std::exception_ptr error;
                try {
                    task->work();
                } catch (...) {
                    error = std::current_exception();
                }
                {
                    const std::lock_guard lock(shared->mutex);
                    task->error = error;
                    task->done = true;
                }
                shared->done.notify_all();
            }
        });
    }
}

OrderedPipeline::~OrderedPipeline() {
    {
        const std::lock_guard lock(shared_->mutex);
        shared_->stop = true;
        shared_->work.clear();
    }
    shared_->queued.notify_all();
    for (std::thread& t : threads_) t.join();
}

void OrderedPipeline::pop_front() {
    const std::shared_ptr<Task> task = std::move(order_.front());
    order_.pop_front();
    if (task->work) {
        std::unique_lock lock(shared_->mutex);
        shared_->done.wait(lock, [&] { return task->done; });
        --in_flight_;
        bytes_ -= task->bytes;
    }
    if (task->error) std::rethrow_exception(task->error);
    if (task->then) task->then();
}

void OrderedPipeline::pass_on_ready() {
    while (!order_.empty() && !order_.front()->work) pop_front();
}

void OrderedPipeline::submit(std::function<void()> work, std::function<void()> then, std::size_t bytes) {
    auto task = std::make_shared<Task>();
    task->work = std::move(work);
    task->then = std::move(then);
    if (task->work) {
        // Make room first, so that the window holds at most window_ tasks.
        while (!order_.empty() && (in_flight_ + 1 > window_ || (in_flight_ > 0 && bytes_ + bytes > budget_))) {
            pop_front();
            pass_on_ready();
        }
        task->bytes = bytes;
        ++in_flight_;
        bytes_ += bytes;
        if (threads_.empty()) {
            try {
                task->work();
            } catch (...) {
                task->error = std::current_exception();
            }
            task->done = true;
        } else {
            {
                const std::lock_guard lock(shared_->mutex);
                shared_->work.push_back(task);
            }
            shared_->queued.notify_one();
        }
    }
    order_.push_back(std::move(task));
    pass_on_ready();
}

void OrderedPipeline::finish() {
    while (!order_.empty()) pop_front();
}

namespace {

// The G1 drawing's chord error: as given, else the default.
double chord_of(const ProgramOptions& options) {
    return options.chord > 0.0 ? options.chord : default_allowance(options.smooth.tolerance);
}

// The diagonal of the box around a path's control points, mm.
double swallow_extent(const BSpline& path) {
    Vec3 lo = path.control_points().front(), hi = lo;
    for (const Vec3& p : path.control_points()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    return (hi - lo).norm();
}

// The smoothed path with every axis that is constant in the programmed one
// (a pass at one depth, a raster line in one XZ plane) set back to the
// programmed value exactly, so that the pass stays in its plane (the
// smoother moves such an axis by rounding, 1e-7 mm). Returns how far any
// control point moved: by the convex hull property, the most the path did.
double keep_planes(BSpline& path, const BSpline& programmed) {
    std::vector<Vec3> points = path.control_points();
    const std::vector<Vec3>& prog = programmed.control_points();
    double moved = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double v = prog.front()[k];
        if (!std::all_of(prog.begin(), prog.end(), [&](const Vec3& p) { return p[k] == v; })) continue;
        for (Vec3& p : points) moved = std::max(moved, std::abs(p[k] - v)), p[k] = v;
    }
    if (moved > 0.0) path = BSpline(path.degree(), path.knots(), std::move(points), path.dimension());
    return moved;
}

SmoothResult kept(const BSpline& path, const std::string& note) {
    return SmoothResult{path, 0, 0.0, 0.0, 0.0, 0.0, false, note};
}

}  // namespace

namespace {

PassOutcome smooth_in_band(const io::Pass& pass, const ProgramOptions& options) {
    const double R = options.smooth.tolerance;
    if (!(R > 0.0) || !std::isfinite(R))
        throw InvalidArgument(fmt::format("tolerance {}, expected a positive finite number of mm", R));
    SmoothOptions o = options.smooth;
    if (!o.fix_ends) o.fix_ends = true;  // joints between passes stay where they were
    if (!o.curvature_rounds) o.curvature_rounds = 0;  // throughput: the energy stage alone
    o.fix_joints = true;  // where one move meets the next: corners stay corners, tangent joints tangent

    const bool as_polyline = options.chord_everywhere || !pass.path.is_planar();
    // Drawn as G1 or arcs within the chord, or written as curves on a grid (io/curve_rounding).
    const bool inch = pass.gcode.inch;
    const double drawing =
        as_polyline            ? chord_of(options)
        : options.curves_rounded ? io::detail::curve_rounding_bound(io::detail::curve_decimals(chord_of(options), inch), inch)
                                 : 0.0;
    const double allowance = drawing + options.blend + pass.programmed_error;
    const double budget = R - allowance;
    // A G1 run is smoothed from the cubic through its points. Where that
    // cubic strays from the polyline (long legs, sharp turns: 0.01 mm on a
    // noisy contour of 0.5 mm steps) it starts from the cubic through the
    // points with every leg cut into 2, 4 or 8 equal parts: the same polyline
    // on the same chord-length parameters, a cubic closer to it.
    BSpline start = pass.path;
    std::optional<BSpline> programmed = pass.programmed;
    double interp = programmed ? deviation_bound(start, *programmed).certified : 0.0;
    if (programmed && programmed->degree() == 1 && budget > 0.0 && interp > 0.5 * budget) {
        const std::vector<Vec3>& points = programmed->control_points();
        for (const int parts : {2, 4, 8}) {
            std::vector<Vec3> dense{points.front()};
            dense.reserve(points.size() * static_cast<std::size_t>(parts));
            for (std::size_t k = 1; k < points.size(); ++k)
                for (int j = 1; j <= parts; ++j)
                    dense.push_back(points[k - 1] + (points[k] - points[k - 1]) * (static_cast<double>(j) / parts));
            // On the programmed polyline's own parameter range (the chord
            // lengths of the parts add up to the leg's within rounding).
            const double t0 = programmed->t_min(), t1 = programmed->t_max();
            BSpline cubic = interpolate_cubic(dense, start.dimension()).reparameterized(t0, t1);
            BSpline poly = polyline(dense, start.dimension()).reparameterized(t0, t1);
            const double d = deviation_bound(cubic, poly).certified;
            if (d < interp) {
                start = std::move(cubic);
                programmed = std::move(poly);
                interp = d;
            }
            if (interp <= 0.5 * budget) break;
        }
    }
    auto outcome = [&](SmoothResult r, double used, double dev, bool unchanged, std::string note) {
        PassOutcome o{std::move(r)};
        o.interpolation_deviation = interp;
        o.deviation_programmed = dev + pass.programmed_error;
        o.allowance = allowance;
        o.tolerance_used = used;
        o.unchanged = unchanged;
        o.note = std::move(note);
        return o;
    };
    // Kept means the moves as programmed: a G1 run goes back to its polyline
    // (written as exact G1 / straight G5), not to the interpolating cubic,
    // which may be farther than R from it.
    auto keep = [&](const std::string& why) {
        return outcome(kept(pass.programmed ? *pass.programmed : pass.path, why), 0.0, 0.0, true, why);
    };
    if (pass.keep_reason) return keep(*pass.keep_reason);
    // A band as wide as the pass could shrink it to nothing: kept.
    const double extent = swallow_extent(pass.programmed ? *pass.programmed : pass.path);
    if (R > 0.25 * extent) {
        PassOutcome k = keep(fmt::format("kept: R = {} mm is not small against the pass's extent of {:.6g} mm (a "
                                         "band that wide could shrink it to a point)", R, extent));
        k.swallowed = true;
        return k;
    }
    if (budget <= 0.0) {
        return keep(fmt::format("chord, blending and arc errors ({:.6g} mm) leave no tolerance of R = {} mm: pass kept as programmed",
                                allowance, R));
    }
    // Certified distance of a smoothed path from the programmed one: directly
    // (common basis, same parameters), and through the interpolant (triangle
    // inequality); the smaller bound is still a proof.
    auto certify = [&](SmoothResult& r) {
        const double moved = keep_planes(r.path, programmed ? *programmed : pass.path);
        if (!programmed) return r.deviation_certified + moved;
        const double direct = deviation_bound(r.path, *programmed).certified;
        const double via = r.reverted ? interp : r.deviation_certified + interp + moved;
        return std::min(direct, via);
    };

    o.tolerance = budget;
    SmoothResult first = smooth_path(start, options.method, o);
    const double dev = certify(first);
    if (dev <= budget) return outcome(std::move(first), budget, dev, false, "");
    const double reduced = budget - interp;
    if (reduced <= 0.0) {
        return keep(fmt::format("the interpolating spline is {:.6g} mm from the programmed polyline, leaving no "
                                "tolerance of R = {} mm: pass kept as programmed",
                                interp, R));
    }
    o.tolerance = reduced;
    SmoothResult second = smooth_path(start, options.method, o);
    const double dev2 = certify(second);
    return outcome(std::move(second), reduced, dev2, false,
                   fmt::format("tolerance reduced to {:.6g} mm by the interpolation's deviation {:.6g} mm from "
                               "the programmed polyline",
                               reduced, interp));
}

// How far LinuxCNC may run the pass from its programmed path in the
// program's own path-control mode, mm: G64 P p Q q as feed::blended_deviation_bound
// (corners within p of the moves merged within q: P0.01 Q0.01 ran a noisy
// contour 0.0104 mm off), plain G64 without bound, G61 and G61.1 none.
double own_blending(const io::Pass& pass) {
    const io::GcodeState& s = pass.gcode;
    if (s.path_mode != feed::PathMode::blend) return 0.0;
    if (!(s.blend_p > 0.0)) return std::numeric_limits<double>::infinity();
    const double scale = s.inch ? 25.4 : 1.0;
    const double q = s.blend_q >= 0.0 ? s.blend_q : s.blend_p;
    return feed::blended_deviation_bound(pass.moves, s.blend_p * scale, q * scale);
}

}  // namespace

namespace {

constexpr double faster = 1.0 - 1e-4;  // beyond the model's rounding of equal geometry
// Arcs in fewer moves are taken over G1 the model puts up to 0.3 % faster:
// the model runs arcs slower against G1 than LinuxCNC does (measured on
// whole programs: by 0.07 % on pcb2gcode-d1mini, 0.1 % on the trochoidal
// program, 0.7 % on 04 at F24000).
constexpr double arcs_margin = 1.0 + 3e-3;

// The paper's rules tried beside the optimal method on a planar pass: a few
// rounds always, and as many as --method paper runs on passes where that is
// cheap (in full on every pass they took the optimal method on
// pcb2gcode-d1mini from 1.3 s to 7.2 s). Neither
// dominates: on real programs each was faster on some passes.
constexpr int paper_short_rounds = 20;
constexpr std::size_t paper_full_max_points = 600;
constexpr const char* paper_note = "the paper's rules: faster on LinuxCNC than the optimal method";

// The pass as programmed, run within the band: in its own mode when that
// stays inside R (the time it is judged against), else in the G64 P Q that
// runs it fastest of those proven inside R (feed::blended_deviation_bound:
// moves merged within q, corners blended within what R leaves). Kept, it is
// written in whichever runs faster inside R.
struct KeptRun {
    bool own_mode_in_band = false;
    double time_programmed = 0.0;
    std::optional<feed::BlendTolerance> blend;
    double time = 0.0;
};

// Shares of R tried for merging, each with the largest P the bound leaves;
// the first that fits is the plain choice, the others replace it only when
// faster.
constexpr double merge_shares[] = {0.5, 0.0, 0.25, 0.75, 1.0};
constexpr double min_blend_share = 0.1;  // a P below R/10 blends too little to pay

// The P that a merge deviation leaves inside R, on a 1e-6 mm step and 1e-6
// mm under it so that the written number stays inside; none below R/10.
std::optional<feed::BlendTolerance> blend_left(double R, double share, double merged) {
    const double p = std::floor((R - merged) * 1e6 + 1e-6) / 1e6 - 1e-6;
    if (p < min_blend_share * R) return std::nullopt;
    return feed::BlendTolerance{p, share * R};
}

std::pair<feed::BlendTolerance, double> fastest_wrap(const io::Pass& pass, const ProgramOptions& options) {
    const double R = options.smooth.tolerance;
    const auto time_in = [&](const feed::BlendTolerance& b) {
        std::vector<feed::Move> wrapped = pass.moves;
        for (feed::Move& m : wrapped) m.mode = feed::PathMode::blend, m.p = b.p, m.q = b.q;
        return feed::linuxcnc_time(wrapped, *options.controller).motion;
    };
    std::optional<feed::BlendTolerance> best;
    double best_time = 0.0;
    for (const double share : merge_shares) {
        // Q whole at least: a neighbouring pass in the same G64 P Q may chain
        // with this one (no G64 line between them ends the run).
        const double merged = std::max(share * R, feed::blended_deviation_bound(pass.moves, 0.0, share * R));
        const auto b = blend_left(R, share, merged);
        if (!b) continue;
        const double t = time_in(*b);
        if (!best || t < best_time * faster) best = *b, best_time = t;
    }
    if (!best) best = feed::BlendTolerance{R, 0.0}, best_time = time_in(*best);  // R under 1e-5 mm
    return {*best, best_time};
}

KeptRun kept_run(const io::Pass& pass, const ProgramOptions& options) {
    const double R = options.smooth.tolerance;
    KeptRun k;
    k.own_mode_in_band = own_blending(pass) <= R;
    if (!options.path_control) {
        k.time = k.time_programmed = feed::linuxcnc_time(pass.moves, *options.controller).motion;
        return k;
    }
    const auto [blend, t_wrapped] = fastest_wrap(pass, options);
    k.time_programmed =
        k.own_mode_in_band ? feed::linuxcnc_time(pass.moves, *options.controller).motion : t_wrapped;
    const bool wrap = !k.own_mode_in_band || t_wrapped < k.time_programmed * faster;
    if (wrap) k.blend = blend;
    k.time = wrap ? t_wrapped : k.time_programmed;
    return k;
}

}  // namespace

HeldBlends::HeldBlends(double tolerance, std::size_t max_moves) : tolerance_(tolerance), max_moves_(max_moves) {
    for (const double share : merge_shares) merged_.emplace_back(share * tolerance);
}

void HeldBlends::add(std::span<const feed::Move> moves) {
    moves_ += moves.size();
    if (moves_ > max_moves_) return;
    for (feed::MergeDeviation& m : merged_)
        for (const feed::Move& mv : moves) m.add(mv);
}

std::vector<feed::BlendTolerance> HeldBlends::candidates() const {
    std::vector<feed::BlendTolerance> out;
    if (moves_ > max_moves_) return out;
    for (std::size_t i = 0; i < merged_.size(); ++i)
        if (const auto b = blend_left(tolerance_, merge_shares[i], merged_[i].largest())) out.push_back(*b);
    return out;
}

namespace {

// Where the pass as programmed takes less than this over its length at its
// feeds, the feed sets its time: its joints then cost little, and the pass
// judged alone (from rest to rest) is judged as it runs between others.
constexpr double feed_bound_share = 0.97;

bool feed_sets_time(const io::Pass& pass, const feed::Machine& machine, double time_programmed) {
    double at_feed = 0.0;
    for (const feed::Move& m : pass.moves) {
        if (m.kind != feed::MoveKind::line || !(m.feed > 0.0)) return false;
        at_feed += (m.end - m.start).norm() / std::min(m.feed, machine.max_velocity);
    }
    return time_programmed > 0.0 && at_feed >= feed_bound_share * time_programmed;
}

// How a rewritten pass is written (and timed).
io::WriteOptions write_options(const ProgramOptions& options) {
    return {.gcode_style = options.style, .chord = chord_of(options), .blend = options.blend,
            .servo_period = options.servo_period};
}

// Shares of the band the taut polyline's merge may take (the pull takes the
// rest); the model picks the faster.
constexpr double taut_merge_shares[] = {0.1, 0.3};
// A polyline up to this much slower than what a pass is written as stands
// by for pull_joint (a pulled corner between passes is worth more).
constexpr double standby_margin = 1.02;
constexpr const char* taut_note = "the shortest polyline found within the band: faster on LinuxCNC than the smoothed spline";
// Chords tried, as multiples of the output's, for a pass every drawing of
// which is over its moves programmed; the chord and the blend take at most
// this share of R.
constexpr double coarse_chord_factors[] = {2.0, 4.0};
constexpr double coarse_chord_share = 0.5;
constexpr const char* coarse_note = "drawn within a coarser chord: no more moves than programmed";
// Chords tried, as shares of the output's, for arcs where the path, not the
// feed, sets a pass's time: arcs within a finer chord follow the spline's
// curvature closer and leave more of R to the smoother.
constexpr double fine_arc_chord_factors[] = {0.1, 0.01};
constexpr double fine_arcs_gain = 0.999;  // taken only 0.1 % faster than the best before
constexpr const char* fine_arcs_note = "arcs within a finer chord: closer to the spline's curvature";

// Drawn vertices on one line within this of each other are one move; the
// bound counts it.
constexpr double straight_within = 1e-5;  // mm

// The pass written as its polyline (PassOutcome::polyline): the path through
// the turning vertices on their programmed parameters, its bound from the
// vertices' moves (smooth/taut_polyline.hpp).
void take_polyline(PassOutcome& o, const io::Pass& pass) {
    const PassOutcome::Polyline& l = *o.polyline;
    double bound = 0.0, sampled = 0.0;
    for (std::size_t j = 0; j < l.points.size(); ++j) {
        sampled = std::max(sampled, (l.points[j] - l.homes[j]).norm());
        if (j + 1 < l.points.size()) {
            const double e = std::max((l.points[j] - l.homes[j]).norm(), (l.points[j + 1] - l.homes[j + 1]).norm());
            bound = std::max(bound, l.merged[j] + e);
        }
    }
    const std::vector<std::size_t> turning = detail::turning_vertices(l.points, straight_within);
    if (turning.size() < l.points.size()) bound += straight_within;
    std::vector<Vec3> pts;
    std::vector<double> t{l.params[turning.front()]};
    for (const std::size_t j : turning) pts.push_back(l.points[j]), t.push_back(l.params[j]);
    t.push_back(t.back());
    // The interpolating cubic passes through the programmed vertices at their
    // parameters, so the vertex moves are samples of the distance; a polyline
    // has no curvature between its vertices.
    o.result = SmoothResult{BSpline(1, std::move(t), std::move(pts), pass.path.dimension()), 0, sampled, bound,
                            o.result.curvature_avg_before, 0.0, false, taut_note};
    o.deviation_programmed = bound + pass.programmed_error;
}

// A G1 pass whose feed sets its time as the shortest polyline found within the band
// (smooth/taut_polyline.hpp), on the programmed vertices' parameters; what
// is left of R after the writer's merge of short moves (half the chord: a
// polyline's own pieces are exact), the blend and the programmed error.
// nullopt: not a G1 pass, or no band left.
std::optional<PassOutcome> taut_outcome(const io::Pass& pass, const ProgramOptions& options, const PassOutcome& smoothed,
                                        double merge_share) {
    if (!pass.programmed || pass.programmed->degree() != 1) return std::nullopt;
    const BSpline& prog = *pass.programmed;
    const std::vector<Vec3>& points = prog.control_points();
    const std::vector<double>& knots = prog.knots();
    if (points.size() < 2 || knots.size() != points.size() + 2) return std::nullopt;
    // Written numbers round to 1e-10 mm (io/gcode_writer.cpp): 1e-8 covers them.
    const double allowance = 0.5 * chord_of(options) + options.blend + pass.programmed_error;
    const double band = options.smooth.tolerance - allowance - 1e-8 - straight_within;
    if (!(band > 0.0)) return std::nullopt;
    detail::TautPolyline taut = detail::taut_polyline(points, band, merge_share * band);
    if (taut.deviation > band) return std::nullopt;
    PassOutcome o = smoothed;
    PassOutcome::Polyline data{band, std::move(taut.points), {}, {}, std::move(taut.merged)};
    for (const std::size_t k : taut.kept) data.homes.push_back(points[k]), data.params.push_back(knots[k + 1]);
    o.polyline = std::move(data);
    take_polyline(o, pass);
    o.allowance = allowance;
    o.tolerance_used = band;
    o.note.clear();
    return o;
}

// The pass smoothed and judged by the controller: kept where it does not run faster.
PassOutcome judged_pass(const io::Pass& pass, const ProgramOptions& options) {
    PassOutcome o = smooth_in_band(pass, options);
    o.copy_source = o.unchanged;
    if (!options.controller) return o;
    const feed::Machine& machine = *options.controller;
    const KeptRun k = kept_run(pass, options);
    o.own_mode_in_band = k.own_mode_in_band;
    o.time_programmed = k.time_programmed;
    o.source_blend = o.kept_blend = k.blend;
    o.time_written = k.time;
    if (o.unchanged) return o;
    const io::WriteOptions w = write_options(options);
    // The time of a path as written, as G1 and (the automatic style) as arcs,
    // helices where it lies in no plane, when they take fewer moves
    // (infinity otherwise). Throws Error when the style cannot draw it.
    constexpr double never = std::numeric_limits<double>::infinity();
    struct Drawn {
        double g1 = never, arcs = never;
        std::size_t g1_moves = 0, arcs_moves = 0;
    };
    const auto drawn = [&](const BSpline& path, const io::WriteOptions& w) {
        const std::vector<feed::Move> g1 = io::written_moves(path, pass, w);
        Drawn d{feed::linuxcnc_time(g1, machine).motion, never, g1.size()};
        if (options.style != io::GcodeStyle::automatic || path.degree() == 1) return d;
        io::WriteOptions arcs = w;
        arcs.gcode_style = io::GcodeStyle::arcs;
        try {
            const std::vector<feed::Move> a = io::written_moves(path, pass, arcs);
            if (a.size() < g1.size()) d.arcs = feed::linuxcnc_time(a, machine).motion, d.arcs_moves = a.size();
        } catch (const Error&) {
            // not drawn as arcs within the chord: G1 it is
        }
        return d;
    };
    // The fastest candidate in each form; nullopt: the optimal method's own result.
    struct Best {
        std::optional<PassOutcome> alt;
        double time;
        std::size_t moves = 0;
        const char* why = paper_note;  // with alt: why it was taken
    };
    // The default style writes no G1 pass in more moves than it has as
    // programmed: a controller with a short look-ahead runs fewer moves
    // better, and a dense program stays no denser. (An arc may become lines:
    // LinuxCNC runs a line at twice an arc's tangential acceleration.)
    const bool budgeted = options.style == io::GcodeStyle::automatic &&
                          std::all_of(pass.moves.begin(), pass.moves.end(),
                                      [](const feed::Move& m) { return m.kind == feed::MoveKind::line; });
    const auto budget_time = [&](double time, std::size_t moves) {
        return budgeted && moves > pass.moves.size() ? never : time;
    };
    const Drawn own = drawn(o.result.path, w);
    Best by_g1{std::nullopt, budget_time(own.g1, own.g1_moves), own.g1_moves},
        by_arcs{std::nullopt, budget_time(own.arcs, own.arcs_moves), own.arcs_moves};
    // The time is the objective: where the paper's rules smooth a planar pass
    // into moves the controller runs faster, their result is taken instead.
    if (options.method == Method::optimal && pass.path.is_planar()) {
        const int limit = options.smooth.max_iterations;
        const bool full = limit > paper_short_rounds && pass.path.size() <= paper_full_max_points;
        for (const int rounds : {std::min(limit, paper_short_rounds), full ? limit : 0}) {
            if (rounds == 0) continue;
            ProgramOptions paper = options;
            paper.method = Method::paper;
            paper.smooth.max_iterations = rounds;
            PassOutcome alt = smooth_in_band(pass, paper);
            std::optional<Drawn> d;
            try {
                if (!alt.unchanged) d = drawn(alt.result.path, w);
            } catch (const Error&) {
                // not drawn in the output's style within the chord: not a candidate
            }
            if (!d) continue;
            if (budget_time(d->g1, d->g1_moves) < by_g1.time) by_g1 = {alt, d->g1, d->g1_moves};
            if (budget_time(d->arcs, d->arcs_moves) < by_arcs.time) by_arcs = {std::move(alt), d->arcs, d->arcs_moves};
        }
    }
    // The pass smoothed again within R less another chord, drawn within it;
    // nullopt where the smoother leaves it as it was.
    const auto within_chord = [&](double chord) -> std::optional<PassOutcome> {
        ProgramOptions other = options;
        other.chord = chord;
        PassOutcome alt = smooth_in_band(pass, other);
        if (alt.unchanged) return std::nullopt;
        alt.draw_chord = chord;
        return alt;
    };
    // Every drawing over the moves programmed: the smoothing again within a
    // coarser chord (less of R for the smoother, fewer moves drawn).
    const bool all_over = budgeted && by_g1.time == never && by_arcs.time == never;
    if (all_over) {
        for (const double factor : coarse_chord_factors) {
            const double chord = chord_of(options) * factor;
            if (chord + options.blend > coarse_chord_share * options.smooth.tolerance) break;
            std::optional<PassOutcome> alt = within_chord(chord);
            if (!alt) continue;
            io::WriteOptions wc = w;
            wc.chord = chord;
            Drawn d{};
            try {
                d = drawn(alt->result.path, wc);
            } catch (const Error&) {
                continue;
            }
            if (budget_time(d.g1, d.g1_moves) < by_g1.time) by_g1 = {alt, d.g1, d.g1_moves, coarse_note};
            if (budget_time(d.arcs, d.arcs_moves) < by_arcs.time)
                by_arcs = {std::move(alt), d.arcs, d.arcs_moves, coarse_note};
        }
    }
    // Where the path sets the time, arcs within a finer chord (04 at F24000,
    // R 0.05, on LinuxCNC: the pass 0.666 s within 0.00005 mm against 0.702 s
    // within 0.005, in 126 lines against 36). A candidate of the time
    // objective's: the paper's method keeps the paper's chord. Only arcs: a
    // finer G1 is more moves for no curvature.
    const bool arcs_style = options.style == io::GcodeStyle::arcs;
    if (options.method == Method::optimal && (arcs_style || options.style == io::GcodeStyle::automatic) &&
        pass.path.is_planar() && !feed_sets_time(pass, machine, k.time_programmed)) {
        // No move under a tenth of the shortest G1 move the writer keeps: alone
        // in a pass it costs nothing, between two passes it stops the machine
        // (lcnc-lhchips4-iso-ballnose: 0.0017 mm arcs, the program 0.06 % slower).
        const double shortest_allowed = 0.1 * io::min_g1_move(pass, w);
        for (const double factor : fine_arc_chord_factors) {
            const double chord = chord_of(options) * factor;
            if (chord < io::min_chord) break;
            std::optional<PassOutcome> alt = within_chord(chord);
            if (!alt) continue;
            io::WriteOptions as_arcs = w;
            as_arcs.chord = chord;
            as_arcs.gcode_style = io::GcodeStyle::arcs;
            std::vector<feed::Move> moves;
            try {
                moves = io::written_moves(alt->result.path, pass, as_arcs);
            } catch (const Error&) {
                continue;
            }
            // A move's chord: an arc of a drawing is under a turn.
            if (std::any_of(moves.begin(), moves.end(),
                            [&](const feed::Move& m) { return (m.end - m.start).norm() < shortest_allowed; }))
                continue;
            const double time = feed::linuxcnc_time(moves, machine).motion;
            // In the arcs style the output's own drawing is the arcs one.
            Best& best = arcs_style ? by_g1 : by_arcs;
            // Only a gain over the model's error on arcs is worth the lines (the
            // engraving at R 0.01: 0.4 ms faster in the model, 3 ms slower on LinuxCNC).
            if (budget_time(time, moves.size()) < best.time * fine_arcs_gain)
                best = {std::move(alt), time, moves.size(), fine_arcs_note};
        }
    }
    // Where the feed sets the time, the shortest path in the band is the
    // fastest: a G1 candidate of its own, in fewer moves than any drawing.
    // Kept, the fastest of them stands by for pull_joint. Elsewhere it is
    // one more drawing within the moves programmed where every other is over.
    Best taut{std::nullopt, never};
    const bool polyline_style = options.style == io::GcodeStyle::automatic || options.style == io::GcodeStyle::g1;
    const bool feed_bound = feed_sets_time(pass, machine, k.time_programmed);
    if (polyline_style && (feed_bound || all_over)) {
        for (const double share : taut_merge_shares) {
            std::optional<PassOutcome> alt = taut_outcome(pass, options, o, share);
            if (!alt) continue;
            const Drawn d = drawn(alt->result.path, w);
            // The program's own polyline is no rewrite of its own, only a stand-by.
            const bool as_programmed = alt->polyline->points == alt->polyline->homes &&
                                       alt->polyline->points.size() == pass.programmed->size();
            if (d.g1 < taut.time) taut = {alt, d.g1, d.g1_moves, taut_note};
            if (budget_time(d.g1, d.g1_moves) < by_g1.time && !as_programmed)
                by_g1 = {std::move(alt), d.g1, d.g1_moves, taut_note};
        }
    }
    // Arcs where they are within arcs_margin of the fastest G1, keep at
    // least half of what it saves on the pass as programmed and take fewer
    // moves than it (or are faster): controllers
    // with a short look-ahead run fewer, longer moves better, and a program
    // whose G1 barely wins stays faster as a whole.
    // Against the shortest polyline the model has no such bias (measured on
    // the trochoidal program): there arcs must be faster.
    const double margin = by_g1.why == taut_note ? 1.0 : arcs_margin;
    const double arcs_limit = std::min(by_g1.time * margin, by_g1.time + 0.5 * (o.time_written - by_g1.time));
    const bool arcs = by_arcs.time <= arcs_limit && (by_arcs.time < by_g1.time || by_arcs.moves < by_g1.moves);
    Best& best = arcs ? by_arcs : by_g1;
    if (best.alt) {
        PassOutcome& alt = *best.alt;
        o.result = std::move(alt.result);
        o.interpolation_deviation = alt.interpolation_deviation;
        o.deviation_programmed = alt.deviation_programmed;
        o.allowance = alt.allowance;
        o.tolerance_used = alt.tolerance_used;
        o.polyline = std::move(alt.polyline);
        o.draw_chord = alt.draw_chord;
        o.note = alt.note.empty() ? best.why : alt.note + "; " + best.why;
    }
    const double smoothed = best.time;
    o.draw_arcs = arcs;
    // The polyline not taken stands by: where a joint to the next pass is
    // pulled, the pass may run faster as it (pull_joint checks).
    const bool taut_taken = !arcs && taut.alt && best.alt && best.why == taut_note;
    const auto stand_by = [&](bool written_as_taut) {
        if (written_as_taut || !taut.alt || taut.time > o.time_written * standby_margin) return;
        o.polyline = std::move(taut.alt->polyline);
        o.polyline->standby = true;
    };
    // Faster by more than the model's rounding of equal geometry (a rewrite
    // that saves under 0.01 % is not worth its lines).
    if (smoothed < o.time_written * faster) {
        o.source_blend.reset();
        o.time_written = smoothed;
        if (!taut_taken) o.polyline.reset();
        stand_by(taut_taken);
        return o;
    }
    o.note = fmt::format("kept: not faster on LinuxCNC ({:.6f} s smoothed, {:.6f} s as programmed{})", smoothed,
                         o.time_written,
                         o.source_blend ? fmt::format(" within G64 P{:.6g} Q{:.6g}", o.source_blend->p, o.source_blend->q) : "");
    o.result = kept(pass.programmed ? *pass.programmed : pass.path, o.note);
    o.polyline.reset();
    stand_by(false);
    o.draw_arcs = false;
    o.draw_chord.reset();
    o.unchanged = true;
    o.copy_source = true;
    o.deviation_programmed = 0.0;
    o.tolerance_used = 0.0;
    return o;
}

// A path's figures with the controller model's time in place of the S-curve planner's.
analysis::PathMetrics with_time(analysis::PathMetrics m, double time) {
    m.time = time;
    m.feedrate_avg = time > 0.0 ? m.length / time : 0.0;
    return m;
}

}  // namespace

PassOutcome smooth_pass(const io::Pass& pass, const ProgramOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    PassOutcome o = judged_pass(pass, options);
    if (options.metrics) {
        o.before = analysis::measure(pass.path, *options.metrics);
        o.after = o.unchanged ? o.before : analysis::measure(o.result.path, *options.metrics);
        if (options.controller) {
            o.before = with_time(o.before, o.time_programmed);
            o.after = with_time(o.after, o.time_written);
        }
    }
    o.first_line = pass.source_line;
    o.last_line = pass.source_line_end;
    o.cpu_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return o;
}

namespace {

// The moves a pass's outcome is written as, as the controller receives them:
// its own (in their G64 P Q wrap, when it has one) where it is kept.
std::vector<feed::Move> written_run(const io::Pass& pass, const PassOutcome& o, const ProgramOptions& options) {
    if (o.unchanged) {
        std::vector<feed::Move> moves = pass.moves;
        if (o.source_blend)
            for (feed::Move& m : moves) m.mode = feed::PathMode::blend, m.p = o.source_blend->p, m.q = o.source_blend->q;
        return moves;
    }
    io::WriteOptions w = write_options(options);
    if (o.draw_arcs) w.gcode_style = io::GcodeStyle::arcs;
    if (o.draw_chord) w.chord = *o.draw_chord;
    return io::written_moves(o.result.path, pass, w);
}

// The polyline a pass's joints may be pulled on: what it is written as, or
// the one standing by; none otherwise.
const PassOutcome::Polyline* pullable(const io::Pass& pass, const PassOutcome& o) {
    if (!o.polyline || pass.cut_short || pass.corner) return nullptr;
    return &*o.polyline;
}

}  // namespace

bool pull_joint(const io::Pass& pass_a, PassOutcome& a, const io::Pass& pass_b, PassOutcome& b,
                const ProgramOptions& options) {
    const PassOutcome::Polyline* la = pullable(pass_a, a);
    const PassOutcome::Polyline* lb = pullable(pass_b, b);
    if (!la || !lb || la->points.back() != lb->points.front() || la->homes.back() != lb->homes.front()) return false;
    // Both polylines as one chain through the joint, pulled again with its
    // outer ends fixed: each vertex within what its two segments leave of
    // their bands (the joint's are one of each pass).
    std::vector<Vec3> chain(la->points.begin(), la->points.end() - 1), homes(la->homes.begin(), la->homes.end() - 1);
    chain.insert(chain.end(), lb->points.begin(), lb->points.end());
    homes.insert(homes.end(), lb->homes.begin(), lb->homes.end());
    std::vector<double> merged = la->merged;
    merged.insert(merged.end(), lb->merged.begin(), lb->merged.end());
    const std::size_t joint = la->points.size() - 1, n = chain.size();
    std::vector<double> band(n - 1);  // per segment
    for (std::size_t s = 0; s + 1 < n; ++s) band[s] = s < joint ? la->band : lb->band;
    std::array<bool, 3> fixed{};
    for (int k = 0; k < 3; ++k)
        fixed[k] = std::all_of(homes.begin(), homes.end(), [&](const Vec3& p) { return p[k] == homes.front()[k]; });
    std::vector<double> reach(n, 0.0);
    for (std::size_t j = 1; j + 1 < n; ++j)
        reach[j] = detail::vertex_reach(band[j - 1], merged[j - 1], band[j], merged[j]);
    if (!detail::pull_vertices(chain, homes, reach, fixed, std::min(la->band, lb->band))) return false;
    // Each pass as its part of the chain; taken only where the two run
    // faster than they did.
    const io::WriteOptions w = write_options(options);
    // With the moves it is written as.
    const auto rebuilt = [&](const io::Pass& pass, const PassOutcome& o, std::size_t first) {
        PassOutcome r = o;
        PassOutcome::Polyline& l = *r.polyline;
        std::copy_n(chain.begin() + static_cast<std::ptrdiff_t>(first), l.points.size(), l.points.begin());
        take_polyline(r, pass);
        if (l.standby) {  // written now as the polyline, not as programmed or smoothed
            l.standby = false;
            r.unchanged = r.copy_source = r.draw_arcs = false;
            r.draw_chord.reset();
            r.source_blend.reset();
            r.note.clear();
            r.allowance = 0.5 * chord_of(options) + options.blend + pass.programmed_error;
            r.tolerance_used = l.band;
        }
        std::vector<feed::Move> moves = io::written_moves(r.result.path, pass, w);
        if (options.controller) r.time_written = feed::linuxcnc_time(moves, *options.controller).motion;
        if (options.metrics) {
            r.after = analysis::measure(r.result.path, *options.metrics);
            if (options.controller) r.after = with_time(r.after, r.time_written);
        }
        return std::pair{std::move(r), std::move(moves)};
    };
    auto [new_a, moves_a] = rebuilt(pass_a, a, 0);
    auto [new_b, moves_b] = rebuilt(pass_b, b, joint);
    // Each pass alone starts and ends at rest: the two are timed as one run,
    // through the joint, as written before and after.
    if (options.controller) {
        std::vector<feed::Move> before = written_run(pass_a, a, options), after = std::move(moves_a);
        for (feed::Move& m : written_run(pass_b, b, options)) before.push_back(std::move(m));
        for (feed::Move& m : moves_b) after.push_back(std::move(m));
        const feed::Machine& machine = *options.controller;
        if (!(feed::linuxcnc_time(after, machine).motion < feed::linuxcnc_time(before, machine).motion * faster)) return false;
    }
    a = std::move(new_a);
    b = std::move(new_b);
    return true;
}

void check_not_swallowed(const std::string& input, double tolerance, std::span<const PassOutcome> passes) {
    if (passes.empty()) return;
    const PassOutcome* largest = nullptr;
    for (const PassOutcome& o : passes) {
        if (!o.swallowed) return;
        if (!largest || o.before.length > largest->before.length) largest = &o;
    }
    throw InvalidArgument(input, fmt::format("tolerance R = {} mm swallows every pass (the longest, lines {}-{}, is "
                                             "{:.6g} mm long), expected R well under a quarter of a pass's extent (-R "
                                             "is in mm)",
                                             tolerance, largest->first_line, largest->last_line, largest->before.length));
}

std::vector<PassOutcome> smooth_program(io::Program& program, const ProgramOptions& options) {
    const std::size_t n = program.passes.size();
    std::vector<std::optional<PassOutcome>> slots(n);
    std::mutex progress_mutex;
    std::size_t done = 0;
    parallel_for(n, options.jobs, [&](std::size_t i) {
        try {
            slots[i] = smooth_pass(program.passes[i], options);
        } catch (const Unsupported& e) {
            throw PassUnsupported(i, e.what());
        }
        if (options.progress) {
            const std::lock_guard lock(progress_mutex);
            options.progress(++done, n);
        }
    });
    std::vector<PassOutcome> outcomes;
    outcomes.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        program.passes[i].path = slots[i]->result.path;
        program.passes[i].write_source = slots[i]->copy_source;
        program.passes[i].draw_arcs = slots[i]->draw_arcs;
        program.passes[i].draw_chord = slots[i]->draw_chord;
        program.passes[i].source_blend = slots[i]->source_blend;
        outcomes.push_back(std::move(*slots[i]));
    }
    return outcomes;
}

}  // namespace tpsmooth::smooth
