// G-code writer (LinuxCNC dialect); the reader is in gcode.cpp.
//
// Decisions:
// - Programs read from G-code (items not empty): items in order, verbatim
//   lines unchanged; a pass is written in the units in force at it (G20:
//   inches), absolute (wrapped in G90 ... G91 when the source was in G91),
//   with its F on the first motion line when its first source move had one,
//   in G17 (wrapped in G17 ... G18/G19 when the source was in another plane).
//   When the output's motion mode differs from the source's after the pass
//   and a following verbatim line relies on the modal G1/G0 (axis words
//   without a motion word), a bare `G1` (or `G0`) restores it: LinuxCNC
//   accepts it as a zero-length move.
// - A pass that follows another with only lines our reader absorbs between
//   them (blank lines, plain comments) is preceded by detail::pass_break_line,
//   so that it reads back as a pass of its own (see gcode_lexer.hpp).
// - Style automatic: G1 polylines (below), the form LinuxCNC 2.9's planner
//   runs fastest: it cuts every G5 into 32 arcs and runs about one segment
//   per servo period (a smoothed contour of 0.3 mm G5 spans ran 6.5x slower
//   than the original G1 program; its G1 drawing ran faster than it).
// - XY passes (BSpline::is_planar()), style g5: degree 1 as G1 (exact),
//   degree 2 as one G5.1 per Bezier segment, degree 3 as one G5 per Bezier
//   segment (explicit I J P Q each time), degree >= 4 as G5.2 NURBS
//   blocks. Style g5_2: G5.2 blocks for degree >= 2. A G5.2 block is the whole
//   spline when its knots are uniform (LinuxCNC builds uniform clamped knots),
//   else one block per Bezier segment (a Bezier is a NURBS with knots 0 and 1):
//   both exact.
// - 3-D passes, or style g1 or automatic: G1 polylines; each Bezier segment is halved
//   until the control points of every piece lie within `chord` of the
//   piece's chord, so by the convex hull property the whole spline is within
//   `chord` of the polyline, and until every edge of the piece's control
//   polygon is within polyline_corner_deg / 2 of its chord. The second rule
//   bounds the polyline's corners (see io/g1_drawing) so that a pass reads back as
//   one pass, its corners below the reader's break angle: where the path
//   bends on a radius under ~0.26 mm the chord rule alone left corners of up
//   to 72 degrees (a 5 um kink at chord 0.001 mm).
// - Numbers: fixed point, trailing zeros trimmed; G1 drawings in the
//   decimals of detail::g1_decimals (their rounding drawn inside the chord),
//   arcs in their own (io/arc_drawing), G5, G5.1 and G5.2 control points on the
//   grid of detail::curve_decimals (within a twentieth of the chord, counted
//   inside R by the smoother; io/curve_rounding), other coordinates, and those
//   of a pass kept as it was, in 10 decimals in mm and 12 in inches (round
//   trips keep the geometry to about 1e-10 mm); F with up to 6 decimals.
// - WriteOptions::blend > 0: a rewritten pass is preceded by `G64 P<blend>
//   Q0` (in the pass's units), so that the controller's corner blending stays
//   within the allowance counted inside R and no moves are merged; the
//   program's own path-control mode is written back before the next line
//   that is not such a pass (or `G64`, LinuxCNC's default, when the program
//   set none).
// - A pass with write_source is its own input lines, as they were (wrapped in
//   `G64 P<source_blend.p> Q<source_blend.q>` when set).
// - Programs without items (JSON, CSV, DXF): header `G21 G90 G17 G94`,
//   default feed F1000 (mm/min, a conservative milling feed; the file holds
//   none), each pass reached by G0 (with a retract to 5 mm above the highest
//   point when any pass leaves z = 0), footer M2.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <ostream>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "io/arc_drawing.hpp"
#include "io/curve_rounding.hpp"
#include "io/g1_drawing.hpp"
#include "io/gcode/lexer.hpp"
#include "io/gcode/parameters.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io {
namespace {

constexpr double mm_per_inch = 25.4;
constexpr double default_feed = 1000.0;   // mm/min, programs without G-code state
constexpr double safe_height = 5.0;       // mm above the highest point of the program
constexpr double start_gap = 1e-6;        // mm: a pass not starting at the current point is reached by G1

constexpr int mode_none = -1;


}  // namespace

double min_g1_move(const Pass& pass, const WriteOptions& options) {
    const double feed = pass.moves.empty() ? 0.0 : pass.moves.front().feed;  // mm/s
    return 1.05 * options.servo_period * feed;
}

namespace {

class PassWriter {
public:
    // round_curves: G5, G5.1 and G5.2 on the grid of detail::curve_decimals
    // (false: a pass kept as it was, in its exact numbers).
    PassWriter(std::ostream& out, bool inch, const WriteOptions& options, double min_move = 0.0,
               bool round_curves = true)
        : out_(out), inch_(inch), options_(options), min_move_(min_move), round_curves_(round_curves) {}

