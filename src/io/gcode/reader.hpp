#pragma once
// The G-code reader's state and its parts (internal to io): LinuxCNC /
// RS274NGC program -> passes (B-splines, mm) and verbatim lines. Its
// methods: reader_flow.cpp (lines, parameters, O-word control flow),
// reader_line.cpp (one line's words and modal state), reader_motion.cpp
// (moves, arcs, offsets, passes); pieces.cpp the geometry of pieces. The
// writer is in gcode_writer.cpp.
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
#include "io/g1_drawing.hpp"
#include "io/gcode/codes.hpp"
#include "io/gcode/lexer.hpp"
#include "io/text_position.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io::detail {

inline constexpr double mm_per_inch = 25.4;

// Motion modes, G number times ten.
inline constexpr int mode_none = -1;
inline constexpr int mode_rapid = 0;
inline constexpr int mode_line = 10;
inline constexpr int mode_cw = 20;
inline constexpr int mode_ccw = 30;
inline constexpr int mode_cubic = 50;
inline constexpr int mode_quadratic = 51;
inline constexpr int mode_nurbs = 52;
inline constexpr int mode_nurbs_end = 53;
inline constexpr int mode_cancel = 800;

// Canned cycles (G73 G74 G76 G81-G89), probing (G38.2-G38.5) and
// spindle-synchronized motion (G33, G33.1): copied, their end tracked.
inline bool is_cycle(int c) { return c == 730 || c == 740 || (c >= 810 && c <= 890 && c % 10 == 0); }
inline bool is_probe(int c) { return c >= 382 && c <= 385; }
inline bool is_copied_motion(int c) { return is_cycle(c) || is_probe(c) || c == 330 || c == 331 || c == 760; }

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
double turning_angle_deg(const Vec3& a, const Vec3& b);

// Sum of the angles between consecutive nonzero edges of a control polygon,
// degrees: a bound of the curve's own turning.
double polygon_turning_deg(const std::vector<Vec3>& p);

// A G5.2 block cut at its interior corners sharper than break_angle_deg
// (between two Bezier spans, with the directions the writer's G5 moves give
// when read back), spans within tol::same_point of their start skipped.
std::vector<BSpline> cut_at_corners(const BSpline& s, double break_angle_deg);

// A piece as the G1 writer draws it (io/g1_drawing): the directions it
// starts and ends with, none for moves under min_polyline_piece, and the
// parameters inside it where the drawing turns by more than break_angle_deg
// across such moves (a cusp, a hairpin): a pass is cut there.
struct DrawnTurns {
    std::optional<Vec3> start, end;
    std::vector<double> cuts;
};
DrawnTurns drawn_turns(const Piece& piece, double break_angle_deg);

feed::Move motion(feed::MoveKind kind, const Vec3& start, const Vec3& end);

// The first and last control point moved onto `start` and `end` exactly and
// the others by the blend of both corrections (a spiral G2/G3 ends where it
// was programmed).
BSpline pinned_ends(const BSpline& s, const Vec3& start, const Vec3& end);


// An arc plane as RS274NGC orders it: its first, second and normal axis
// (G17: X Y Z, G18: Z X Y, G19: Y Z X, each a rotation of X Y Z, so that
// G2 is clockwise seen from the normal's positive side in all three), the
// offset letters of the first and second axis, and the one it refuses.
struct ArcPlane {
    std::array<int, 3> axis;
    char first, second, refused;
    const char* name;
};

ArcPlane arc_plane(int plane);
// A point in the plane's frame (first, second, normal) and back.
Vec3 to_plane(const ArcPlane& pl, const Vec3& p);
Vec3 from_plane(const ArcPlane& pl, const Vec3& q);

// The line without the characters of `removed` words, spaces collapsed;
// empty when nothing but N numbers and comments would remain.
std::string rest_of_line(std::string_view text, const LexedLine& line, const std::vector<const Word*>& removed);

}  // namespace tpsmooth::io::detail

namespace tpsmooth::io {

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
using detail::mm_per_inch;
using detail::mode_none;
using detail::mode_rapid;
using detail::mode_line;
using detail::mode_cw;
using detail::mode_ccw;
using detail::mode_cubic;
using detail::mode_quadratic;
using detail::mode_nurbs;
using detail::mode_nurbs_end;
using detail::mode_cancel;
using detail::is_cycle;
using detail::is_probe;
using detail::is_copied_motion;
using detail::Piece;
using detail::turning_angle_deg;
using detail::cut_at_corners;
using detail::DrawnTurns;
using detail::drawn_turns;
using detail::motion;
using detail::pinned_ends;
using detail::ArcPlane;
using detail::arc_plane;
using detail::to_plane;
using detail::from_plane;
using detail::rest_of_line;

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
    void verbatim(std::string_view text, CopiedRole role = CopiedRole::other) {
        out(VerbatimLine{std::string(text), role});
    }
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
            verbatim(text, CopiedRole::inert);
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
    // A G5 without I J needs its first control point known here.
    void require_g5_offset(int column) const {
        if (!g5_offset_known_)
            fail(column, "G5 without I J after a G5 or G87 whose offsets are known only when the program runs, "
                         "expected G5 X Y I J P Q");
    }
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
    bool copied_feed_ = false;  // the last motion was a feed move on a line copied as it was

    bool inch_ = false;
    bool incremental_ = false;
    bool arc_absolute_ = false;
    int plane_ = 170;
    int motion_ = mode_none;
    bool g1_after_spline_ = false;  // motion_ is the G1 a G5 or G5.1 left in effect
    std::optional<double> feed_;
    double feed_mm_ = 0.0;    // the same rate in mm/min, as the controller runs it
    int feed_line_ = 0;       // where feed_ was programmed
    int feed_zeroed_by_ = -1;  // G94 or G95 (times ten) when that set feed_ to 0, -1 when an F word did
    Vec3 pos_ = Vec3::Zero();
    std::array<int, 3> unknown_since_{0, 0, 0};  // line that made an axis unknown, 0 = known
    // Where a G5 without I J puts its first control point, from its start:
    // LinuxCNC's cycle_i and cycle_j, in program units as written: -P -Q of
    // the last G5 (whatever moved since), I J of a G87, (0, 0) before both.
    std::array<double, 2> g5_offset_{0.0, 0.0};
    bool g5_offset_known_ = true;   // false after computed P Q or G87 I J
    int g5_offset_line_ = 0;        // the G5 that set it (0: none did)
    int mirror_g5_line_ = 0;        // the line of a G5 without I J being read
    void set_g5_offset(const Word& p, const Word& q) {
        g5_offset_ = {-p.value, -q.value};
        g5_offset_known_ = !p.runtime && !q.runtime;
        g5_offset_line_ = line_number_;
    }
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
    bool line_motion_word_ = false;        // the line being read has a motion word of its own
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
    bool text_before_ = false;     // a line with text came before this one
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
    bool nurbs_whole_ = false;              // every line of the block is its own, whole
    bool whole_block_piece_ = false;        // the piece being added is a whole G5.2 block (nurbs_lines_)
    // Per-line scratch, kept to reuse its storage (no allocation per line).
    LexedLine line_;
    std::vector<std::pair<int, const Word*>> g_codes_;
    std::vector<const Word*> removed_;
};

}  // namespace tpsmooth::io
