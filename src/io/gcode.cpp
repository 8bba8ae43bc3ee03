// G-code reader: LinuxCNC / RS274NGC program -> passes (B-splines, mm) and
// verbatim lines. The writer is in gcode_writer.cpp.
//
// Decisions (see also the README section on G-code):
// - A pass is a maximal run of feed moves (G1 with XY motion, G2/G3, G5,
//   G5.1, G5.2..G5.3). It ends at a rapid (G0), a pure-Z G1 (plunge or
//   retract, |dXY| < tol::same_point), G28/G30/G53 moves, any line with a
//   non-motion word (M, S, T, F with a new value, G17, G43, ...: a pass never
//   spans a tool, spindle, coolant or feed change), an active comment
//   ((MSG, ...)), a block-delete line, and at a corner sharper than
//   ReadOptions::break_angle_deg between the end tangent of one move and the
//   start tangent of the next (the corner point ends one pass and starts the
//   next; a G5.2 block is cut the same way between its Bezier spans), and at
//   the writer's pass break line `(tpsmooth: pass break)`, which is dropped
//   (the writer makes it again where passes meet).
// - Blank lines, plain comment lines, lines of only an N number and
//   zero-length moves inside a pass are absorbed by it; after the pass's
//   last move they stay verbatim lines.
// - A move line that also carries other words (`N120 G1 X1 Y2 M8`) is split:
//   the other words (RS274NGC runs them before the motion) become a verbatim
//   line before the pass, the motion words (G1 X Y Z and the arc/spline
//   words) go into the pass; a rest with only an N number is dropped (the
//   N number stays with the pass's moves).
// - Comments, blank lines and N numbers inside a pass are kept by a rewrite
//   (Pass::inner_lines), each where the programmed move it followed ends.
// - Paths are in mm (G20 values scaled by 25.4), absolute (G91 accumulated),
//   dimension 3 (Z is part of the programmed path; BSpline::is_planar()
//   tells the XY passes). Before any move the position is X0 Y0 Z0, as in
//   LinuxCNC's interpreter; after G28/G30/G53 the moved axes are unknown
//   until programmed again, and a pass may not start from an unknown axis.
// - Block-delete lines ('/') are assumed to run (rs274's default) and are
//   always verbatim.
// - Lines after M2/M30 are verbatim and not interpreted (the controller
//   stops there).

#include "tpsmooth/io/gcode.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <istream>
#include <memory>
#include <numbers>
#include <optional>
#include <span>

#include <fmt/core.h>

#include "tpsmooth/bspline/arc.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/error.hpp"
#include "io/gcode/control_flow.hpp"
#include "io/gcode/parameters.hpp"
#include "tpsmooth/io/detail/g1_drawing.hpp"
#include "io/gcode/codes.hpp"
#include "io/gcode/lexer.hpp"
#include "tpsmooth/io/detail/text_position.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io {
namespace {

using detail::LexedLine;
using detail::Word;
using detail::code_name;
using detail::code_times_ten;
using detail::expected_g_words;
using detail::g_modal_group;
using detail::g_name;
using detail::m_modal_group;
using detail::ModalGroup;
using detail::unsupported_g_reason;

constexpr double mm_per_inch = 25.4;

// Motion modes, G number times ten.
constexpr int mode_none = -1;
constexpr int mode_rapid = 0;
constexpr int mode_line = 10;
constexpr int mode_cw = 20;
constexpr int mode_ccw = 30;
constexpr int mode_cubic = 50;
constexpr int mode_quadratic = 51;
constexpr int mode_nurbs = 52;
constexpr int mode_nurbs_end = 53;
constexpr int mode_cancel = 800;

// Canned cycles (G73 G74 G76 G81-G89), probing (G38.2-G38.5) and
// spindle-synchronized motion (G33, G33.1): copied, their end tracked.
bool is_cycle(int c) { return c == 730 || c == 740 || (c >= 810 && c <= 890 && c % 10 == 0); }
bool is_probe(int c) { return c >= 382 && c <= 385; }
bool is_copied_motion(int c) { return is_cycle(c) || is_probe(c) || c == 330 || c == 331 || c == 760; }

struct Piece {
    bool is_line = true;
    Vec3 start;
    Vec3 end;
    std::optional<BSpline> spline;  // arcs and G5/G5.1/G5.2 pieces
    bool arc = false;               // G2/G3: `spline` is within tol::arc_to_cubic of the arc
    std::optional<Arc> arc_geometry;  // G2/G3: the arc itself, in its plane's frame (first, second, normal axis)
    Vec3 arc_center = Vec3::Zero();   // G2/G3: its centre at the start's height, and its axis (sense of turning)
    Vec3 arc_axis = Vec3::UnitZ();
};

// Turning angle in degrees from direction a to direction b; 180 when either
// is zero (no direction: treated as a reversal, the safe side of a break).
double turning_angle_deg(const Vec3& a, const Vec3& b) {
    if (!(a.norm() > 0 && b.norm() > 0)) return 180.0;
    const double c = std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0);
    return std::acos(c) * 180.0 / std::numbers::pi;
}

// A G5.2 block cut at its interior corners sharper than break_angle_deg:
// between two Bezier spans, with the directions the writer's G5 moves (one
// per span) give when read back, so that a written pass reads back as one.
// Spans that stay within tol::same_point of their start are skipped, as the
// reader absorbs such a G5 inside a pass.
std::vector<BSpline> cut_at_corners(const BSpline& s, double break_angle_deg) {
    const std::vector<Bezier> spans = s.to_bezier();
    const auto degenerate = [](const Bezier& b) {
        return std::all_of(b.points.begin(), b.points.end(),
                           [&](const Vec3& p) { return (p - b.points.front()).norm() < tol::same_point; });
    };
    std::vector<double> cuts;
    const Bezier* before = nullptr;  // the last span that moves
    for (const Bezier& span : spans) {
        if (degenerate(span)) continue;
        if (before != nullptr && turning_angle_deg(polygon_direction(before->points, false),
                                                   polygon_direction(span.points, true)) > break_angle_deg)
            cuts.push_back(before->t1);
        before = &span;
    }
    // One refinement for all cuts: a block of 12 000 cusps took 1.5 s
    // splitting at each in turn (the rest copied at every cut).
    return s.split_at_each(cuts);
}

// Sum of the angles between consecutive nonzero edges of a control polygon:
// a bound of the curve's own turning.
double polygon_turning_deg(const std::vector<Vec3>& p) {
    double sum = 0.0;
    Vec3 before = Vec3::Zero();
    for (std::size_t k = 1; k < p.size(); ++k) {
        const Vec3 e = p[k] - p[k - 1];
        if (!(e.norm() > 0)) continue;
        if (before.norm() > 0) sum += turning_angle_deg(before, e);
        before = e;
    }
    return sum;
}

double polygon_extent(const std::vector<Vec3>& p) {
    double extent = 0.0;
    for (const Vec3& q : p) extent = std::max(extent, (q - p.front()).norm());
    return extent;
}

// A piece as the G1 writer draws it (detail/g1_drawing): the directions it
// starts and ends with, none for moves under min_polyline_piece (the
// drawing cannot orient them), and the parameters inside it where the
// drawing turns by more than break_angle_deg across such moves: a cusp or a
// hairpin, which any drawing shows as a corner. Cutting the pass there is
// what keeps its G1 rewrite one pass when read back (fuzzing found a G5
// reversing within 4e-7 mm of its start, read as one pass with the G1 move
// before it and written back as seven).
struct DrawnTurns {
    std::optional<Vec3> start, end;
    std::vector<double> cuts;
};

DrawnTurns drawn_turns(const Piece& piece, double break_angle_deg) {
    DrawnTurns out;
    if (piece.is_line) {
        const Vec3 d = piece.end - piece.start;
        if (d.norm() >= detail::min_polyline_piece) out.start = out.end = d;
        return out;
    }
    const BSpline& s = *piece.spline;
    const std::vector<Vec3>& cp = s.control_points();
    // No concentrated turn without the polygon turning by 90 degrees at least
    // (a cusp reverses the tangent): the common case, answered without
    // splitting anything.
    const auto smooth = [](const std::vector<Vec3>& points) {
        return polygon_extent(points) >= detail::min_polyline_piece && polygon_turning_deg(points) < 90.0;
    };
    if (piece.arc || smooth(cp)) {
        out.start = polygon_direction(cp, true);
        out.end = polygon_direction(cp, false);
        return out;
    }
    bool skipped = false;
    double skipped_from = 0.0;
    auto element = [&](const std::vector<Vec3>& points, double t0) {
        if (polygon_extent(points) < detail::min_polyline_piece) {
            if (!skipped) skipped_from = t0;
            skipped = true;
            return;
        }
        const Vec3 ds = polygon_direction(points, true);
        if (!out.start) {
            out.start = ds;
        } else if (skipped && turning_angle_deg(*out.end, ds) > break_angle_deg) {
            out.cuts.push_back(skipped_from);
        }
        out.end = polygon_direction(points, false);
        skipped = false;
    };
    for (const Bezier& span : s.to_bezier()) {
        if (smooth(span.points)) {
            element(span.points, span.t0);
            continue;
        }
        detail::g1_pieces(span, std::numeric_limits<double>::infinity(),
                          [&](const Bezier& leaf) { element(leaf.points, leaf.t0); });
    }
    return out;
}

feed::Move motion(feed::MoveKind kind, const Vec3& start, const Vec3& end) {
    feed::Move m;
    m.kind = kind;
    m.start = start;
    m.end = end;
    return m;
}

// Moves the first and last control point onto `start` and `end` exactly and
// the others by the blend of both corrections: a spiral G2/G3 (radii differ
// within LinuxCNC's tolerance) ends where it was programmed.
BSpline pinned_ends(const BSpline& s, const Vec3& start, const Vec3& end) {
    std::vector<Vec3> p = s.control_points();
    const Vec3 d0 = start - p.front();
    const Vec3 d1 = end - p.back();
    const double last = static_cast<double>(p.size() - 1);
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double w = static_cast<double>(k) / last;
        p[k] += (1.0 - w) * d0 + w * d1;
    }
    p.front() = start;
    p.back() = end;
    return s.with_control_points(std::move(p));
}

}  // namespace

class GcodeLineReader::Reader {
public:
    Reader(const std::string& file, const ReadOptions& options, std::function<void(GcodeItem&&)> emit);