    // A coordinate in the program's units; decimals 0: exact_decimals().
    std::string num(double mm, int decimals = 0) const {
        return detail::format_number(inch_ ? mm / mm_per_inch : mm, decimals > 0 ? decimals : exact_decimals());
    }
    int exact_decimals() const { return inch_ ? 12 : 10; }
    std::string xy(const Vec3& p, int decimals = 0) const {
        return fmt::format("X{} Y{}", num(p.x(), decimals), num(p.y(), decimals));
    }
    std::string xyz(const Vec3& p) const { return fmt::format("X{} Y{} Z{}", num(p.x()), num(p.y()), num(p.z())); }

    // Lines to keep among the moves (Pass::inner_lines), each after the first
    // move that reaches its parameter.
    void keep_inner(const std::vector<Pass::InnerLine>* inner) {
        inner_ = inner;
        next_inner_ = 0;
    }

    // A G5 was written: LinuxCNC's offset for a G5 without I J changed.
    bool wrote_g5() const { return wrote_g5_; }
    // Where the pass's last move ends as written, where that is its own end
    // exactly (G1 and G5 output; std::nullopt for arcs and G5.2).
    const std::optional<Vec3>& exact_end() const { return exact_end_; }

    // The plane the pass's arcs are drawn in (detail::arc_plane); 0: no arcs.
    int arcs_plane(const BSpline& path) const {
        return options_.gcode_style == GcodeStyle::arcs ? detail::arc_plane(path) : 0;
    }

    // The motion of a pass; returns the motion mode the output is left in.
    int write(const BSpline& path, std::optional<double> feed) {
        inner_upto(path.t_min());
        const int mode = write_moves(path, feed);
        inner_upto(std::numeric_limits<double>::infinity());
        if (!line_number_.empty()) out_ << line_number_ << '\n';
        line_number_.clear();
        return mode;
    }

private:
    // An N number goes in front of the next move written (one per line:
    // a second before it, or a comment after it, puts it on a line of its own).
    void inner_upto(double t) {
        if (!inner_) return;
        while (next_inner_ < inner_->size() && (*inner_)[next_inner_].t <= t + 1e-9 * (1.0 + std::abs(t))) {
            const std::string& text = (*inner_)[next_inner_++].text;
            const bool number = !text.empty() && (text.front() == 'N' || text.front() == 'n');
            if (!line_number_.empty()) out_ << line_number_ << '\n';
            line_number_.clear();
            if (number) {
                line_number_ = text;
            } else {
                out_ << text << '\n';
            }
        }
    }

    int write_moves(const BSpline& path, std::optional<double> feed) {
        feed_ = feed;
        if (options_.gcode_style == GcodeStyle::arcs) {
            if (const std::optional<int> mode = write_arcs(path)) return *mode;
        }
        const bool curves = options_.gcode_style == GcodeStyle::g5 || options_.gcode_style == GcodeStyle::g5_2;
        const bool planar = path.is_planar() && curves;
        if (!planar) return write_polyline(path);
        const int degree = path.degree();
        if (degree == 1) {
            for (std::size_t k = 1; k < path.size(); ++k) {
                line(fmt::format("G1 {}", xy(path.control_points()[k])));
                inner_upto(path.knots()[k + 1]);
            }
            exact_end_ = path.control_points().back();
            return 10;
        }
        if (options_.gcode_style == GcodeStyle::g5_2 || degree >= 4) return write_nurbs(path);
        // The mode reported after a G5 or G5.1 is that code: LinuxCNC 2.9 leaves G1 in
        // effect after one, but a bare G1 before a line relying on it reads the same everywhere.
        int mode = degree == 3 ? 50 : 51;
        const std::vector<Bezier> segments = path.to_bezier();
        const auto d = static_cast<std::size_t>(degree);
        const auto [chain, decimals] = rounded(segments, d);
        // An offset between two grid points in the grid's decimals, else exactly.
        const auto offset = [&, &chain = chain, decimals = decimals](std::size_t from, std::size_t to) {
            const int places = chain.exact[from] || chain.exact[to] ? 0 : decimals;
            const Vec3 v = chain.points[to] - chain.points[from];
            return std::pair{num(v.x(), places), num(v.y(), places)};
        };
        for (std::size_t k = 0; k < segments.size(); ++k) {
            const Bezier& b = segments[k];
            const std::size_t end = (k + 1) * d;
            const std::string to = xy(chain.points[end], chain.exact[end] ? 0 : decimals);
            // LinuxCNC 2.9 runs a straight G5 off the path: its biarcs of
            // collinear control points are not the line (measured: a G5 from
            // X70 Y5 to X60 Y10 ran on to X-339 Y207). A straight piece is a G1.
            if (detail::straight_segment(b)) {
                line(fmt::format("G1 {}", to));
                inner_upto(b.t1);
                mode = 10;
                continue;
            }
            mode = degree == 3 ? 50 : 51;
            const auto [i, j] = offset(k * d, k * d + 1);
            if (degree == 3) {
                const auto [p, q] = offset(end, end - 1);
                line(fmt::format("G5 {} I{} J{} P{} Q{}", to, i, j, p, q));
                wrote_g5_ = true;
            } else {
                line(fmt::format("G5.1 {} I{} J{}", to, i, j));
            }
            inner_upto(b.t1);
        }
        if (chain.exact.back()) exact_end_ = chain.points.back();
        return mode;
    }

