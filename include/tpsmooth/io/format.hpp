#pragma once
// File format selection and the read/write entry points of every format.
// Readers throw ParseError (FILE:LINE:COL) or IoError; writers write a
// temporary file in the target folder and rename it when complete.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "tpsmooth/feed/move.hpp"
#include "tpsmooth/io/program.hpp"

namespace tpsmooth::io {

enum class Format { json, csv, gcode, dxf };

// Options that change how a file becomes passes.
struct ReadOptions {
    double break_angle_deg = 30.0;  // G-code: split a pass at sharper corners
    // G-code: longer lines are an error (LinuxCNC itself reads at most 255
    // characters), so that a huge line fails cleanly instead of filling memory.
    std::size_t max_line_length = 65536;
    // G-code: a pass with more moves is an error (0: no limit); the bound
    // that keeps one pass's smoothing within a memory budget.
    std::size_t max_pass_moves = 0;
    // G-code: the most lines O-word control flow may run in one block (a
    // loop that never ends is an error at its line, not a hang).
    std::size_t max_expanded_lines = 10'000'000;
    // G-code: called with every motion, dwell and planner stop of the program,
    // in program order, as the controller receives them (feed/linuxcnc.hpp).
    std::function<void(const feed::Move&)> on_move = {};
    // G-code: called with every move copied as programmed, never smoothed,
    // and why (cutter compensation, a canned cycle, probing, ...).
    std::function<void(std::size_t line, const std::string& why)> on_copied = {};
};

// How G-code is written.
enum class GcodeStyle {
    automatic,  // the form LinuxCNC 2.9's planner runs fastest (measured): G1 polylines
    g1,         // G1 polylines everywhere
    g5,         // G5 for XY passes (cubic; other degrees G5.2), G1 for 3-D passes
    g5_2,       // G5.2 NURBS blocks for XY passes
    arcs,       // G2/G3 arcs and G1 lines in a pass's plane (tangent biarcs within `chord`); helices
                // and lines in space for a pass in no plane
};

struct WriteOptions {
    GcodeStyle gcode_style = GcodeStyle::automatic;
    bool crlf = false;  // G-code: lines end with CR LF (as the program read had them)
    double chord = 0.001;  // mm: largest distance of a G1 polyline or arc drawing from its spline, >= min_chord
    // mm: a rewritten pass is wrapped in `G64 P<blend> Q0` (the controller
    // blends its joints within it and merges none of its moves), the
    // program's own path-control mode restored after it; 0: not wrapped.
    double blend = 0.0;
    // s: G1 moves of a rewritten pass are merged (within the chord) until
    // each is long enough for the controller to run at the pass's feed in
    // 1.05 servo periods (LinuxCNC caps a move at its length / 1.02 periods);
    // 0: one or more moves per Bezier segment, none merged.
    double servo_period = 0.0;
};

// The finest chord a G1 polyline is written to (mm): 1 nm, the scale below
// which the writer stops halving a piece for its corners. The lines grow as
// 1 / sqrt(chord) (a 3-D raster at 1e-9 mm: 153 109 lines where 0.001 mm
// needs 185), so a finer chord only multiplies them, without bound as the
// chord goes to 0.
inline constexpr double min_chord = 1e-6;

// Format from a name ("json", "csv", "gcode", "ngc", "nc", "tap", "dxf"...);
// std::nullopt when unknown.
std::optional<Format> format_from_name(const std::string& name);
// Format from the file extension, or from `override_name` when given.
// Throws InvalidArgument naming the extension and the known ones.
// `override_option` names, in the message, the option that gives the format instead.
Format format_for(const std::string& path, const std::optional<std::string>& override_name = {},
                  std::string_view override_option = "--format");
std::string format_name(Format f);

Program read_program(const std::string& path, Format format, const ReadOptions& options = {});
// Writes atomically. Throws IoError; never touches `path` when it fails.
void write_program(const std::string& path, const Program& program, Format format,
                   const WriteOptions& options = {});

}  // namespace tpsmooth::io