    void line(std::string_view text);
    void finish();
    std::string units() const { return units_.value_or("mm"); }

private:
    struct Run {
        bool open = false;
        std::vector<Piece> pieces;
        std::optional<Vec3> last_direction;  // of the last piece with one (drawn_turns)
        GcodeState state;
        std::size_t first_line = 0;
        std::size_t last_line = 0;
        std::vector<feed::Move> moves;
        std::vector<std::string> source;  // its input lines, while `copyable`
        std::size_t source_through = 0;   // last line number in `source`
        bool copyable = true;             // every line of it is its own, whole
        std::optional<std::string> lead_in;
        // Lines inside it that are not moves, each after how many of its pieces.
        std::vector<std::pair<std::size_t, std::string>> inner;
        std::optional<std::string> keep_reason;
    };

    [[noreturn]] void fail(int column, const std::string& message) const {
        throw ParseError(file_, line_number_, column, message);
    }

    void process(std::string_view text);
    template <class Item>
    void out(Item&& item) {
        if (expanding_) {
            unit_items_.emplace_back(std::in_place_type<std::decay_t<Item>>, std::forward<Item>(item));
        } else {
            emit_(GcodeItem{std::forward<Item>(item)});
        }
    }
    void verbatim(std::string_view text) { out(VerbatimLine{std::string(text)}); }
    // A line as the program runs it: lexed with the parameters, its settings
    // applied; `expanded`: run by control flow, written with its values.
    void run_line(std::string_view text, bool expanded);
    // O-word blocks at the top level: gathered whole, then run.
    void gather(std::string_view text);
    // LinuxCNC: a block's O-word label names one block of the file only.
    void check_label(const detail::OWord& o);
    std::map<std::string, int> labels_;   // block label -> line of its opening O-word
    std::vector<std::string> open_do_;     // labels of do blocks not yet closed by their while
    void run_unit();
    std::optional<detail::Value> computed_parameter(int number) const;
    std::optional<detail::Value> computed_parameter(const std::string& name) const;
    std::string expanded_text(std::string_view text, const LexedLine& line);
    void apply_settings(const LexedLine& line);
    // The axes named stop being known (until programmed absolutely again).
    void forget_position(bool x, bool y, bool z) {
        const bool axes[3] = {x, y, z};
        for (std::size_t a = 0; a < 3; ++a)
            if (axes[a]) unknown_since_[a] = line_number_;
        g5_mirror_.reset();
    }
    void settle_g10(const std::array<const Word*, 26>& w);
    void copied(const std::string& why) const {
        if (options_.on_copied) options_.on_copied(static_cast<std::size_t>(line_number_), why);
    }
    void copied_motion(int mode, bool explicit_code, const std::array<const Word*, 26>& w);
    // A line a pass around it absorbs; `inner`: kept among a rewritten
    // pass's moves (a comment, a blank line; not a zero-length move).
    void hold(std::string_view text, bool inner = false) {
        if (run_.open) {
            pending_.emplace_back(text);
            pending_inner_.push_back(inner);
        } else {
            verbatim(text);
        }
    }
    // `cut`: the run ends inside the line being read (a corner within it).
    void close_run(bool cut = false);
    void add_piece(Piece piece, bool feed_word, std::size_t first_line);
    // Tells options_.on_move (the path-control mode and line filled in) and
    // keeps the move for the pass that the line's motion joins.
    void move(feed::Move m);
    void stop_events(const std::array<const Word*, 26>& w);
    void add_parts(std::vector<BSpline> parts, bool feed_word, std::size_t first_line);
    double scale() const { return inch_ ? mm_per_inch : 1.0; }
    Vec3 target(const std::array<const Word*, 26>& w) const;
    void require_feed(int column) const;
    // The word of G code `code10` on the line being read (g_codes_), or null.
    const Word* g_word(int code10) const {
        for (const auto& [c, w] : g_codes_)
            if (c == code10) return w;
        return nullptr;
    }
    void check_word_uses(const std::array<const Word*, 26>& w, bool m66, int motion_code) const;
    Piece arc_piece(int mode, const std::array<const Word*, 26>& w, const Vec3& end, int column) const;

    const std::string file_;
    ReadOptions options_;
    std::function<void(GcodeItem&&)> emit_;
    int line_number_ = 0;
    bool any_text_ = false;
    bool ended_ = false;

    bool inch_ = false;
    bool incremental_ = false;
    bool arc_absolute_ = false;
    int plane_ = 170;
    int motion_ = mode_none;
    std::optional<double> feed_;
    double feed_mm_ = 0.0;    // the same rate in mm/min, as the controller runs it
    int feed_line_ = 0;       // where feed_ was programmed
    int feed_zeroed_by_ = -1;  // G94 or G95 (times ten) when that set feed_ to 0, -1 when an F word did
    Vec3 pos_ = Vec3::Zero();
    std::array<int, 3> unknown_since_{0, 0, 0};  // line that made an axis unknown, 0 = known
    std::optional<Vec3> g5_mirror_;                // previous G5's (-P, -Q) in mm, right after a G5
    std::optional<std::string> units_;

    bool in_nurbs_ = false;
    int nurbs_line_ = 0;
    int nurbs_column_ = 0;
    int nurbs_order_ = 3;
    bool nurbs_feed_word_ = false;
    Vec3 nurbs_base_;
    std::vector<Vec3> nurbs_points_;

    Run run_;
    std::vector<std::string> pending_;
    std::vector<bool> pending_inner_;  // for each of pending_: hold()'s `inner`
    std::string_view text_;              // the line being read
    bool line_whole_ = true;             // its words all go to one pass (none split off)
    std::optional<std::string> lead_in_; // what the next run's first line keeps of itself
    bool next_run_cut_ = false;          // the next run starts inside a line
    std::optional<feed::Move> line_move_;  // the motion of the line being read
    feed::PathMode path_mode_ = feed::PathMode::blend;
    double blend_p_ = -1.0;  // G64 P and Q as written (program units); < 0: not given
    double blend_q_ = -1.0;
    // Parameters and O-word control flow.
    detail::Parameters params_;
    std::unique_ptr<detail::ControlFlow> flow_;
    enum class Gathering { none, definition, unit } gathering_ = Gathering::none;
    std::vector<detail::SourceLine> gathered_;
    std::string gather_name_, gather_close_;  // the O-word that ends what is gathered
    bool expanding_ = false;     // running a unit: items go to unit_items_
    bool unit_runtime_ = false;  // the unit computed a value only the machine knows
    std::vector<GcodeItem> unit_items_;
    std::map<std::string, int> unit_settings_;  // parameters a unit set that outlive it: name or #n
    // Modal state that moves the program's coordinates without motion.
    bool percent_open_ = false;    // the program opened with '%'
    bool any_line_ = false;        // a line with text read (this one included)
    bool any_line_before_ = false;  // ... before this one
    int coordinate_system_ = 540;
    bool tool_offset_ = false;      // G43 in force
    bool compensation_ = false;     // G41/G42 in force: moves copied
    bool inverse_time_ = false;     // G93: moves copied
    bool retract_to_r_ = false;     // G99 (else G98)
    double cycle_r_ = 0.0;          // canned cycles' sticky R, mm
    bool cycle_r_known_ = false;
    double cycle_old_z_ = 0.0;      // Z when the cycle began, mm
    bool feed_runtime_ = false;     // F known only when the program runs
    std::vector<std::string> nurbs_lines_;  // the G5.2 block's own lines
    bool nurbs_copied_ = false;             // weighted, or with values known only when it runs
    // Per-line scratch, kept to reuse its storage (no allocation per line).
    LexedLine line_;
    std::vector<std::pair<int, const Word*>> g_codes_;
    std::vector<const Word*> removed_;
};

void GcodeLineReader::Reader::line(std::string_view text) {
    ++line_number_;
    if (line_number_ == 1) text = detail::without_bom(text);
    if (text.size() > options_.max_line_length) {
        fail(static_cast<int>(options_.max_line_length) + 1,
             fmt::format("line longer than {} characters, expected G-code lines (LinuxCNC reads at most 255)",
                         options_.max_line_length));
    }
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (!any_text_) {
        for (const char c : text) any_text_ = any_text_ || (c != ' ' && c != '\t' && c != '\r');
    }
    any_line_before_ = any_line_before_ || any_line_;
    any_line_ = any_text_;
    if (ended_) {
        verbatim(text);
        return;
    }
    if (gathering_ != Gathering::none) {
        gather(text);
        return;
    }
    if (const auto o = detail::lex_oword(text, file_, line_number_); o && !o->keyword.empty()) {
        check_label(*o);
        const std::string& kw = o->keyword;
        close_run();
        gathered_.assign(1, detail::SourceLine{std::string(text), line_number_});
        gather_name_ = o->name;
        if (kw == "call") {
            run_unit();
            return;
        }
        if (kw == "sub" || kw == "while" || kw == "do" || kw == "if" || kw == "repeat") {
            gathering_ = kw == "sub" ? Gathering::definition : Gathering::unit;
            gather_close_ = kw == "sub" ? "endsub" : kw == "while" ? "endwhile" : kw == "do" ? "while"
                          : kw == "if" ? "endif" : "endrepeat";
            if (kw == "sub") verbatim(text);
            return;
        }
        fail(o->column, fmt::format("o{} {} without its opening block, expected the block's own O-word first", o->name,
                                    kw));
    }
    run_line(text, false);
}

GcodeLineReader::Reader::Reader(const std::string& file, const ReadOptions& options,
                                std::function<void(GcodeItem&&)> emit)
    : file_(file), options_(options), emit_(std::move(emit)) {
    params_.computed_number = [this](int n) { return computed_parameter(n); };
    params_.computed_name = [this](const std::string& name) { return computed_parameter(name); };
    params_.set_named("_value", {});
    params_.set_named("_value_returned", {});
    detail::ControlFlow::Hooks hooks;
    hooks.run = [this](const detail::SourceLine& l) {
        line_number_ = l.number;
        if (!ended_) run_line(l.text, true);
    };
    hooks.evaluate = [this](const detail::SourceLine& l) {
        line_number_ = l.number;
        return detail::lex_line(l.text, file_, l.number, &params_);
    };
    hooks.control = [this](const detail::SourceLine& l) {
        line_number_ = l.number;
        if (ended_) return;
        std::string_view t = l.text;
        while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
        const std::string comment = "; " + std::string(t);
        detail::lex_line(comment, file_, l.number, line_);
        process(comment);
    };
    flow_ = std::make_unique<detail::ControlFlow>(file_, params_, options_.max_expanded_lines, std::move(hooks));
}

std::optional<detail::Value> GcodeLineReader::Reader::computed_parameter(int n) const {
    if (n < 5420 || n > 5428) return std::nullopt;
    const int a = n - 5420;
    if (a >= 3) return detail::Value{0.0, true};  // A B C U V W: not followed
    return detail::Value{pos_[a] / scale(), unknown_since_[static_cast<std::size_t>(a)] != 0};
}