    // Bezier segments of `degree` end to end as one chain of control points,
    // rounded (rounded_chain_of).
    std::pair<detail::RoundedChain, int> rounded(const std::vector<Bezier>& segments, std::size_t degree) const {
        std::vector<Vec3> chain;
        for (const Bezier& b : segments)
            chain.insert(chain.end(), b.points.begin() + (chain.empty() ? 0 : 1), b.points.end());
        return rounded_chain_of(chain, segments, [&](const std::vector<Vec3>& points) {
            std::vector<Bezier> out = segments;
            for (std::size_t k = 0; k < out.size(); ++k)
                std::copy_n(points.begin() + static_cast<std::ptrdiff_t>(k * degree), degree + 1, out[k].points.begin());
            return out;
        });
    }

    // A chain of control points rounded to the fewest decimals, from
    // detail::curve_decimals up, at which its segments (`segments_of` the
    // rounded chain) read back as `segments` (detail::reads_back_alike);
    // exact for a pass kept as it was (its deviation counts no rounding) or
    // where no fewer decimals do.
    template <class SegmentsOf>
    std::pair<detail::RoundedChain, int> rounded_chain_of(const std::vector<Vec3>& chain,
                                                          const std::vector<Bezier>& segments,
                                                          const SegmentsOf& segments_of) const {
        if (round_curves_) {
            for (int d = detail::curve_decimals(options_.chord, inch_); d < exact_decimals(); ++d) {
                detail::RoundedChain c = detail::rounded_chain(chain, d, inch_);
                if (detail::reads_back_alike(segments, segments_of(c.points), d, inch_, ReadOptions{}.break_angle_deg))
                    return {std::move(c), d};
            }
        }
        return {detail::RoundedChain{chain, std::vector<bool>(chain.size(), true)}, exact_decimals()};
    }

    void line(const std::string& text) {
        if (!line_number_.empty()) out_ << line_number_ << ' ';
        line_number_.clear();
        out_ << text;
        if (feed_) {
            out_ << " F" << detail::format_number(*feed_, 6);
            feed_.reset();
        }
        out_ << '\n';
    }

    // Drawn within the chord less the rounding of g1_decimals, its vertices
    // written with the fewest decimals from those up that keep its moves and
    // corners as drawn (detail::polyline_rounding).
    int write_polyline(const BSpline& path) {
        check_chord();
        std::vector<Vec3> vertices;
        std::vector<double> at;
        detail::g1_polyline(path, detail::g1_fit_tolerance(options_.chord, inch_), min_move_, [&](const Vec3& p, double t) {
            vertices.push_back(p);
            at.push_back(t);
        });
        const detail::PolylineRounding rounding = detail::polyline_rounding(
            path.front(), vertices, detail::g1_decimals(options_.chord, inch_), exact_decimals(), inch_,
            ReadOptions{}.break_angle_deg);
        // Z only where it changes (after the first move): a pass at one depth
        // reads as the plane it is.
        std::optional<std::string> z;
        for (std::size_t k = 0; k < vertices.size(); ++k) {
            const int d = k + 1 == vertices.size()                        ? 0
                          : k == 0 && rounding.first_decimals < exact_decimals() ? rounding.first_decimals
                          : k == 0                                               ? 0
                                                                                 : rounding.decimals;
            const Vec3& p = vertices[k];
            std::string pz = num(p.z(), p.z() == path.front().z() ? 0 : d);
            if (z == pz) {
                line(fmt::format("G1 {}", xy(p, d)));
            } else {
                line(fmt::format("G1 {} Z{}", xy(p, d), pz));
                z = std::move(pz);
            }
            inner_upto(at[k]);
        }
        if (!vertices.empty()) exact_end_ = vertices.back();
        return 10;
    }

    // Arcs and lines within the chord, rounding included (io/arc_drawing):
    // each arc's I J from the end the controller is at, as written; a pass
    // in no plane climbs in Z (helices), written where it changes. nullopt
    // when no drawing fits: nothing is written.
    std::optional<int> write_arcs(const BSpline& path) {
        check_chord();
        const int plane = detail::arc_plane(path);
        const bool climbs = plane == 0;
        const int decimals = detail::arc_decimals(options_.chord, inch_, climbs);
        const std::optional<std::vector<detail::ArcMove>> moves =
            detail::arc_moves(path, detail::arc_fit_tolerance(options_.chord, inch_, climbs));
        if (!moves) return std::nullopt;
        const double scale = inch_ ? 1.0 / mm_per_inch : 1.0;
        const auto rounded = [&](double mm) { return detail::format_number(mm * scale, decimals); };
        // The plane's two axes, by index, and the letters of their ends and centre offsets.
        const int a = plane == 190 ? 1 : 0, b = plane == 180 || plane == 190 ? 2 : 1;
        const char end_a = "XYZ"[a], end_b = "XYZ"[b], off_a = "IJK"[a], off_b = "IJK"[b];
        Vec3 at = path.front() * scale;  // program units, as written
        std::string z = rounded(path.front().z());
        int mode = 10;
        for (const detail::ArcMove& m : *moves) {
            const std::string u = rounded(m.end[a]), v = rounded(m.end[b]);
            std::string climb;
            if (climbs) {
                if (std::string w = rounded(m.end.z()); w != z) climb = " Z" + w, z = std::move(w);
            }
            if (m.arc) {
                const std::string i = detail::format_number(m.center[a] * scale - at[a], decimals);
                const std::string j = detail::format_number(m.center[b] * scale - at[b], decimals);
                mode = m.ccw ? 30 : 20;
                line(fmt::format("G{} {}{} {}{}{} {}{} {}{}", mode / 10, end_a, u, end_b, v, climb, off_a, i, off_b,
                                 j));
            } else {
                mode = 10;
                line(fmt::format("G1 {}{} {}{}{}", end_a, u, end_b, v, climb));
            }
            at[a] = std::stod(u), at[b] = std::stod(v);
            inner_upto(m.t);
        }
        return mode;
    }

