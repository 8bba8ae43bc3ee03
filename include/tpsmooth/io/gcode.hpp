#pragma once
// G-code, the LinuxCNC / RS274NGC dialect: reader (program -> passes and
// verbatim lines) and writer (G5 cubic segments, G5.2 NURBS or G1 polylines),
// both whole-program and streaming (one item at a time, in program order).

#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io {

// `file_name` is used in error messages only. Throws ParseError.
Program read_gcode(std::string_view text, const std::string& file_name, const ReadOptions& options = {});

// One item of a program as the reader completes it: a verbatim line, a
// whole pass (emitted when the line after its last move has been read), or
// the edges of what O-word control flow runs (program.hpp).
using GcodeItem = std::variant<VerbatimLine, Pass, ExpansionBegin, ExpansionEnd>;

// The reader, one line at a time (without the '\n'): `emit` gets every item
// in program order as soon as it is complete, so that memory is the current
// pass, not the program. Throws ParseError.
class GcodeLineReader {
public:
    GcodeLineReader(const std::string& file_name, const ReadOptions& options, std::function<void(GcodeItem&&)> emit);
    ~GcodeLineReader();
    GcodeLineReader(const GcodeLineReader&) = delete;
    GcodeLineReader& operator=(const GcodeLineReader&) = delete;

    void line(std::string_view text);
    // End of input: emits the last pass and the lines after it.
    void finish();
    // "inch" when the program's first units word was G20, else "mm".
    std::string units() const;

    class Reader;

private:
    std::unique_ptr<Reader> reader_;
};

// Streams `in` through a GcodeLineReader in chunks of `chunk_bytes`;
// `bytes_read` (optional) is told the bytes consumed so far after every
// line (an item emitted while line L is read ends at most where the last
// call before it said). A line longer than options.max_line_length is refused before it is
// all in memory. Throws ParseError, IoError.
void read_gcode(std::istream& in, const std::string& file_name, const ReadOptions& options,
                const std::function<void(GcodeItem&&)>& emit,
                const std::function<void(std::size_t)>& bytes_read = {}, std::size_t chunk_bytes = 1 << 20);

// The moves the writer gives the controller for `path` written as `pass`
// (its feed and units, options' style, chord and blend: in G64 P<blend> Q0,
// or in the program's own mode when blend is 0), for the controller time
// model (feed/linuxcnc.hpp).
std::vector<feed::Move> written_moves(const BSpline& path, const Pass& pass, const WriteOptions& options);

// The length up to which the writer merges the G1 moves of `pass` (WriteOptions::servo_period), mm.
double min_g1_move(const Pass& pass, const WriteOptions& options);

// Writes a whole program (verbatim lines in place, passes as motion).
void write_gcode(std::ostream& out, const Program& program, const WriteOptions& options = {});

// The writer of a program read from G-code, one item at a time in program
// order; the output is the same as write_gcode's. Lines after a pass that
// might rely on its motion mode are held until a line decides it.
class GcodeItemWriter {
public:
    GcodeItemWriter(std::ostream& out, const WriteOptions& options);
    void verbatim(const std::string& text, CopiedRole role = CopiedRole::other);
    void pass(const Pass& pass);
    // What control flow runs: its source copied, or, when a pass inside it
    // is rewritten, the lines as they run (each value computed).
    void expansion_begin(const ExpansionBegin& begin);
    void expansion_end();
    // End of the program: writes what is held. Throws Error when the stream failed.
    void finish();

private:
    // Writes the held lines; returns the motion word the next line needs written into it (G2, G3, G5, G5.1), if any.
    std::string settle(bool modal_needed);
    void restore_path_mode();
    // A copied line written: after the program's own mode is restored
    // unless `keep_mode`; `blend` (G64 P p Q0) written right before it.
    void copy_line(const std::string& text, bool keep_mode, const std::optional<feed::BlendTolerance>& blend,
                   const GcodeState& state, bool inert = false);
    // The held lead written as copied lines, in `blend` (its first line
    // after G64 P Q0) where given, else in the program's own mode.
    void write_lead(const std::optional<feed::BlendTolerance>& blend, const GcodeState& state);
    // The held lead written, in the wrap of the pass before where that leads
    // out of it wider than the program's own mode.
    void flush_lead();
    // `G64 P<p> Q<q>` (mm) for the next pass (unless in force), the pass's own mode to write back after.
    void use_blend(double p, double q, const GcodeState& state);
    // `G4 P0` where the copied feed move before a pass, not run in its wrap,
    // would blend into it without bound (plain G64).
    void stop_before(const GcodeState& state);
    // A copied G5 without I J with the input's first-control-point offset
    // written in, where a rewritten pass since changed what LinuxCNC takes
    // instead (cycle_i, cycle_j: -P -Q of the last G5 run).
    std::string with_g5_offset(const std::string& text);
    std::unique_ptr<std::streambuf> crlf_buffer_;  // options.crlf: '\n' written as "\r\n"
    std::unique_ptr<std::ostream> crlf_stream_;
    std::ostream* out_;
    std::ostream* real_out_;
    WriteOptions options_;
    std::optional<ExpansionBegin> expansion_;  // inside one: written to expanded_ first
    std::ostringstream expanded_;
    bool expansion_rewritten_ = false;
    std::optional<int> restore_;      // the input's motion mode (G code x 10) a held line may need written back
    std::vector<std::string> held_;   // lines after the pass, not yet decided
    bool after_pass_ = false;         // only absorbed lines since the last pass
    bool after_copy_ = false;         // the last pass was written as its own lines
    std::optional<std::string> path_mode_set_;      // the G64 P Q0 written for the passes, in force
    std::optional<std::string> path_mode_restore_;  // the program's own mode, to write back
    // A copied feed move and the inert lines after it, held until the next
    // item tells whether a pass runs it in its wrap.
    std::vector<std::string> lead_;
    // The wrap of the pass just written, where wider than the program's own
    // mode, with the pass's state: a feed move leading out of it runs in it.
    std::optional<feed::BlendTolerance> lead_out_;
    GcodeState lead_out_state_;
    // A rewritten pass left the output's G5 offset unlike the input's, which is this.
    bool g5_diverged_ = false;
    std::optional<std::array<double, 2>> g5_input_offset_;
    // Where the last rewritten pass ended as written, exactly, when nothing was written since.
    std::optional<Vec3> written_end_;
};

}  // namespace tpsmooth::io