std::optional<detail::Value> GcodeLineReader::Reader::computed_parameter(const std::string& name) const {
    const auto known = [](double v) { return detail::Value{v, false}; };
    if (name == "_x" || name == "_y" || name == "_z") return computed_parameter(5420 + (name[1] - 'x'));
    if (name == "_metric") return known(inch_ ? 0.0 : 1.0);
    if (name == "_imperial") return known(inch_ ? 1.0 : 0.0);
    if (name == "_absolute") return known(incremental_ ? 0.0 : 1.0);
    if (name == "_incremental") return known(incremental_ ? 1.0 : 0.0);
    if (name == "_ijk_absolute_mode") return known(arc_absolute_ ? 1.0 : 0.0);
    if (name == "_plane") return known(static_cast<double>(plane_ == 170 ? 170 : plane_ == 180 ? 180 : 190));
    if (name == "_call_level") return known(static_cast<double>(params_.call_level()));
    if (name == "_feed") return detail::Value{feed_.value_or(0.0), feed_runtime_};
    if (name == "_vmajor") return known(2.0);
    if (name == "_vminor") return known(9.0);
    static const char* const machine[] = {
        "_line", "_motion_mode", "_ccomp", "_inverse_time", "_units_per_minute", "_units_per_rev",
        "_coord_system", "_tool_offset", "_retract_r_plane", "_retract_old_z", "_spindle_rpm_mode",
        "_spindle_css_mode", "_lathe_diameter_mode", "_lathe_radius_mode", "_spindle_on", "_spindle_cw", "_mist",
        "_flood", "_speed_override", "_feed_override", "_adaptive_feed", "_feed_hold", "_rpm", "_a", "_b", "_c",
        "_u", "_v", "_w", "_current_tool", "_current_pocket", "_selected_tool", "_selected_pocket", "_task",
        "_remap_level"};
    for (const char* m : machine)
        if (name == m) return detail::Value{0.0, true};
    return std::nullopt;
}

void GcodeLineReader::Reader::apply_settings(const LexedLine& line) {
    for (const detail::Assignment& a : line.assignments) {
        const bool persists = a.target.name.empty()
                                  ? (a.target.number > 30 || params_.call_level() == 0)
                                  : (detail::Parameters::is_global(a.target.name) || params_.call_level() == 0);
        if (a.target.name.empty()) {
            if (a.target.number >= 5400 && !a.target.runtime) {
                fail(a.column, fmt::format("parameter #{} is set by the machine, expected a parameter below #5400",
                                           a.target.number));
            }
            if (a.target.runtime) {
                params_.forget_all();  // which one is known only when the program runs
                unit_runtime_ = unit_runtime_ || expanding_;
                continue;
            }
            params_.set_number(a.target.number, a.value);
            if (expanding_ && persists) unit_settings_[fmt::format("#{}", a.target.number)] = a.target.number;
        } else {
            if (computed_parameter(a.target.name)) {
                fail(a.column, fmt::format("parameter #<{}> is read-only, expected a parameter of the program's own",
                                           a.target.name));
            }
            params_.set_named(a.target.name, a.value);
            if (expanding_ && persists) unit_settings_["#<" + a.target.name + ">"] = 0;
        }
    }
}

// The line with every computed value written as a number and its settings
// left out (the unit's lasting ones are written once after it).
std::string GcodeLineReader::Reader::expanded_text(std::string_view text, const LexedLine& line) {
    struct Span {
        std::size_t begin, end;
        std::string with;
    };
    std::vector<Span> spans;
    for (const Word& w : line.words) {
        if (!w.computed) continue;
        if (w.runtime) unit_runtime_ = true;
        spans.push_back({w.begin, w.end, std::string(1, w.letter) + detail::format_number(w.value, 8)});
    }
    for (const detail::Assignment& a : line.assignments) {
        if (a.value.runtime) unit_runtime_ = true;
        spans.push_back({a.begin, a.end, ""});
    }
    std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.begin < b.begin; });
    std::string out;
    std::size_t at = 0;
    for (const Span& sp : spans) {
        out.append(text.substr(at, sp.begin - at));
        out.append(sp.with);
        at = sp.end;
    }
    out.append(text.substr(at));
    while (!out.empty() && (out.back() == ' ' || out.back() == '\t')) out.pop_back();
    return out;
}

void GcodeLineReader::Reader::run_line(std::string_view text, bool expanded) {
    detail::lex_line(text, file_, line_number_, line_, &params_);
    if (!expanded || !line_.computed) {
        apply_settings(line_);
        process(text);
        return;
    }
    const std::string plain = expanded_text(text, line_);
    apply_settings(line_);
    if (plain.find_first_not_of(" \t") == std::string::npos) return;  // only settings: written after the unit
    // The values known only at run time stay so in the line as written out
    // (its words are the same, in the same order).
    std::vector<bool> runtime;
    for (const Word& w : line_.words) runtime.push_back(w.runtime);
    detail::lex_line(plain, file_, line_number_, line_, &params_);
    line_.assignments.clear();
    for (std::size_t k = 0; k < line_.words.size() && k < runtime.size(); ++k) line_.words[k].runtime = runtime[k];
    process(plain);
}

void GcodeLineReader::Reader::check_label(const detail::OWord& o) {
    const std::string& kw = o.keyword;
    if (kw == "while") {
        const auto it = std::find(open_do_.begin(), open_do_.end(), o.name);
        if (it != open_do_.end()) {  // the end of a do block
            open_do_.erase(it);
            return;
        }
    }
    if (kw != "sub" && kw != "while" && kw != "do" && kw != "if" && kw != "repeat") return;
    if (kw == "do") open_do_.push_back(o.name);
    const auto [it, fresh] = labels_.emplace(o.name, line_number_);
    if (!fresh) {
        fail(o.column, fmt::format("duplicate O-word label o{} (its block opens on line {}), expected each block's "
                                   "label used by that block only", o.name, it->second));
    }
}

void GcodeLineReader::Reader::gather(std::string_view text) {
    gathered_.push_back(detail::SourceLine{std::string(text), line_number_});
    if (gathering_ == Gathering::definition) verbatim(text);
    const auto o = detail::lex_oword(text, file_, line_number_);
    if (o && !o->keyword.empty()) check_label(*o);
    if (!o || o->name != gather_name_ || o->keyword != gather_close_) return;
    if (gathering_ == Gathering::unit) {
        gathering_ = Gathering::none;
        run_unit();
        return;
    }
    gathering_ = Gathering::none;
    auto block = std::make_shared<const detail::Block>(std::move(gathered_), file_);
    gathered_.clear();
    flow_->define(gather_name_, block, 1, block->lines().size() - 1);
}

void GcodeLineReader::Reader::run_unit() {
    auto block = std::make_shared<const detail::Block>(std::move(gathered_), file_);
    gathered_.clear();
    const int last_line = line_number_;
    close_run();
    expanding_ = true;
    unit_runtime_ = false;
    unit_items_.clear();
    unit_settings_.clear();
    bool runtime_flow = false;
    try {
        flow_->run(block);
    } catch (const detail::RuntimeFlow&) {
        runtime_flow = true;
    }
    line_number_ = last_line;
    close_run();
    expanding_ = false;
    const auto& lines = block->lines();
    if (runtime_flow) {
        // Which way it goes is known only on the machine: nothing after it
        // is known until programmed again.
        params_.forget_all();
        unknown_since_ = {lines.front().source.number, lines.front().source.number, lines.front().source.number};
        feed_runtime_ = true;
    }
    std::vector<std::string> settings;
    for (const auto& [name, number] : unit_settings_) {
        const detail::Value v = number > 0 ? params_.number(number) : *params_.named(name.substr(2, name.size() - 3));
        if (v.runtime) unit_runtime_ = true;
        settings.push_back(fmt::format("{}={}", name, detail::format_number(v.number, 10)));
    }
    if (runtime_flow || unit_runtime_) {
        // Copied as it is: what it runs depends on the machine.
        line_number_ = lines.front().source.number;
        copied("O-word blocks on values known only when the program runs");
        line_number_ = last_line;
        for (const auto& l : lines) emit_(GcodeItem{VerbatimLine{l.source.text}});
        unit_items_.clear();
        return;
    }
    ExpansionBegin begin;
    for (const auto& l : lines) begin.source.push_back(l.source.text);
    begin.first_line = static_cast<std::size_t>(lines.front().source.number);
    begin.last_line = static_cast<std::size_t>(lines.back().source.number);
    emit_(GcodeItem{std::move(begin)});
    for (GcodeItem& item : unit_items_) emit_(std::move(item));
    unit_items_.clear();
    for (const std::string& setting : settings) emit_(GcodeItem{VerbatimLine{setting}});
    emit_(GcodeItem{ExpansionEnd{}});
}

void GcodeLineReader::Reader::finish() {
    if (!any_text_) throw ParseError(file_, 1, 1, "empty file, expected G-code");
    if (gathering_ != Gathering::none) {
        const auto o = detail::lex_oword(gathered_.front().text, file_, gathered_.front().number);
        throw ParseError(file_, gathered_.front().number, o->column,
                         fmt::format("o{} {} not closed, expected o{} {} after it", o->name, o->keyword, o->name,
                                     gather_close_));
    }
    if (in_nurbs_) {
        throw ParseError(file_, nurbs_line_, nurbs_column_,
                         "G5.2 NURBS block not closed, expected G5.3 after its control points");
    }
    close_run();
}