    void check_chord() const {
        if (!(options_.chord >= min_chord) || !std::isfinite(options_.chord)) {
            throw InvalidArgument(fmt::format("chord {} mm, expected a finite chord error of at least {} mm",
                                    options_.chord, min_chord));
        }
    }

    static bool uniform_knots(const BSpline& s) {
        const auto& t = s.knots();
        const std::size_t k = static_cast<std::size_t>(s.degree()) + 1;
        const std::size_t n = s.size() - 1;
        const double steps = static_cast<double>(n - k + 2);
        const double h = (s.t_max() - s.t_min()) / steps;
        for (std::size_t i = k; i <= n; ++i) {
            const double expected = s.t_min() + static_cast<double>(i - k + 1) * h;
            if (std::abs(t[i] - expected) > 1e-12 * (s.t_max() - s.t_min())) return false;
        }
        return true;
    }

    // A G5.2 block of `count` control points from `first` of `chain` (the
    // first is where the controller is).
    void nurbs_block(const detail::RoundedChain& chain, int decimals, std::size_t first, std::size_t count, int degree) {
        const auto point = [&](std::size_t k) {
            return xy(chain.points[first + k], chain.exact[first + k] ? 0 : decimals);
        };
        line(fmt::format("G5.2 {} P1 L{}", point(1), degree + 1));
        for (std::size_t k = 2; k < count; ++k) out_ << point(k) << " P1\n";
        out_ << "G5.3\n";
    }

    int write_nurbs(const BSpline& path) {
        const std::vector<Bezier> segments = path.to_bezier();
        const auto d = static_cast<std::size_t>(path.degree());
        if (uniform_knots(path)) {
            const auto [chain, decimals] = rounded_chain_of(path.control_points(), segments, [&](const std::vector<Vec3>& p) {
                return BSpline(path.degree(), path.knots(), p, path.dimension()).to_bezier();
            });
            nurbs_block(chain, decimals, 0, chain.points.size(), path.degree());
        } else {
            const auto [chain, decimals] = rounded(segments, d);
            for (std::size_t k = 0; k < segments.size(); ++k) nurbs_block(chain, decimals, k * d, d + 1, path.degree());
        }
        return mode_none;
    }

    std::ostream& out_;
    const std::vector<Pass::InnerLine>* inner_ = nullptr;
    std::size_t next_inner_ = 0;
    std::string line_number_;  // an N number for the next move line (empty: none)
    bool inch_;
    const WriteOptions& options_;
    double min_move_;
    bool round_curves_;
    bool wrote_g5_ = false;
    std::optional<Vec3> exact_end_;
    std::optional<double> feed_;
};

// Whether a verbatim line after a pass moves by the modal motion mode (axis
// words and no motion word): true, false when it sets or ends the motion
// mode, std::nullopt when it does not tell. A line the lexer cannot take
// (an axis word of an expression, `Y[#<s>*2]`) may move: true, so the
// program's mode is written back (a bare G1 is a zero-length move).
// The words of a line, its parameters and expressions read as if none were
// set (their values do not matter here, their letters do); none when the
// lexer cannot take it even so (a named parameter never set).
std::optional<detail::LexedLine> words_of(const std::string& text) {
    static const detail::Parameters unset;
    try {
        return detail::lex_line(text, "", 0, &unset);
    } catch (const ParseError&) {
        return std::nullopt;
    }
}

std::optional<bool> relies_on_modal_motion(const std::string& text) {
    const std::optional<detail::LexedLine> lexed = words_of(text);
    if (!lexed) return true;
    const detail::LexedLine& line = *lexed;
    bool axes = false;
    bool consumed = false;
    for (const auto& w : line.words) {
        if (w.letter == 'G') {
            const int c = detail::code_times_ten(w.value);
            if (c == 280 || c == 300 || c == 431 || c == 100 || c == 920) consumed = true;
            else if (c == 0 || c == 10 || c == 20 || c == 30 || c == 50 || c == 51 || c == 52 || c == 53 ||
                     c == 800 || c == 330 || c == 331 || (c >= 380 && c <= 385) || c == 730 || c == 760 ||
                     (c >= 810 && c <= 890))
                return false;
        }
        if (w.letter == 'M') {
            const int c = detail::code_times_ten(w.value);
            if (c == 20 || c == 300) return false;
        }
        axes = axes || w.letter == 'X' || w.letter == 'Y' || w.letter == 'Z';
    }
    if (axes && !consumed) return true;
    return std::nullopt;
}

void write_items(std::ostream& out, const Program& program, const WriteOptions& options) {
    GcodeItemWriter writer(out, options);
    for (std::size_t k = 0; k < program.items.size(); ++k) {
        const auto& item = program.items[k];
        if (const auto* v = std::get_if<VerbatimLine>(&item)) {
            writer.verbatim(v->text, v->role);
            continue;
        }
        if (const auto* e = std::get_if<ExpansionBegin>(&item)) {
            writer.expansion_begin(*e);
            continue;
        }
        if (std::holds_alternative<ExpansionEnd>(item)) {
            writer.expansion_end();
            continue;
        }
        const std::size_t index = std::get<PassRef>(item).index;
        if (index >= program.passes.size()) {
            throw InvalidArgument(fmt::format("program item {} refers to pass {} of {}, expected an existing pass", k,
                                    index, program.passes.size()));
        }
        writer.pass(program.passes[index]);
    }
    writer.finish();
}

void write_paths(std::ostream& out, const Program& program, const WriteOptions& options) {
    bool lifted = false;
    double top = 0.0;
    for (const Pass& pass : program.passes) {
        for (const Vec3& p : pass.path.control_points()) {
            lifted = lifted || std::abs(p.z()) > 0.0;
            top = std::max(top, p.z());
        }
    }
    PassWriter writer(out, false, options);
    const double safe = top + safe_height;
    out << fmt::format("(tpsmooth: {} passes, mm)\n", program.passes.size());
    out << "G21 G90 G17 G94\n";
    out << "F" << detail::format_number(default_feed, 6) << '\n';
    for (const Pass& pass : program.passes) {
        const Vec3 start = pass.path.front();
        if (lifted) out << "G0 Z" << writer.num(safe) << '\n';
        out << "G0 " << writer.xy(start) << '\n';
        if (lifted) out << "G1 Z" << writer.num(start.z()) << '\n';
        writer.write(pass.path, std::nullopt);
        if (lifted) out << "G0 Z" << writer.num(safe) << '\n';
    }
    out << "M2\n";
}

}  // namespace

