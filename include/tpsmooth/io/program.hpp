#pragma once
// The program model every reader produces and every writer consumes: the
// feed passes of a tool path as B-splines, and, for G-code, every other line
// in its original place.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/feed/move.hpp"

namespace tpsmooth::io {

// The modal G-code state in force at a pass, so that a writer can emit the
// pass and restore the state the following verbatim lines rely on.
struct GcodeState {
    bool inch = false;         // G20 active (coordinates in the file are inches)
    bool incremental = false;  // G91 active
    int plane = 170;           // G17 (170), G18 (180) or G19 (190) active: G5 needs G17
    int motion_after = 1;      // motion mode the source had after the pass, G code x 10 (0, 10, 20, 30, 50...)
    std::optional<double> feed;  // F in force, in program units per minute
    Vec3 start_position = Vec3::Zero();  // absolute position before the pass, mm
    bool feed_word_in_pass = false;  // the pass's first move carried an F word
    // The move before the pass moved at feed on a line copied as it was (a
    // plunge): LinuxCNC may blend it into the pass's first move as far as
    // that line's own mode lets it (without bound in plain G64).
    bool follows_copied_feed = false;
    // Path-control mode in force (G64 P Q in program units; p, q < 0: not
    // given), restored after a rewritten pass that changes it.
    feed::PathMode path_mode = feed::PathMode::blend;
    double blend_p = -1.0;
    double blend_q = -1.0;
    // Where a G5 without I J after the pass puts its first control point
    // (LinuxCNC's cycle_i, cycle_j: -P -Q of the last G5, program units;
    // std::nullopt: known only when the program runs), and whether a G5 of
    // the pass set it: a G5 copied after the pass relies on it.
    std::optional<std::array<double, 2>> g5_offset_after = std::array<double, 2>{0.0, 0.0};
    bool sets_g5_offset = false;
};

// One maximal run of feed moves, held exactly (G5, or within documented
// tolerances: G1 interpolation, arcs) as a B-spline in millimetres.
struct Pass {
    explicit Pass(BSpline p, std::size_t line = 0) : path(std::move(p)), source_line(line) {}

    BSpline path;
    std::size_t source_line = 0;  // first input line of the pass, 1-based (0: none)
    std::size_t source_line_end = 0;  // last input line of the pass
    GcodeState gcode;             // meaningful only for passes read from G-code
    // The path as programmed, on the same parameters as `path`: G1 runs as
    // degree-1 polylines (bspline/interpolate.hpp polyline()), arcs and G5 as
    // in `path`. Set by the G-code reader when the pass has G1 moves (`path`
    // interpolates them); std::nullopt means `path` is the programmed path.
    std::optional<BSpline> programmed;
    // Proven bound of the distance from `programmed` (or `path`) to the
    // programmed geometry itself: arcs held as cubics (tol::arc_to_cubic), mm.
    double programmed_error = 0.0;
    // The pass's moves as the controller receives them (feed/linuxcnc.hpp).
    std::vector<feed::Move> moves;
    // The pass's own input lines, comments inside it included, when every
    // one of them belongs to it alone (empty otherwise): what a pass kept as
    // it was is written back as.
    std::vector<std::string> source_lines;
    bool write_source = false;  // write source_lines instead of `path`
    // Drawn as G2/G3 arcs (where `path` lies in a plane) whatever the
    // writer's style: the controller model runs them faster than its G1.
    bool draw_arcs = false;
    // Drawn within this chord (mm) instead of WriteOptions::chord.
    std::optional<double> draw_chord;
    // What the first input line holds besides the pass's own words (`M8` of
    // `G1 X1 F100 M8`): a line of its own before the pass when it is rewritten;
    // inside source_lines otherwise.
    std::optional<std::string> lead_in;
    // Lines inside the pass that are not moves (comments, blank lines, a
    // move line's own comment), each with the parameter on `path` of the
    // programmed point it followed: a rewritten pass writes each after its
    // first move that reaches that parameter.
    struct InnerLine {
        double t = 0.0;
        std::string text;
    };
    std::vector<InnerLine> inner_lines;
    // Why the pass must be written as programmed, if it must: the line after
    // it relies on its motion mode (G2, G3, G5...), which a rewrite changes.
    std::optional<std::string> keep_reason;
    // With write_source: the blend and merge tolerances to run the copied
    // lines with (G64 P Q around them), where the program's own mode would
    // take them out of the band or runs slower; std::nullopt: its own mode.
    std::optional<feed::BlendTolerance> source_blend;
    // Made by tpsmooth, not read: the arcs that round the corner between the
    // passes around it (smooth/corner_rounding.hpp), written as its
    // source_lines and never smoothed.
    bool corner = false;
    // Its last leg was cut short for such an arc after it: its own lines no
    // longer all run as they did, even when it is kept.
    bool cut_short = false;
};

// What a copied line is to a rewritten pass beside it: the writer runs a
// straight feed move that leads into or out of a pass in the pass's G64 P Q
// (LinuxCNC blends a joint by the tolerances of the moves on both sides).
enum class CopiedRole {
    other,
    feed_move,  // a straight feed move along Z copied as written: a plunge, a retract
    inert,      // moves nothing and sets nothing: a comment, a zero-length move
};

// A line outside the passes (header, comments, tool changes, rapids, ...),
// copied through unchanged.
struct VerbatimLine {
    std::string text;
    CopiedRole role = CopiedRole::other;
};

// Lines run by O-word control flow (a subroutine call, a loop, a branch):
// `source` is what the program says; the items up to the matching
// ExpansionEnd are what LinuxCNC runs, line after line, with every value
// computed. A writer copies `source` unless a pass inside is rewritten.
struct ExpansionBegin {
    std::vector<std::string> source;
    std::size_t first_line = 0;  // 1-based lines of `source` in the input
    std::size_t last_line = 0;
};
struct ExpansionEnd {};

// A reference to passes[index] at this place of the program.
struct PassRef {
    std::size_t index;
};

struct Program {
    std::vector<Pass> passes;
    // For programs read from G-code: the order of lines and passes. Empty for
    // formats that hold only paths (JSON, CSV, DXF): writers then make their
    // own header and footer.
    std::vector<std::variant<VerbatimLine, PassRef, ExpansionBegin, ExpansionEnd>> items;
    std::string units = "mm";  // units of the source file ("mm" or "inch"); paths are always mm
};

}  // namespace tpsmooth::io