void GcodeLineReader::Reader::close_run(bool cut) {
    if (cut && run_.open && run_.last_line == static_cast<std::size_t>(line_number_)) {
        run_.copyable = false;
        next_run_cut_ = true;
    }
    if (run_.open && !run_.pieces.empty()) {
        std::vector<BSpline> parts;
        std::vector<BSpline> programmed;  // same parts, G1 runs as polylines
        std::vector<Vec3> points;
        bool any_line = false;
        bool any_arc = false;
        auto flush_points = [&] {
            if (points.size() >= 2) {
                parts.push_back(interpolate_cubic(points, 3));
                programmed.push_back(polyline(points, 3));
                any_line = true;
            }
            points.clear();
        };
        // Where each piece ends on the pass's parameter (parts continue one
        // another's parameters, concatenate()): a G1 vertex is a knot of its
        // polyline, a curve ends where its part does.
        std::vector<double> piece_end;
        double offset = 0.0;
        std::size_t line_pieces = 0;
        auto flush_ends = [&] {
            if (line_pieces > 0) {
                const BSpline& poly = programmed.back();
                const auto& u = poly.knots();
                for (std::size_t j = 1; j <= line_pieces; ++j)
                    piece_end.push_back(offset + u[std::min(j + 1, u.size() - 1)] - poly.t_min());
                offset += poly.t_max() - poly.t_min();
            }
            line_pieces = 0;
        };
        for (const Piece& piece : run_.pieces) {
            if (piece.is_line) {
                if (points.empty()) points.push_back(piece.start);
                points.push_back(piece.end);
                ++line_pieces;
            } else {
                flush_points();
                flush_ends();
                parts.push_back(*piece.spline);
                programmed.push_back(*piece.spline);
                offset += piece.spline->t_max() - piece.spline->t_min();
                piece_end.push_back(offset);
                if (piece.arc) any_arc = true;
            }
        }
        flush_points();
        flush_ends();
        BSpline path = parts.size() == 1 ? parts.front() : concatenate(parts);
        Pass pass{std::move(path)};
        if (any_line) pass.programmed = programmed.size() == 1 ? programmed.front() : concatenate(programmed);
        if (any_arc) pass.programmed_error = tol::arc_to_cubic;
        pass.source_line = run_.first_line;
        pass.source_line_end = run_.last_line;
        pass.gcode = run_.state;
        pass.moves = std::move(run_.moves);
        pass.lead_in = std::move(run_.lead_in);
        pass.keep_reason = std::move(run_.keep_reason);
        const double t0 = pass.path.t_min();
        for (auto& [count, text] : run_.inner) {
            const double t = count == 0 || piece_end.empty() ? 0.0 : piece_end[std::min(count, piece_end.size()) - 1];
            pass.inner_lines.push_back({t0 + t, std::move(text)});
        }
        if (run_.copyable) pass.source_lines = std::move(run_.source);
        out(std::move(pass));
    }
    run_ = Run{};
    for (const std::string& line : pending_) verbatim(line);
    pending_.clear();
    pending_inner_.clear();
}

Vec3 GcodeLineReader::Reader::target(const std::array<const Word*, 26>& w) const {
    Vec3 end = pos_;
    const char axes[3] = {'X', 'Y', 'Z'};
    for (int a = 0; a < 3; ++a) {
        const Word* word = w[static_cast<std::size_t>(axes[a] - 'A')];
        if (word == nullptr) continue;
        const double v = word->value * scale();
        end[a] = incremental_ ? end[a] + v : v;
        // The lexer bounds each number in the file's units; G91 sums and G20
        // values in mm can still leave the range every writer handles.
        if (std::abs(end[a]) > tol::max_coordinate) {
            fail(word->column, fmt::format("{} position {:.6g} mm{}, expected at most {:g} mm in magnitude", axes[a],
                                           end[a], incremental_ ? " (sum of G91 moves)" : "", tol::max_coordinate));
        }
    }
    return end;
}

// Words of a line that LinuxCNC stops on although tpsmooth would only copy
// them (rs274's messages in quotes; tests/io/rs274_test.cpp runs them).
void GcodeLineReader::Reader::check_word_uses(const std::array<const Word*, 26>& w, bool m66, int motion_code) const {
    const auto word = [&](char c) { return w[static_cast<std::size_t>(c - 'A')]; };
    const auto has_g = [&](int c) { return g_word(c) != nullptr; };
    if (const Word* h = word('H'); h && !has_g(430) && !has_g(432)) {  // "H word with no G43 or G76 to use it"
        fail(h->column, "H word without G43 or G43.2, expected H (the tool length offset's tool) only beside them");
    }
    const bool compensation_code = has_g(410) || has_g(411) || has_g(420) || has_g(421);
    if (const Word* d = word('D'); d && !has_g(960) && !compensation_code) {  // "D word with no G41 ... G96 to use it"
        fail(d->column, "D word without G41, G42 or G96, expected D (a tool or the maximum spindle speed) only "
                        "beside them");
    }
    const bool cycle = is_cycle(motion_code) || (motion_code == mode_none && is_cycle(motion_));
    if (const Word* l = word('L'); l && !m66 && !in_nurbs_ && motion_code != mode_nurbs && !has_g(100) && !cycle) {
        fail(l->column, "L word without G5.2, G10, a canned cycle or M66, expected L only with them");
    }
    if (const Word* g4 = g_word(40)) {  // "Dwell time missing with G4"
        const Word* p = word('P');
        if (p == nullptr) fail(g4->column, "G4 without P, expected G4 P<seconds>");
        if (p->value < 0.0) fail(p->column, fmt::format("dwell P{} with G4, expected P >= 0 seconds", p->value));
    }
    if (const Word* t = word('T'); t && (t->value < 0.0 || t->value != std::floor(t->value))) {
        fail(t->column, fmt::format("tool T{}, expected a whole tool number >= 0", t->value));
    }
}

void GcodeLineReader::Reader::require_feed(int column) const {
    // LinuxCNC: "Cannot do G1 with zero feed rate" (G2, G3, G5 alike; the
    // rate is 0 until the first F word).
    if (!feed_) fail(column, "feed move before any F word (a zero feed rate), expected a positive F word first");
    if (*feed_ == 0.0) {
        fail(column, fmt::format("feed move with a zero feed rate ({} on line {}{}), expected a positive F word first",
                                 feed_zeroed_by_ < 0 ? "F0" : g_name(feed_zeroed_by_), feed_line_,
                                 feed_zeroed_by_ < 0 ? "" : " sets it to 0"));
    }
}

namespace {

// An arc plane as RS274NGC orders it: its first, second and normal axis
// (G17: X Y Z, G18: Z X Y, G19: Y Z X, each a rotation of X Y Z, so that
// G2 is clockwise seen from the normal's positive side in all three), the
// offset letters of the first and second axis, and the one it refuses.
struct ArcPlane {
    std::array<int, 3> axis;
    char first, second, refused;
    const char* name;
};

ArcPlane arc_plane(int plane) {
    if (plane == 180) return {{2, 0, 1}, 'K', 'I', 'J', "XZ plane (G18)"};
    if (plane == 190) return {{1, 2, 0}, 'J', 'K', 'I', "YZ plane (G19)"};
    return {{0, 1, 2}, 'I', 'J', 'K', "XY plane (G17)"};
}

// A point in the plane's frame (first, second, normal) and back.
Vec3 to_plane(const ArcPlane& pl, const Vec3& p) { return {p[pl.axis[0]], p[pl.axis[1]], p[pl.axis[2]]}; }
Vec3 from_plane(const ArcPlane& pl, const Vec3& q) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[pl.axis[static_cast<std::size_t>(k)]] = q[k];
    return p;
}

}  // namespace

Piece GcodeLineReader::Reader::arc_piece(int mode, const std::array<const Word*, 26>& w, const Vec3& end_xyz,
                                         int column) const {
    const auto word = [&](char c) { return w[static_cast<std::size_t>(c - 'A')]; };
    const std::string name = g_name(mode);
    const ArcPlane pl = arc_plane(plane_);
    const char fi = pl.first, se = pl.second;
    const bool ijk = word(fi) || word(se);
    if (!ijk && !word('R')) {
        fail(column, fmt::format("missing arc centre for {}: none of {} {} R given, expected {} and {} (centre) or R "
                                 "(radius)", name, fi, se, fi, se));
    }
    if (ijk && word('R')) {
        fail(word('R')->column, fmt::format("{} with both R and {}/{}, expected one of them", name, fi, se));
    }
    if (word(pl.refused)) {
        fail(word(pl.refused)->column, fmt::format("{} word with {} in the {}, expected {} and {}", pl.refused, name,
                                                   pl.name, fi, se));
    }
    // Worked in the plane's frame: x, y the plane's axes, z its normal.
    const Vec3 start = to_plane(pl, pos_);
    const Vec3 end = to_plane(pl, end_xyz);
    const double s = scale();
    Vec3 center = start;
    if (ijk) {
        if (arc_absolute_) {
            if (!word(fi) || !word(se)) {
                fail(column, fmt::format("missing {} word in absolute centre arc (G90.1), expected both {} and {}",
                                         word(fi) ? se : fi, fi, se));
            }
            center.x() = word(fi)->value * s;
            center.y() = word(se)->value * s;
        } else {
            center.x() += word(fi) ? word(fi)->value * s : 0.0;
            center.y() += word(se) ? word(se)->value * s : 0.0;
        }
    } else {
        const Vec3 chord(end.x() - start.x(), end.y() - start.y(), 0.0);
        const double length = chord.norm();
        if (length < tol::same_point) {
            fail(column, fmt::format("{} in R form ends at its start point, expected an end point away from the "
                                     "start (a full circle needs I J)", name));
        }
        double r = std::abs(word('R')->value) * s;
        const double half = length / 2.0;
        const double r_tol = inch_ ? tol::gcode_r_form_inch * mm_per_inch : tol::gcode_r_form_mm;
        if (r < half) {
            if (half - r > r_tol) {
                fail(word('R')->column, fmt::format("radius R{} too small to reach the end point (half chord {}), "
                                                    "expected |R| >= half the chord",
                                                    word('R')->value, half / s));
            }
            r = half;
        }
        const double h = std::sqrt(std::max(0.0, r * r - half * half));
        const Vec3 left(-chord.y() / length, chord.x() / length, 0.0);
        // Small arc (R > 0): the centre is left of the chord for G3, right for G2.
        double side = mode == mode_ccw ? 1.0 : -1.0;
        if (word('R')->value < 0) side = -side;
        center = start + 0.5 * chord + side * h * left;
    }
    center.z() = 0.0;
    const double r1 = std::hypot(start.x() - center.x(), start.y() - center.y());
    const double r2 = std::hypot(end.x() - center.x(), end.y() - center.y());
    if (r1 < tol::same_point || r2 < tol::same_point) {
        fail(column, fmt::format("zero-radius {} (start or end point at the centre), expected a centre away from "
                                 "both", name));
    }
    {
        // LinuxCNC compares in program units (interp_arc.cc, arc_data_ijk).
        const double abs_err = std::abs(r1 - r2) / s;
        const double rel_err = std::abs(r1 - r2) / std::max(r1, r2);
        const double abs_tol = inch_ ? tol::gcode_arc_radius_inch : tol::gcode_arc_radius_mm;
        if (abs_err > 100.0 * abs_tol || (rel_err > tol::gcode_arc_radius_rel && abs_err > abs_tol)) {
            fail(column, fmt::format("radius to end of arc differs from radius to start ({}: r1={:.4f} r2={:.4f} "
                                     "{}), expected a difference within LinuxCNC's tolerance {:.4f} {} or {}%",
                                     name, r1 / s, r2 / s, inch_ ? "inch" : "mm", abs_tol, inch_ ? "inch" : "mm",
                                     100.0 * tol::gcode_arc_radius_rel));
        }
    }
    const double a0 = std::atan2(start.y() - center.y(), start.x() - center.x());
    const double a1 = std::atan2(end.y() - center.y(), end.x() - center.x());
    const double two_pi = 2.0 * std::numbers::pi;
    const bool closed = std::hypot(end.x() - start.x(), end.y() - start.y()) < tol::same_point;
    double sweep = a1 - a0;
    if (mode == mode_ccw) {
        while (sweep <= 0.0) sweep += two_pi;
        if (closed) sweep = two_pi;
    } else {
        while (sweep >= 0.0) sweep -= two_pi;
        if (closed) sweep = -two_pi;
    }
    if (const Word* p = word('P')) {
        const long turns = std::lround(p->value);
        if (turns < 1 || std::abs(p->value - static_cast<double>(turns)) > 1e-9) {
            fail(p->column, fmt::format("P{} turns of {}, expected a whole number >= 1", p->value, name));
        }
        sweep += static_cast<double>(turns - 1) * (sweep > 0 ? two_pi : -two_pi);
    }
    const Arc arc{center, r1, a0, sweep, start.z(), end.z()};
    Piece piece;
    piece.is_line = false;
    piece.start = pos_;
    piece.end = end_xyz;
    try {
        const BSpline in_plane = arc_to_cubic(arc, tol::arc_to_cubic, 3);
        std::vector<Vec3> points;
        points.reserve(in_plane.control_points().size());
        for (const Vec3& q : in_plane.control_points()) points.push_back(from_plane(pl, q));
        piece.spline = pinned_ends(in_plane.with_control_points(std::move(points)), pos_, end_xyz);
    } catch (const Unsupported& e) {  // too many turns or too large a radius for its pieces
        fail(column, std::string(e.what()).substr(std::string_view("error: ").size()));
    }
    piece.arc = true;
    piece.arc_geometry = arc;
    piece.arc_center = from_plane(pl, Vec3(center.x(), center.y(), start.z()));
    piece.arc_axis = from_plane(pl, Vec3(0, 0, sweep > 0 ? 1.0 : -1.0));
    return piece;
}