namespace {

// Passes characters on, '\n' as "\r\n".
class CrlfBuffer : public std::streambuf {
public:
    explicit CrlfBuffer(std::streambuf* to) : to_(to) {}

protected:
    int_type overflow(int_type c) override {
        if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
        if (c == '\n' && traits_type::eq_int_type(to_->sputc('\r'), traits_type::eof())) return traits_type::eof();
        return to_->sputc(traits_type::to_char_type(c));
    }
    // Runs between line ends go on whole.
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        std::streamsize done = 0;
        while (done < n) {
            const char* nl = static_cast<const char*>(std::memchr(s + done, '\n', static_cast<std::size_t>(n - done)));
            const std::streamsize run = nl ? nl - (s + done) : n - done;
            if (to_->sputn(s + done, run) != run) return done;
            done += run;
            if (!nl) break;
            if (traits_type::eq_int_type(overflow('\n'), traits_type::eof())) return done;
            ++done;
        }
        return done;
    }
    int sync() override { return to_->pubsync(); }

private:
    std::streambuf* to_;
};

}  // namespace

GcodeItemWriter::GcodeItemWriter(std::ostream& out, const WriteOptions& options)
    : out_(&out), real_out_(&out), options_(options) {
    if (options.crlf) {
        crlf_buffer_ = std::make_unique<CrlfBuffer>(out.rdbuf());
        crlf_stream_ = std::make_unique<std::ostream>(crlf_buffer_.get());
        out_ = real_out_ = crlf_stream_.get();
    }
}

namespace {

std::string path_mode_words(const GcodeState& state) {
    switch (state.path_mode) {
        case feed::PathMode::exact_stop: return "G61";
        case feed::PathMode::exact_path: return "G61.1";
        case feed::PathMode::blend: break;
    }
    std::string words = "G64";
    if (state.blend_p >= 0) words += " P" + detail::format_number(state.blend_p, 10);
    if (state.blend_q >= 0) words += " Q" + detail::format_number(state.blend_q, 10);
    return words;
}

}  // namespace

void GcodeItemWriter::use_blend(double p, double q, const GcodeState& state) {
    // Rounded down to a micrometre's decimals (6 in mm, 7 in inches): a narrower blend
    // stays within what was counted for it (1e-6 of a unit spared for the binary value).
    const auto num = [&](double mm) {
        const double scale = state.inch ? 1e7 / mm_per_inch : 1e6;
        return detail::format_number(std::floor(mm * scale + 1e-6) / (state.inch ? 1e7 : 1e6), state.inch ? 7 : 6);
    };
    const std::string words = "G64 P" + num(p) + " Q" + num(q);
    if (path_mode_set_ != words) {
        path_mode_restore_.reset();
        *out_ << words << '\n';
        path_mode_set_ = words;
    }
    path_mode_restore_ = path_mode_words(state);
}

void GcodeItemWriter::stop_before(const GcodeState& state) {
    // A parabolic blend takes the earlier move's tolerance: a copied feed
    // move in plain G64 (or P0) blends into the pass's first move without
    // bound (a plunge into an arc ran 0.144 mm off at R = 0.05).
    if (state.follows_copied_feed && state.path_mode == feed::PathMode::blend && !(state.blend_p > 0))
        *out_ << "G4 P0\n";
}