// G10: offsets set. Where they are the ones in force, the program's
// coordinates move without motion: L20 says where the axes named now are,
// L2 shifts them by an amount not known here, and a tool-table change
// (L1 L10 L11) may move Z under a tool length offset in force.
void GcodeLineReader::Reader::settle_g10(const std::array<const Word*, 26>& w) {
    const auto word = [&](char c) { return w[static_cast<std::size_t>(c - 'A')]; };
    const Word* l = word('L');
    const Word* p = word('P');
    const int kind = l ? static_cast<int>(std::lround(l->value)) : 0;
    if (kind == 1 || kind == 10 || kind == 11) {
        if (tool_offset_) forget_position(true, true, true);
        return;
    }
    if (kind != 2 && kind != 20) return;
    static constexpr int systems[] = {540, 550, 560, 570, 580, 590, 591, 592, 593};
    const long n = p ? std::lround(p->value) : 0;
    const bool in_force = n == 0 || (n >= 1 && n <= 9 && systems[n - 1] == coordinate_system_) || (p && p->runtime);
    if (!in_force) return;
    for (int a = 0; a < 3; ++a) {
        const Word* v = word(static_cast<char>('X' + a));
        if (!v) continue;
        if (kind == 20 && !v->runtime) {
            pos_[a] = v->value * scale();
            unknown_since_[static_cast<std::size_t>(a)] = 0;
        } else {
            unknown_since_[static_cast<std::size_t>(a)] = line_number_;
        }
    }
}

// A canned cycle, probe or spindle-synchronized move: copied as written,
// the position it leaves followed where RS274NGC defines it.
void GcodeLineReader::Reader::copied_motion(int mode, bool explicit_code, const std::array<const Word*, 26>& w) {
    const auto word = [&](char c) { return w[static_cast<std::size_t>(c - 'A')]; };
    copied(is_cycle(mode) ? "canned-cycle moves" : is_probe(mode) ? "probing moves (G38)" : "spindle-synchronized moves (G33, G76)");
    bool runtime = false;
    for (const Word& x : line_.words) runtime = runtime || x.runtime;
    motion_ = mode;
    g5_mirror_.reset();
    if (is_cycle(mode)) {
        if (explicit_code) cycle_old_z_ = pos_.z();
        if (const Word* r = word('R')) {
            cycle_r_ = r->value * scale();
            cycle_r_known_ = !r->runtime && !incremental_;
        }
        if (incremental_ || runtime || word('L')) {  // repeats and G91 holes: not followed
            forget_position(true, true, true);
            return;
        }
        for (int a = 0; a < 2; ++a) {
            if (const Word* v = word(static_cast<char>('X' + a))) {
                pos_[a] = v->value * scale();
                unknown_since_[static_cast<std::size_t>(a)] = 0;
            }
        }
        // After each hole: the R plane (G99), or the higher of R and where Z was (G98).
        if (!cycle_r_known_ || unknown_since_[2] != 0) {
            forget_position(false, false, true);
            return;
        }
        pos_.z() = retract_to_r_ ? cycle_r_ : std::max(cycle_r_, pos_.z());
        return;
    }
    if (mode == 330 && !runtime) {  // G33 ends where it says
        const Vec3 end = target(w);
        pos_ = end;
        return;
    }
    // Probes stop where they touch; tapping and threading return by their own rules.
    forget_position(word('X') != nullptr || mode == 760, word('Y') != nullptr, word('Z') != nullptr || mode == 760);
}

void GcodeLineReader::Reader::move(feed::Move m) {
    m.mode = path_mode_;
    const double p = std::max(blend_p_, 0.0);
    m.p = p * scale();
    m.q = (blend_q_ >= 0.0 ? blend_q_ : p) * scale();  // RS274NGC: Q defaults to P
    if (m.kind != feed::MoveKind::rapid) m.feed = feed_mm_ / 60.0;
    m.line = static_cast<std::size_t>(line_number_);
    if (options_.on_move) options_.on_move(m);
    line_move_ = std::move(m);
}

// What makes LinuxCNC's task wait for the motion queue to run empty
// (measured on its planner: G4, M3 and M8 between G1 moves each add a stop).
void GcodeLineReader::Reader::stop_events(const std::array<const Word*, 26>& w) {
    if (!options_.on_move) return;
    bool stop = false;
    for (const Word& x : line_.words) {
        if (x.letter != 'M') continue;
        const int c = code_times_ten(x.value);
        stop = stop || c == 0 || c == 10 || c == 30 || c == 40 || c == 50 || c == 60 || c == 70 || c == 80 ||
               c == 90 || c == 600;
    }
    if (g_word(40)) {
        const Word* p = w[static_cast<std::size_t>('P' - 'A')];
        feed::Move m = motion(feed::MoveKind::dwell, pos_, pos_);
        m.seconds = p ? p->value : 0.0;
        m.line = static_cast<std::size_t>(line_number_);
        options_.on_move(m);
    } else if (stop) {
        feed::Move m = motion(feed::MoveKind::stop, pos_, pos_);
        m.line = static_cast<std::size_t>(line_number_);
        options_.on_move(m);
    }
}

// Spline pieces cut at corners found inside them: a pass ends between two,
// whatever their own polygons say at the cut.
void GcodeLineReader::Reader::add_parts(std::vector<BSpline> parts, bool feed_word, std::size_t first_line) {
    bool first = true;
    for (BSpline& part : parts) {
        if (!first) close_run(true);
        first = false;
        // Built whole (designated initializers run in order: the ends are
        // read before the spline moves): assigning into an empty optional
        // drew GCC 12's -Wmaybe-uninitialized in the sanitizer build.
        Piece piece{.is_line = false, .start = part.front(), .end = part.back(), .spline = std::move(part),
                    .arc = false, .arc_geometry = std::nullopt};
        add_piece(std::move(piece), feed_word, first_line);
    }
}

void GcodeLineReader::Reader::add_piece(Piece piece, bool feed_word, std::size_t first_line) {
    // End points are bounded where they are read; an arc or a spline can
    // still swing beyond them (a large radius), and the writer's points with it.
    if (piece.spline) {
        const double far = piece.spline->max_coordinate_magnitude();
        if (far > tol::max_coordinate) {
            fail(1, fmt::format("{} reaches a coordinate of {:.6g} mm, expected at most {:g} mm in magnitude",
                                piece.arc ? "arc" : "spline", far, tol::max_coordinate));
        }
    }
    DrawnTurns turns = drawn_turns(piece, options_.break_angle_deg);
    if (!turns.cuts.empty()) {
        add_parts(piece.spline->split_at_each(turns.cuts), feed_word, first_line);
        return;
    }
    if (run_.open && !run_.pieces.empty() && run_.last_direction && turns.start) {
        if (turning_angle_deg(*run_.last_direction, *turns.start) > options_.break_angle_deg) close_run(true);
    }
    if (!run_.open) {
        run_.open = true;
        run_.lead_in = std::move(lead_in_);
        lead_in_.reset();
        run_.copyable = !next_run_cut_;
        next_run_cut_ = false;
        run_.state.path_mode = path_mode_;
        run_.state.blend_p = blend_p_;
        run_.state.blend_q = blend_q_;
        run_.first_line = first_line;
        run_.state.inch = inch_;
        run_.state.incremental = incremental_;
        run_.state.plane = plane_;
        run_.state.feed = feed_;
        run_.state.feed_word_in_pass = feed_word;
        run_.state.start_position = piece.start;
    }
    // Comments and zero-length moves inside a pass belong to it.
    const bool opening_line = run_.pieces.empty();  // a split line can only open a run
    if ((!line_whole_ && !opening_line) || first_line != static_cast<std::size_t>(line_number_)) run_.copyable = false;
    for (std::size_t k = 0; k < pending_.size(); ++k)
        if (pending_inner_[k]) run_.inner.emplace_back(run_.pieces.size(), pending_[k]);
    if (first_line == static_cast<std::size_t>(line_number_) && run_.source_through != first_line) {
        // The move line's N number in front of the moves drawn from it, its comments after them.
        for (const Word& w : line_.words)
            if (w.letter == 'N') run_.inner.emplace_back(run_.pieces.size(), std::string(text_.substr(w.begin, w.end - w.begin)));
        for (const detail::Comment& c : line_.comments)
            run_.inner.emplace_back(run_.pieces.size() + 1, std::string(text_.substr(c.begin, c.end - c.begin)));
    }
    if (run_.copyable && run_.source_through != static_cast<std::size_t>(line_number_)) {
        for (std::string& held : pending_) run_.source.push_back(std::move(held));
        run_.source.emplace_back(text_);
        run_.source_through = static_cast<std::size_t>(line_number_);
    }
    if (!run_.copyable) run_.source.clear();
    pending_.clear();
    pending_inner_.clear();
    if (line_move_) {
        run_.moves.push_back(std::move(*line_move_));
        line_move_.reset();
    }
    if (options_.max_pass_moves > 0 && run_.pieces.size() >= options_.max_pass_moves) {
        fail(1, fmt::format("pass starting at line {} has more than {} moves, expected at most {} moves per pass "
                            "(the memory bound: split the pass, or raise --max-memory)",
                            run_.first_line, options_.max_pass_moves, options_.max_pass_moves));
    }
    if (turns.end) run_.last_direction = turns.end;
    run_.pieces.push_back(std::move(piece));
    run_.last_line = static_cast<std::size_t>(line_number_);
}

namespace {

// The line without the characters of `removed` words, spaces collapsed;
// empty when nothing but N numbers and comments would remain.
std::string rest_of_line(std::string_view text, const LexedLine& line, const std::vector<const Word*>& removed) {
    std::vector<bool> drop(text.size(), false);
    bool keeps_word = false;
    for (const Word& w : line.words) {
        bool is_removed = false;
        for (const Word* r : removed) is_removed = is_removed || r == &w;
        if (is_removed) {
            for (std::size_t k = w.begin; k < w.end && k < text.size(); ++k) drop[k] = true;
        } else if (w.letter != 'N') {
            keeps_word = true;
        }
    }
    if (!keeps_word && line.assignments.empty()) return {};
    std::string out;
    for (std::size_t k = 0; k < text.size(); ++k) {
        if (drop[k]) continue;
        const char c = text[k];
        const bool space = c == ' ' || c == '\t';
        if (space && (out.empty() || out.back() == ' ')) continue;
        out.push_back(space ? ' ' : c);
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

}  // namespace

// The line just lexed into line_ (its settings applied), `text` as written out.
void GcodeLineReader::Reader::process(std::string_view text) {
    const LexedLine& line = line_;
    text_ = text;
    line_whole_ = true;
    line_move_.reset();
    if (line.percent) {
        // LinuxCNC: a '%' alone on the first line opens the program and the
        // next one ends it; any other '%' is "Bad character '%' used".
        if (!percent_open_ && any_line_before_) {
            fail(static_cast<int>(text.find('%')) + 1,
                 "'%' with no '%' opening the program on its first line, expected both or neither (LinuxCNC stops "
                 "on it: bad character)");
        }
        if (percent_open_) ended_ = true;
        percent_open_ = true;
        close_run();
        verbatim(text);
        return;
    }
    if (detail::is_pass_break(line)) {
        if (in_nurbs_) fail(1, "pass break inside a G5.2 NURBS block, expected X Y P control points or G5.3");
        close_run();  // dropped: the writer puts it back between the two passes
        return;
    }
    if (line.empty() && (!line.assignments.empty() || line.oword)) {  // settings, a program number
        if (in_nurbs_) fail(1, "parameter setting inside a G5.2 NURBS block, expected X Y P control points or G5.3");
        close_run();
        verbatim(text);
        return;
    }
    if (line.only_line_numbers()) {  // a line number alone runs nothing: a comment line
        bool active = false;
        for (const auto& c : line.comments) active = active || detail::is_active_comment(c);
        if (active || line.block_delete) {
            if (in_nurbs_) fail(1, "active comment inside a G5.2 NURBS block, expected X Y P control points or G5.3");
            close_run();
            verbatim(text);
        } else {
            hold(text, true);
        }
        return;
    }

    // Sort the words: G and M codes, and one of every other letter.
    std::array<const Word*, 26> w{};
    std::vector<std::pair<int, const Word*>>& g_codes = g_codes_;
    g_codes.clear();
    const Word* motion_word = nullptr;
    int motion_code = mode_none;
    bool program_end = false, m66 = false, extra_axes = false;
    std::array<int, detail::modal_group_count> g_in_group, m_in_group;  // the code of each modal group on this line
    g_in_group.fill(-1);
    m_in_group.fill(-1);
    const auto claim_group = [&](std::array<int, detail::modal_group_count>& in_group,
                                 const std::optional<ModalGroup>& group, const Word& word, int c) {
        if (!group) return;
        int& first = in_group[static_cast<std::size_t>(group->number)];
        if (first >= 0) {
            const char l = word.letter;
            fail(word.column, first == c ? fmt::format("{} twice on one line, expected it once", code_name(l, c))
                                         : fmt::format("{} and {} on one line, both of modal group {} ({}), expected at "
                                                       "most one", code_name(l, first), code_name(l, c), group->number,
                                                       group->name));
        }
        first = c;
    };
    for (const Word& word : line.words) {
        const char l = word.letter;
        if (l == 'G') {
            const int c = code_times_ten(word.value);
            if (c < 0) fail(word.column, fmt::format("unknown G-code word G{}, {}", word.value, expected_g_words));
            if (const auto reason = unsupported_g_reason(c)) {
                fail(word.column, fmt::format("{} G-code word {}{}, {}", *reason == "unknown" ? "unknown" : "unsupported",
                                              g_name(c), *reason == "unknown" ? "" : " (" + *reason + ")",
                                              expected_g_words));
            }
            claim_group(g_in_group, g_modal_group(c), word, c);
            const bool is_motion = c == 0 || c == 10 || c == 20 || c == 30 || c == 50 || c == 51 || c == 52 ||
                                   c == 53 || c == mode_cancel || is_copied_motion(c);
            if (is_motion) {
                // G80 beside another motion word: LinuxCNC runs the other one.
                if (motion_word != nullptr && c == mode_cancel) continue;
                if (motion_word != nullptr && motion_code != mode_cancel) {
                    fail(word.column, fmt::format("two motion words {} and {} on one line, expected one",
                                                  g_name(motion_code), g_name(c)));
                }
                motion_word = &word;
                motion_code = c;
            } else {
                g_codes.emplace_back(c, &word);
            }
            continue;
        }
        if (l == 'M') {
            const int c = code_times_ten(word.value);
            claim_group(m_in_group, m_modal_group(c), word, c);
            if (c == 980 || c == 990) {
                fail(word.column, fmt::format("unsupported M-code word M{} (subprograms), expected M-codes that do "
                                              "not jump", c / 10));
            }
            if (c == 20 || c == 300) program_end = true;
            if (c == 660) m66 = true;
            continue;
        }
        if (l == 'A' || l == 'B' || l == 'C' || l == 'U' || l == 'V' || l == 'W') extra_axes = true;
        if (l == 'E') fail(word.column, "unsupported word E, expected RS274NGC words (E is not a LinuxCNC axis)");
        auto& slot = w[static_cast<std::size_t>(l - 'A')];
        if (slot != nullptr) fail(word.column, fmt::format("two {} words on one line, expected one", l));
        // LinuxCNC refuses these lines ("Negative f word used", "Negative
        // spindle speed used"), so a program with them never runs.
        if ((l == 'F' || l == 'S') && word.value < 0.0) {
            const char* what = l == 'F' ? "feed rate" : "spindle speed";
            fail(word.column, fmt::format("negative {} word {}{}, expected a {} >= 0", what, l, word.value, what));
        }
        slot = &word;
    }
    const auto word = [&](char c) { return w[static_cast<std::size_t>(c - 'A')]; };
    const auto has_g = [&](int c) { return g_word(c) != nullptr; };

    if (in_nurbs_ && motion_code != mode_nurbs_end && motion_code != mode_none && motion_code != mode_nurbs) {
        fail(motion_word->column, fmt::format("{} inside a G5.2 NURBS block, expected X Y P control points or G5.3",
                                              g_name(motion_code)));
    }
    if (in_nurbs_) {
        for (const Word& x : line.words) {
            const bool allowed = x.letter == 'X' || x.letter == 'Y' || x.letter == 'P' || x.letter == 'L' ||
                                 x.letter == 'N' || (x.letter == 'G' && &x == motion_word);
            if (!allowed) {
                fail(x.column, fmt::format("word {} inside a G5.2 NURBS block, expected X Y P control points or G5.3",
                                           x.letter));
            }
        }
    }

    check_word_uses(w, m66, motion_code);
    stop_events(w);

    // Modal state of the line (RS274NGC runs it before the motion).
    const std::optional<double> feed_before = feed_;
    // RS274NGC sets the feed rate before the units: `G20 F6` is 6 mm/min
    // (LinuxCNC ran it at 0.1 mm/s), and a later G20/G21 keeps the rate.
    const double feed_scale = scale();
    bool state_changed = false;
    for (const auto& [c, g] : g_codes) {
        switch (c) {
            case 200: case 210:
                inch_ = c == 200;
                if (!units_) units_ = inch_ ? "inch" : "mm";
                break;
            case 900: incremental_ = false; break;
            case 940: case 950:  // RS274NGC zeroes the rate on every G94/G95; an F on the line comes after
                inverse_time_ = false;
                feed_runtime_ = false;
                feed_ = 0.0;
                feed_mm_ = 0.0;
                feed_line_ = line_number_;
                feed_zeroed_by_ = c;
                break;
            case 910: incremental_ = true; break;
            case 901: arc_absolute_ = true; break;
            case 911: arc_absolute_ = false; break;
            case 170: case 180: case 190: plane_ = c; break;
            case 921: case 922: case 923: case 520:  // offsets dropped or restored by an amount not known here
                forget_position(true, true, true);
                break;
            case 540: case 550: case 560: case 570: case 580: case 590: case 591: case 592: case 593:
                if (c != coordinate_system_) forget_position(true, true, true);
                coordinate_system_ = c;
                break;
            case 430: case 432:
                forget_position(false, false, true);
                tool_offset_ = true;
                break;
            case 431:
                forget_position(word('X') != nullptr, word('Y') != nullptr, word('Z') != nullptr);
                tool_offset_ = true;
                break;
            case 490:
                if (tool_offset_) forget_position(false, false, true);
                tool_offset_ = false;
                break;
            case 400: compensation_ = false; break;
            case 410: case 411: case 420: case 421: compensation_ = true; break;
            case 930: inverse_time_ = true; break;
            case 980: retract_to_r_ = false; break;
            case 990: retract_to_r_ = true; break;
            case 610: path_mode_ = feed::PathMode::exact_stop; break;
            case 611: path_mode_ = feed::PathMode::exact_path; break;
            case 640:
                path_mode_ = feed::PathMode::blend;
                blend_p_ = word('P') ? word('P')->value : -1.0;
                blend_q_ = word('Q') ? word('Q')->value : -1.0;
                break;
            default: break;
        }
        state_changed = true;
    }
    if (const Word* f = word('F')) {
        feed_ = f->value, feed_line_ = line_number_, feed_zeroed_by_ = -1;
        feed_mm_ = f->value * feed_scale;
        feed_runtime_ = f->runtime;
    }
    if (motion_code == mode_cancel) motion_ = mode_none;

    const bool axis_words = word('X') || word('Y') || word('Z');
    const bool axes_consumed = has_g(280) || has_g(300) || has_g(431) || has_g(920) || has_g(100) || has_g(520);
    int mode = motion_code;
    if (mode == mode_none && axis_words && !axes_consumed) {
        if (motion_ == mode_none) {
            const Word* first = word('X') ? word('X') : word('Y') ? word('Y') : word('Z');
            fail(first->column, "axis words without a motion mode, expected G0, G1, G2, G3 or G5 first");
        }
        mode = motion_;
    }
    if (const Word* g53 = g_word(530); g53 && incremental_) {  // rs274: "Cannot use G53 incremental"
        fail(g53->column, "G53 in incremental distance mode (G91), expected G90 first (G53 moves to machine "
                          "coordinates, which are absolute)");
    }
    if (has_g(530) && mode != mode_rapid && mode != mode_line) {
        fail(1, "G53 without G0 or G1, expected G53 G0 or G53 G1");
    }

    // Lines that are never part of a pass.
    if (mode == mode_none || mode == mode_cancel || axes_consumed) {
        if (in_nurbs_ && (state_changed || word('F'))) {
            fail(1, "non-motion words inside a G5.2 NURBS block, expected X Y P control points or G5.3");
        }
        if (has_g(280) || has_g(300)) {
            // G28/G30 go to a stored position: the axes named (all when none) become unknown.
            for (int a = 0; a < 3; ++a) {
                if (!axis_words || word(static_cast<char>('X' + a))) unknown_since_[static_cast<std::size_t>(a)] = line_number_;
            }
            g5_mirror_.reset();
        }
        if (has_g(920)) {  // G92: the axes named are where it says, whatever the offset was
            for (int a = 0; a < 3; ++a) {
                const Word* v = word(static_cast<char>('X' + a));
                if (!v) continue;
                pos_[a] = v->value * scale();
                unknown_since_[static_cast<std::size_t>(a)] = v->runtime ? line_number_ : 0;
            }
        }
        if (has_g(100)) settle_g10(w);
        ended_ = program_end;
        close_run();
        verbatim(text);
        return;
    }
    if (is_copied_motion(mode)) {
        copied_motion(mode, motion_code == mode, w);
        ended_ = program_end;
        close_run();
        verbatim(text);
        return;
    }

    const int column = motion_word != nullptr ? motion_word->column : line.words.front().column;
    const std::string name = g_name(mode);
    // RS274NGC has no use for these words beside G0/G1 (it stops: "I word
    // with no G2 or G3 to use it"). Kept, they would become a line of their
    // own in a rewrite, splitting the pass where it did not split (fuzzing).
    if (mode == mode_rapid || mode == mode_line) {
        const bool other_codes = !g_codes.empty() || word('M') != nullptr;
        for (const Word& x : line.words) {
            const char l = x.letter;
            const bool never_used = l == 'I' || l == 'J' || l == 'K';
            const bool unused = (l == 'P' || l == 'Q' || l == 'R') && !other_codes;
            if (never_used || unused) {
                fail(x.column, fmt::format("{} word with {}, expected it only with G2, G3, G5, G5.1 or a G-code "
                                           "that takes it", l, name));
            }
        }
    }
    const double s = scale();
    bool stop_code = false;  // M0 M1 M2 M30 M60 run after the motion of their line
    for (const Word& x : line.words) {
        if (x.letter != 'M') continue;
        const int c = code_times_ten(x.value);
        stop_code = stop_code || c == 0 || c == 10 || c == 20 || c == 300 || c == 600;
    }
    const bool verbatim_move = line.block_delete || has_g(530) || stop_code;
    if ((mode == mode_nurbs || mode == mode_nurbs_end) && verbatim_move && !in_nurbs_) {
        fail(column, fmt::format("unsupported {} on a line with '/', G53 or a stop M-code, expected a plain NURBS "
                                 "block", name));
    }

    // The words a pass takes from the line; the others form the rest line.
    const auto motion_letters = [&](char l) {
        switch (mode) {
            case mode_cw: case mode_ccw: return l == 'I' || l == 'J' || l == 'K' || l == 'R' || l == 'P';
            case mode_cubic: return l == 'I' || l == 'J' || l == 'P' || l == 'Q';
            case mode_quadratic: return l == 'I' || l == 'J';
            case mode_nurbs: return l == 'P' || l == 'L';
            default: return false;
        }
    };
    std::vector<const Word*>& removed = removed_;
    removed.clear();
    bool pure = g_codes.empty();
    for (const Word& x : line.words) {
        const char l = x.letter;
        if (&x == motion_word || l == 'X' || l == 'Y' || l == 'Z' || l == 'F' || motion_letters(l)) {
            removed.push_back(&x);
        } else if (l != 'N') {
            pure = false;
        }
    }
    if (!line.assignments.empty()) pure = false;
    const bool feed_word = word('F') != nullptr;
    if (feed_word && run_.open && !run_.pieces.empty() && feed_before != feed_) pure = false;
    // The words of a pass's first line that the pass does not take (M8 on
    // `G1 X1 F100 M8`) go out before the pass when it is rewritten: held as
    // its lead-in, so that a pass copied as it was keeps its line whole.
    const auto begin_pass_line = [&](bool lead_in) {
        if (!pure) {
            line_whole_ = false;
            close_run();
            std::string rest = rest_of_line(text, line, removed);
            if (lead_in) {
                lead_in_ = std::move(rest);
            } else if (!rest.empty()) {
                verbatim(rest);
            }
        }
    };

    if (mode == mode_nurbs) {
        if (plane_ != 170) fail(column, fmt::format("unsupported G5.2 in plane {}, expected G17", g_name(plane_)));
        if (word('Z')) fail(word('Z')->column, "Z word in a G5.2 NURBS block, expected X Y P control points");
        const Word* p = word('P');
        bool block_runtime = false;
        for (const Word& x : line.words) block_runtime = block_runtime || x.runtime;
        if (!in_nurbs_) {
            require_feed(column);
            std::string own;  // the block's first line without the words it does not take
            for (const Word* r : removed) {
                if (!own.empty()) own.push_back(' ');
                own.append(text.substr(r->begin, r->end - r->begin));
            }
            nurbs_lines_.assign(1, pure ? std::string(text) : own);
            nurbs_copied_ = unknown_since_ != std::array<int, 3>{0, 0, 0} || compensation_ || inverse_time_ ||
                            feed_runtime_;
            begin_pass_line(false);
            in_nurbs_ = true;
            nurbs_line_ = line_number_;
            nurbs_column_ = column;
            nurbs_order_ = 3;
            nurbs_feed_word_ = feed_word;
            nurbs_base_ = pos_;
            nurbs_points_.assign(1, pos_);
            // A weighted (rational) block is copied: a polynomial spline does not hold it exactly.
            if (!word('X') && !word('Y') && p != nullptr && std::abs(p->value - 1.0) > 1e-12) nurbs_copied_ = true;
        } else {
            nurbs_lines_.emplace_back(text);
        }
        nurbs_copied_ = nurbs_copied_ || block_runtime;
        if (const Word* l = word('L')) {
            const long order = std::lround(l->value);
            if (std::abs(l->value - static_cast<double>(order)) > 1e-9 || order > max_degree + 1) {
                fail(l->column, fmt::format("NURBS order L{}, expected a whole number up to {} (degree {})", l->value,
                                            max_degree + 1, max_degree));
            }
            if (order > 3) nurbs_order_ = static_cast<int>(order);
        }
        if (word('X') || word('Y')) {
            if (!word('X') || !word('Y')) {
                fail(column, fmt::format("NURBS control point with only {}, expected both X and Y",
                                         word('X') ? 'X' : 'Y'));
            }
            if (p == nullptr) fail(column, "missing weight P of a NURBS control point, expected P1");
            if (p->value <= 0.0) fail(p->column, fmt::format("NURBS weight P{}, expected a weight > 0", p->value));
            if (std::abs(p->value - 1.0) > 1e-12) nurbs_copied_ = true;
            // LinuxCNC updates the current point only at G5.3: in G91 every
            // control point is relative to the start of the block.
            Vec3 point = nurbs_base_;
            point.x() = word('X')->value * s + (incremental_ ? nurbs_base_.x() : 0.0);
            point.y() = word('Y')->value * s + (incremental_ ? nurbs_base_.y() : 0.0);
            nurbs_points_.push_back(point);
        }
        motion_ = mode_nurbs;
        return;
    }
    if (mode == mode_nurbs_end) {
        if (!in_nurbs_) fail(column, "G5.3 without a G5.2 block, expected G5.2 control points before G5.3");
        const std::size_t count = nurbs_points_.size();
        const auto order = static_cast<std::size_t>(nurbs_order_);
        if (count < order) {
            fail(column, fmt::format("NURBS block with {} control points, expected at least the order L = {}", count,
                                     order));
        }
        // LinuxCNC's knot_vector_creator (nurbs_additional_functions.cc):
        // uniform clamped knots 0 (k times), 1 .. n-k+1, n-k+2 (k times),
        // n = count - 1, k = order.
        const std::size_t n = count - 1;
        std::vector<double> knots;
        for (std::size_t i = 0; i <= n + order; ++i) {
            knots.push_back(i < order ? 0.0 : i <= n ? static_cast<double>(i - order + 1)
                                                     : static_cast<double>(n - order + 2));
        }
        const BSpline block(nurbs_order_ - 1, std::move(knots), nurbs_points_, 3);
        in_nurbs_ = false;
        motion_ = mode_none;
        g5_mirror_.reset();
        pos_ = block.back();
        if (nurbs_copied_) {
            copied("G5.2 blocks with weights, or values known only when the program runs");
            if (unknown_since_ == std::array<int, 3>{0, 0, 0}) {
                feed::Move m = motion(feed::MoveKind::spline, block.front(), block.back());
                m.control_points = nurbs_points_;
                m.degree = nurbs_order_ - 1;
                move(std::move(m));
            }
            if (!incremental_) unknown_since_[0] = unknown_since_[1] = 0;
            close_run();
            for (const std::string& l : nurbs_lines_) verbatim(l);
            verbatim(text);
            nurbs_lines_.clear();
            ended_ = program_end;
            return;
        }
        feed::Move m = motion(feed::MoveKind::spline, block.front(), block.back());
        m.control_points = nurbs_points_;
        m.degree = nurbs_order_ - 1;
        move(std::move(m));
        add_parts(cut_at_corners(block, options_.break_angle_deg), nurbs_feed_word_,
                  static_cast<std::size_t>(nurbs_line_));
        run_.state.motion_after = mode_none;
        ended_ = program_end;
        return;
    }

    const Vec3 start = pos_;
    const Vec3 end = target(w);
    // Axes programmed absolutely are known from now on; in G91 an unknown axis stays unknown.
    const auto update_known = [&] {
        for (int a = 0; a < 3; ++a) {
            if (word(static_cast<char>('X' + a)) && !incremental_) unknown_since_[static_cast<std::size_t>(a)] = 0;
            if (has_g(530) && word(static_cast<char>('X' + a))) unknown_since_[static_cast<std::size_t>(a)] = line_number_;
        }
    };
    motion_ = mode;
    const bool start_known = unknown_since_ == std::array<int, 3>{0, 0, 0};
    bool runtime_words = false;
    for (const Word& x : line.words) runtime_words = runtime_words || (x.runtime && x.letter != 'F');
    // Moves that are copied, never smoothed: under cutter compensation or
    // inverse-time feed, with rotary or extra axes, with values or a start
    // known only when the program runs.
    const bool copy_move = compensation_ || inverse_time_ || extra_axes || runtime_words || feed_runtime_ || !start_known;
    if (copy_move && mode != mode_rapid && !verbatim_move) {
        copied(compensation_ ? "moves under cutter compensation (G41/G42)"
               : inverse_time_ ? "moves in inverse-time feed (G93)"
               : extra_axes ? "moves with rotary or extra axes (A B C U V W)"
               : (runtime_words || feed_runtime_) ? "moves with values known only when the program runs (probe "
                                                    "results, tool data)"
                                                  : "moves from a position not known here (after G28, G30, G53, an "
                                                    "offset change or a probe)");
    }
    if (mode == mode_rapid || verbatim_move || copy_move) {
        // A copied line in the modal G2, G3 or G5 of the pass before it: that
        // pass must keep its own last motion word.
        if (motion_word == nullptr && mode != mode_rapid && mode != mode_line && run_.open)
            run_.keep_reason = fmt::format("kept: line {} after it relies on its modal {}", line_number_, g_name(mode));
        if (mode != mode_rapid && !verbatim_move && !inverse_time_ && !feed_runtime_) require_feed(column);
        // A G53 move goes to machine coordinates: where that is is not known here.
        if (start_known && !has_g(530) && !runtime_words && !extra_axes) {
            if ((mode == mode_cw || mode == mode_ccw) && !verbatim_move) {
                const Piece arc = arc_piece(mode, w, end, column);
                feed::Move m = motion(feed::MoveKind::arc, start, end);
                m.center = arc.arc_center;
                m.axis = arc.arc_axis;
                m.sweep = std::abs(arc.arc_geometry->sweep);
                move(std::move(m));
            } else {
                move(motion(mode == mode_rapid ? feed::MoveKind::rapid : feed::MoveKind::line, start, end));
            }
        }
        update_known();
        for (int a = 0; a < 3; ++a) {
            const Word* v = word(static_cast<char>('X' + a));
            if (v && v->runtime) unknown_since_[static_cast<std::size_t>(a)] = line_number_;
        }
        g5_mirror_.reset();
        if (mode == mode_cubic && word('P') && word('Q')) g5_mirror_ = Vec3(-word('P')->value * s, -word('Q')->value * s, 0);
        pos_ = end;
        ended_ = program_end;
        close_run();
        verbatim(text);
        return;
    }
    require_feed(column);
    const bool xy_moves = std::hypot(end.x() - start.x(), end.y() - start.y()) >= tol::same_point;
    const bool z_moves = std::abs(end.z() - start.z()) >= tol::same_point;
    if (mode == mode_line && !xy_moves) {
        if (start_known) move(motion(feed::MoveKind::line, start, end));  // a zero-length one too, as rs274
        update_known();
        g5_mirror_.reset();
        pos_ = end;
        if (!z_moves && pure && !feed_word) {
            hold(text);  // zero-length move
        } else {
            close_run();
            verbatim(text);
        }
        return;
    }

    Piece piece;
    piece.start = start;
    piece.end = end;
    std::optional<Vec3> mirror;
    if (mode == mode_line) {
        piece.is_line = true;
    } else if (mode == mode_cw || mode == mode_ccw) {
        piece = arc_piece(mode, w, end, column);
    } else {
        if (plane_ != 170) {
            fail(column, fmt::format("unsupported {} in plane {} (splines outside the XY plane), expected G17", name,
                                     g_name(plane_)));
        }
        if (word('Z')) {
            fail(word('Z')->column, fmt::format("Z word with {}, expected X Y only (LinuxCNC splines do not move Z)",
                                                name));
        }
        const bool i = word('I') != nullptr;
        const bool j = word('J') != nullptr;
        if (i != j) fail(column, fmt::format("{} with only {}, expected both I and J", name, i ? 'I' : 'J'));
        Vec3 c1;
        if (i) {
            c1 = start + Vec3(word('I')->value * s, word('J')->value * s, 0.0);
        } else if (mode == mode_cubic && g5_mirror_) {
            c1 = start + *g5_mirror_;  // mirror of the previous G5's second control point
        } else if (mode == mode_cubic) {
            fail(column, "missing I and J of G5 not right after another G5, expected G5 X Y I J P Q (I J: first "
                         "control point offset from the start)");
        } else {
            fail(column, "missing I and J of G5.1, expected G5.1 X Y I J (control point offset from the start)");
        }
        Bezier bezier;
        if (mode == mode_cubic) {
            if (!word('P') || !word('Q')) {
                fail(column, fmt::format("missing {} of G5, expected G5 X Y I J P Q (P Q: second control point "
                                         "offset from the end)", !word('P') && !word('Q') ? "P and Q" : !word('P') ? "P" : "Q"));
            }
            const Vec3 pq(word('P')->value * s, word('Q')->value * s, 0.0);
            bezier.points = {start, c1, end + pq, end};
            mirror = -pq;
        } else {
            bezier.points = {start, c1, end};
        }
        piece.is_line = false;
        piece.spline = from_bezier(std::span<const Bezier>(&bezier, 1), 3);
    }
    if (piece.is_line) {
        move(motion(feed::MoveKind::line, start, end));
    } else if (piece.arc_geometry) {
        const Arc& a = *piece.arc_geometry;
        feed::Move m = motion(feed::MoveKind::arc, start, end);
        m.center = piece.arc_center;
        m.axis = piece.arc_axis;
        m.sweep = std::abs(a.sweep);
        move(std::move(m));
    } else {
        feed::Move m = motion(feed::MoveKind::spline, start, end);
        m.control_points = piece.spline->control_points();
        m.degree = piece.spline->degree();
        move(std::move(m));
    }
    update_known();
    g5_mirror_ = mirror;
    pos_ = end;
    if (!piece.is_line) {
        double reach = 0.0;
        for (const Vec3& p : piece.spline->control_points()) reach = std::max(reach, (p - start).norm());
        if (reach < tol::same_point) {
            if (pure && !feed_word) {
                hold(text);
            } else {
                close_run();
                verbatim(text);
            }
            return;
        }
    }
    begin_pass_line(true);
    add_piece(std::move(piece), feed_word, static_cast<std::size_t>(line_number_));
    run_.state.motion_after = motion_;
    ended_ = program_end;
}

GcodeLineReader::GcodeLineReader(const std::string& file_name, const ReadOptions& options,
                                 std::function<void(GcodeItem&&)> emit)
    : reader_(std::make_unique<Reader>(file_name, options, std::move(emit))) {}

GcodeLineReader::~GcodeLineReader() = default;

void GcodeLineReader::line(std::string_view text) { reader_->line(text); }
void GcodeLineReader::finish() { reader_->finish(); }
std::string GcodeLineReader::units() const { return reader_->units(); }

namespace {

// Appends items to a whole program.
std::function<void(GcodeItem&&)> collect_into(Program& program) {
    return [&program](GcodeItem&& item) {
        if (auto* v = std::get_if<VerbatimLine>(&item)) {
            program.items.emplace_back(std::move(*v));
        } else if (auto* b = std::get_if<ExpansionBegin>(&item)) {
            program.items.emplace_back(std::move(*b));
        } else if (std::holds_alternative<ExpansionEnd>(item)) {
            program.items.emplace_back(ExpansionEnd{});
        } else {
            program.items.emplace_back(PassRef{program.passes.size()});
            program.passes.push_back(std::move(std::get<Pass>(item)));
        }
    };
}

}  // namespace

Program read_gcode(std::string_view text, const std::string& file_name, const ReadOptions& options) {
    Program program;
    GcodeLineReader reader(file_name, options, collect_into(program));
    detail::for_each_line(text, [&](std::string_view line) { reader.line(line); });
    reader.finish();
    program.units = reader.units();
    return program;
}

void read_gcode(std::istream& in, const std::string& file_name, const ReadOptions& options,
                const std::function<void(GcodeItem&&)>& emit, const std::function<void(std::size_t)>& bytes_read,
                std::size_t chunk_bytes) {
    GcodeLineReader reader(file_name, options, emit);
    // A line is assembled in `line` only when it straddles two chunks; a
    // line longer than the limit is refused before it is all in memory.
    const std::size_t chunk = std::max<std::size_t>(chunk_bytes, 1);
    std::vector<char> buffer(chunk);
    std::string line;
    std::size_t total = 0;  // bytes before the current chunk
    const std::size_t limit = options.max_line_length + 1;  // + '\r'
    while (in) {
        in.read(buffer.data(), static_cast<std::streamsize>(chunk));
        const auto got = static_cast<std::size_t>(in.gcount());
        if (got == 0) break;
        std::string_view data(buffer.data(), got);
        std::size_t begin = 0;
        while (begin < data.size()) {
            const std::size_t end = data.find('\n', begin);
            if (end == std::string_view::npos) {
                line.append(data.substr(begin));
                if (line.size() > limit) reader.line(line);  // throws: too long
                break;
            }
            if (line.empty()) {
                reader.line(data.substr(begin, end - begin));
            } else {
                line.append(data.substr(begin, end - begin));
                reader.line(line);
                line.clear();
            }
            begin = end + 1;
            if (bytes_read) bytes_read(total + begin);
        }
        total += got;
    }
    if (in.bad()) throw IoError(file_name, "reading failed");
    if (!line.empty()) {
        reader.line(line);
        if (bytes_read) bytes_read(total);
    }
    reader.finish();
}

}  // namespace tpsmooth::io