void GcodeItemWriter::restore_path_mode() {
    if (path_mode_restore_) *out_ << *path_mode_restore_ << '\n';
    path_mode_restore_.reset();
    path_mode_set_.reset();
}

// The line with the motion word `code` (G2, G3, G5, G5.1) written into it,
// after its block delete and N number: the line moves as it did in the input
// after a rewritten pass that left another motion mode in force.
// A line the lexer cannot take gets it in front only when no G appears in
// it outside comments (it cannot have a motion word of its own).
std::string with_motion_word(const std::string& text, const std::string& code) {
    const std::optional<detail::LexedLine> lexed = words_of(text);
    if (!lexed) {
        bool g = false;
        int depth = 0;
        for (const char c : text) {
            if (c == ';' && depth == 0) break;
            depth += c == '(' ? 1 : c == ')' ? -1 : 0;
            g = g || (depth == 0 && (c == 'G' || c == 'g'));
        }
        return g ? text : code + " " + text;
    }
    const detail::LexedLine& line = *lexed;
    std::size_t at = 0;
    if (!line.words.empty()) at = line.words.front().letter == 'N' ? line.words.front().end : line.words.front().begin;
    const std::string head = text.substr(0, at), rest = text.substr(at);
    return head + (head.empty() || head.back() == ' ' ? "" : " ") + code + (rest.empty() || rest.front() == ' ' ? "" : " ") +
           rest;
}

std::string GcodeItemWriter::with_g5_offset(const std::string& text) {
    // Alike in input and output, a copied G5 leaves them alike: nothing to look for.
    if (!g5_diverged_ || text.find_first_of("Gg") == std::string::npos) return text;
    const std::optional<detail::LexedLine> lexed = words_of(text);
    if (!lexed) return text;
    const detail::Word* g5 = nullptr;
    bool ij = false;
    for (const detail::Word& w : lexed->words) {
        if (w.letter == 'G' && std::lround(w.value * 10.0) == 50) g5 = &w;
        ij = ij || w.letter == 'I' || w.letter == 'J';
    }
    if (!g5) return text;
    g5_diverged_ = false;  // this G5 sets it alike in both
    if (ij || !g5_input_offset_) return text;
    const std::string rest = text.substr(g5->end);
    return text.substr(0, g5->end) + fmt::format(" I{} J{}", detail::format_number((*g5_input_offset_)[0], 12),
                                                 detail::format_number((*g5_input_offset_)[1], 12)) +
           (rest.empty() || rest.front() == ' ' ? "" : " ") + rest;
}

std::string GcodeItemWriter::settle(bool modal_needed) {
    std::string word;
    if (restore_ && modal_needed) {
        if (*restore_ == 0 || *restore_ == 10) *out_ << (*restore_ == 0 ? "G0\n" : "G1\n");
        else word = fmt::format("G{}", *restore_ / 10);
    }
    restore_.reset();
    for (const std::string& line : held_) *out_ << line << '\n';
    held_.clear();
    return word;
}

void GcodeItemWriter::verbatim(const std::string& text, CopiedRole role) {
    if (role == CopiedRole::feed_move) {
        flush_lead();
        lead_.push_back(text);
        return;
    }
    if (role == CopiedRole::inert && !lead_.empty()) {
        lead_.push_back(text);
        return;
    }
    flush_lead();
    // Lines that move nothing keep the wrap of the pass before in force, for
    // a feed move leading out of it after them.
    const bool keep = role == CopiedRole::inert && lead_out_;
    if (!keep) lead_out_.reset();
    copy_line(text, keep, std::nullopt, lead_out_state_, role == CopiedRole::inert);
}

void GcodeItemWriter::write_lead(const std::optional<feed::BlendTolerance>& blend, const GcodeState& state) {
    const std::vector<std::string> lines = std::exchange(lead_, {});
    for (std::size_t k = 0; k < lines.size(); ++k)
        copy_line(lines[k], blend.has_value(), k == 0 ? blend : std::nullopt, state);
}

void GcodeItemWriter::flush_lead() {
    if (lead_.empty()) return;
    write_lead(std::exchange(lead_out_, std::nullopt), lead_out_state_);
}

void GcodeItemWriter::copy_line(const std::string& text, bool keep_mode,
                                const std::optional<feed::BlendTolerance>& blend, const GcodeState& state, bool inert) {
    written_end_.reset();
    if (!keep_mode && !blend) restore_path_mode();
    // An inert line (a zero-length move) reads back inside a pass, as a
    // comment does: the next pass still needs its break.
    if (after_pass_ && !inert) {
        try {
            after_pass_ = detail::is_absorbed(detail::lex_line(text, "", 0));
        } catch (const ParseError&) {
            after_pass_ = false;  // not G-code we read: it would not read back as part of a pass
        }
    }
    // Canon merges none of a copied move with the pass beside it (Q0).
    const auto put = [&](const std::string& line) {
        if (blend) use_blend(blend->p, 0.0, state);
        *out_ << with_g5_offset(line) << '\n';
    };
    if (restore_) {
        const std::optional<bool> needed = relies_on_modal_motion(text);
        if (!needed && !blend) {
            held_.push_back(text);
            return;
        }
        if (const std::string word = settle(needed.value_or(false)); !word.empty()) {
            put(with_motion_word(text, word));
            return;
        }
    }
    put(text);
}

namespace {

// The wrap a pass is written in: G64 P Q around its moves, if any.
std::optional<feed::BlendTolerance> wrap_of(const Pass& pass, bool copy, const WriteOptions& options) {
    if (copy || pass.write_source) return pass.source_blend;
    if (options.blend > 0.0) return feed::BlendTolerance{options.blend, 0.0};
    return std::nullopt;
}

// The tolerance the program's own mode blends a joint with, mm: none in
// G61 and G61.1, no bound in plain G64 (or P0).
double own_tolerance(const GcodeState& state) {
    if (state.path_mode != feed::PathMode::blend) return 0.0;
    if (!(state.blend_p > 0.0)) return std::numeric_limits<double>::infinity();
    return state.blend_p * (state.inch ? mm_per_inch : 1.0);
}

}  // namespace

void GcodeItemWriter::pass(const Pass& pass) {
    // A pass the next line's modal motion relies on keeps its own lines.
    const bool copy = (pass.write_source || pass.keep_reason) && !pass.source_lines.empty();
    if (!(copy && !pass.source_blend)) expansion_rewritten_ = true;
    // The feed move leading into a wrapped pass runs in its wrap: the joint
    // is blended within both moves' tolerances, and a parabolic blend by the
    // first move's alone (a plunge in plain G64 ran 0.144 mm off into an arc).
    const std::optional<feed::BlendTolerance> wrap = wrap_of(pass, copy, options_);
    const bool lead_in_wrap = wrap && pass.gcode.follows_copied_feed && !lead_.empty();
    if (lead_in_wrap) {
        write_lead(wrap, pass.gcode);
    } else {
        flush_lead();
    }
    // The pass's own wrap, after a stop where a plunge left out of it would
    // blend into it without bound.
    const auto enter_wrap = [&] {
        if (!wrap) {
            restore_path_mode();
            return;
        }
        if (!lead_in_wrap) stop_before(pass.gcode);
        use_blend(wrap->p, wrap->q, pass.gcode);
    };
    // A feed move leading out of the pass runs in its wrap where that is wider.
    const auto lead_out = [&] {
        lead_out_.reset();
        if (wrap && wrap->p > own_tolerance(pass.gcode)) lead_out_ = wrap, lead_out_state_ = pass.gcode;
    };
    if (pass.lead_in && !pass.lead_in->empty() && !copy) verbatim(*pass.lead_in);
    if (copy) {
        // Its own lines may move by the modal motion the pass before changed.
        bool modal_needed = false;
        std::size_t relying = pass.source_lines.size();
        for (std::size_t k = 0; k < pass.source_lines.size(); ++k) {
            if (const std::optional<bool> needed = relies_on_modal_motion(pass.source_lines[k])) {
                modal_needed = *needed;
                relying = k;
                break;
            }
        }
        const std::string word = settle(modal_needed);
        // After a pass copied as it was, the lines read back as they did in
        // the input: no break is needed between the two.
        if (after_pass_ && !after_copy_) *out_ << detail::pass_break_line << '\n';
        enter_wrap();
        for (std::size_t k = 0; k < pass.source_lines.size(); ++k)
            *out_ << with_g5_offset(k == relying && !word.empty() ? with_motion_word(pass.source_lines[k], word)
                                                                  : pass.source_lines[k])
                  << '\n';
        after_pass_ = after_copy_ = true;
        written_end_.reset();
        lead_out();
        return;
    }
    settle(false);
    if (after_pass_) *out_ << detail::pass_break_line << '\n';
    after_copy_ = false;
    const GcodeState& state = pass.gcode;
    // A pass kept as it was but without lines of its own to copy: its moves
    // exactly (G1 runs, G5 for the cubics of arcs and splines), not redrawn.
    WriteOptions exact = options_;
    if (pass.write_source && exact.gcode_style != GcodeStyle::g5_2) exact.gcode_style = GcodeStyle::g5;
    WriteOptions drawn = options_;
    if (pass.draw_arcs) drawn.gcode_style = GcodeStyle::arcs;
    if (pass.draw_chord) drawn.chord = *pass.draw_chord;
    PassWriter writer(*out_, state.inch, pass.write_source ? exact : drawn, min_g1_move(pass, options_),
                      !pass.write_source);
    enter_wrap();
    if (state.incremental) *out_ << "G90\n";
    // A G1 pass read in the G18/G19 plane may be written as G5, which is G17
    // only; arcs are written in the plane the pass lies in.
    const int arcs_plane = writer.arcs_plane(pass.path);
    const int plane = arcs_plane != 0 ? arcs_plane : 170;
    if (state.plane != plane) *out_ << "G" << plane / 10 << "\n";
    std::optional<double> feed;
    if (state.feed_word_in_pass && state.feed) feed = state.feed;
    // Reached by G1 where it does not start at the current point (the pass
    // before, rewritten, may end there already).
    const bool there = written_end_ && (pass.path.front() - *written_end_).norm() <= 1e-12;
    if ((pass.path.front() - state.start_position).norm() > start_gap && !there) {
        *out_ << "G1 " << writer.xyz(pass.path.front());
        if (feed) *out_ << " F" << detail::format_number(*feed, 6);
        *out_ << '\n';
        feed.reset();
    }
    writer.keep_inner(&pass.inner_lines);
    const int mode = writer.write(pass.path, feed);
    written_end_ = writer.exact_end();
    if (pass.gcode.sets_g5_offset || writer.wrote_g5()) {
        g5_diverged_ = true;
        g5_input_offset_ = pass.gcode.g5_offset_after;
    }
    if (state.plane != plane) *out_ << "G" << state.plane / 10 << "\n";
    if (state.incremental) *out_ << "G91\n";
    const int after = state.motion_after;
    if (after != mode && (after == 0 || after == 10 || after == 20 || after == 30))
        restore_ = after;
    after_pass_ = true;
    lead_out();
}

void GcodeItemWriter::expansion_begin(const ExpansionBegin& begin) {
    if (expansion_) expansion_end();
    flush_lead();
    lead_out_.reset();
    settle(true);
    restore_path_mode();
    after_pass_ = false;
    expansion_ = begin;
    written_end_.reset();
    expanded_.str("");
    expanded_.clear();
    expansion_rewritten_ = false;
    out_ = &expanded_;
}

void GcodeItemWriter::expansion_end() {
    if (!expansion_) return;
    flush_lead();
    lead_out_.reset();
    settle(true);
    restore_path_mode();
    out_ = real_out_;
    if (expansion_rewritten_) {
        *out_ << fmt::format("(tpsmooth: lines {}-{} as LinuxCNC runs them: O-word control flow expanded, values "
                             "computed)\n", expansion_->first_line, expansion_->last_line);
        *out_ << expanded_.str();
    } else {
        for (const std::string& line : expansion_->source) *out_ << line << '\n';
    }
    expansion_.reset();
    expanded_.str("");
    after_pass_ = false;
    written_end_.reset();
}

void GcodeItemWriter::finish() {
    flush_lead();
    settle(false);
    restore_path_mode();
    if (expansion_) expansion_end();
    real_out_->flush();
    if (!*real_out_) throw Error("writing G-code failed, expected a writable stream");
}

std::vector<feed::Move> written_moves(const BSpline& path, const Pass& pass, const WriteOptions& options) {
    std::vector<feed::Move> moves;
    feed::Move base;
    base.feed = pass.moves.empty() ? 0.0 : pass.moves.front().feed;  // as the controller runs the pass
    base.mode = feed::PathMode::blend;
    base.p = options.blend;
    base.q = 0.0;
    if (!(options.blend > 0.0) && !pass.moves.empty()) {  // not wrapped: the program's own mode
        base.mode = pass.moves.front().mode;
        base.p = pass.moves.front().p;
        base.q = pass.moves.front().q;
    }
    const bool curves = (options.gcode_style == GcodeStyle::g5 || options.gcode_style == GcodeStyle::g5_2) &&
                        path.is_planar() && path.degree() > 1;
    if (curves) {
        for (const Bezier& b : path.to_bezier()) {
            feed::Move m = base;
            m.kind = feed::MoveKind::spline;
            m.start = b.points.front();
            m.end = b.points.back();
            m.control_points = b.points;
            m.degree = path.degree();
            moves.push_back(std::move(m));
        }
        return moves;
    }
    const int plane = detail::arc_plane(path);
    const std::optional<std::vector<detail::ArcMove>> arcs =
        options.gcode_style == GcodeStyle::arcs
            ? detail::arc_moves(path, detail::arc_fit_tolerance(options.chord, pass.gcode.inch, plane == 0))
            : std::nullopt;
    if (arcs) {
        Vec3 at = path.front();
        const Vec3 normal = plane == 180 ? Vec3::UnitY() : plane == 190 ? Vec3::UnitX() : Vec3::UnitZ();
        for (const detail::ArcMove& a : *arcs) {
            feed::Move m = base;
            m.kind = a.arc ? feed::MoveKind::arc : feed::MoveKind::line;
            m.start = at;
            m.end = a.end;
            if (a.arc) {
                m.center = a.center;
                m.axis = a.ccw ? normal : Vec3(-normal);
                m.sweep = a.sweep;
            }
            at = m.end;
            moves.push_back(std::move(m));
        }
        return moves;
    }
    Vec3 at = path.front();
    detail::g1_polyline(path, detail::g1_fit_tolerance(options.chord, pass.gcode.inch), min_g1_move(pass, options),
                        [&](const Vec3& p) {
        feed::Move m = base;
        m.kind = feed::MoveKind::line;
        m.start = at;
        m.end = p;
        at = m.end;
        moves.push_back(std::move(m));
    });
    return moves;
}

void write_gcode(std::ostream& out, const Program& program, const WriteOptions& options) {
    if (program.items.empty()) {
        write_paths(out, program, options);
    } else {
        write_items(out, program, options);
    }
    if (!out) throw Error("writing G-code failed, expected a writable stream");
}

}  // namespace tpsmooth::io
