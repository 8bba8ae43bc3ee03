// The G-code reader's moves: positions, arcs in every plane, offsets, copied
// motion, and passes built from pieces.
#include "io/gcode/reader.hpp"

namespace tpsmooth::io {

void GcodeLineReader::Reader::close_run(bool cut) {
    // A G5 without I J takes its first control point from the G5 ending this
    // run: where the G5 opens another pass or is copied, the run keeps its lines.
    if (mirror_g5_line_ == line_number_ && run_.open && run_.last_line != static_cast<std::size_t>(line_number_) &&
        g5_offset_line_ >= static_cast<int>(run_.first_line) && g5_offset_line_ > 0 && !run_.keep_reason)
        run_.keep_reason = fmt::format("kept: line {} after it continues its last G5 (a G5 without I J)", line_number_);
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
        pass.gcode.g5_offset_after = g5_offset_known_ ? std::optional(g5_offset_) : std::nullopt;
        pass.gcode.sets_g5_offset = g5_offset_line_ > 0 && g5_offset_line_ >= static_cast<int>(run_.first_line);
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
    for (const std::string& line : pending_) verbatim(line, CopiedRole::inert);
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
        fail(column, e.what());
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
    copied_feed_ = false;  // cycles, probes and threads end at rest
    const auto word = [&](char c) { return w[static_cast<std::size_t>(c - 'A')]; };
    copied(is_cycle(mode) ? "canned-cycle moves" : is_probe(mode) ? "probing moves (G38)" : "spindle-synchronized moves (G33, G76)");
    bool runtime = false;
    for (const Word& x : line_.words) runtime = runtime || x.runtime;
    motion_ = mode;
    if (mode == 870 && (word('I') || word('J'))) {
        // G87 keeps its I J where a G5 without I J looks (interp's cycle_i, cycle_j).
        for (int k = 0; k < 2; ++k) {
            const Word* v = word(static_cast<char>('I' + k));
            if (!v) continue;
            g5_offset_[static_cast<std::size_t>(k)] = v->value;
            if (v->runtime || plane_ != 170) g5_offset_known_ = false;
        }
        g5_offset_line_ = 0;
    }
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
    if (m.kind == feed::MoveKind::rapid) copied_feed_ = false;  // rapids end at rest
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
    bool stop = false;
    for (const Word& x : line_.words) {
        if (x.letter != 'M') continue;
        const int c = code_times_ten(x.value);
        stop = stop || c == 0 || c == 10 || c == 30 || c == 40 || c == 50 || c == 60 || c == 70 || c == 80 ||
               c == 90 || c == 600;
    }
    if (stop || g_word(40)) copied_feed_ = false;  // the machine comes to rest there
    if (!options_.on_move) return;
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
        whole_block_piece_ = false;
        add_parts(piece.spline->split_at_each(turns.cuts), feed_word, first_line);
        return;
    }
    if (run_.open && !run_.pieces.empty() && run_.last_direction && turns.start) {
        if (turning_angle_deg(*run_.last_direction, *turns.start) > options_.break_angle_deg) {
            // The line opening the next pass moves by this pass's modal G2,
            // G3 or G5: copied as it is, it needs this pass's last motion word.
            if (!line_motion_word_ && motion_ != mode_line)
                run_.keep_reason = fmt::format("kept: line {} after it relies on its modal {}", line_number_, g_name(motion_));
            close_run(true);
        }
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
        run_.state.follows_copied_feed = copied_feed_;
        copied_feed_ = false;  // what follows in the pass is the pass's own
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
    if ((!line_whole_ && !opening_line) || (first_line != static_cast<std::size_t>(line_number_) && !whole_block_piece_))
        run_.copyable = false;
    for (std::size_t k = 0; k < pending_.size(); ++k)
        if (pending_inner_[k]) run_.inner.emplace_back(run_.pieces.size(), pending_[k]);
    if (first_line == static_cast<std::size_t>(line_number_) && run_.source_through != first_line) {
        // The move line's N number in front of the moves drawn from it, its comments after them.
        for (const Word& w : line_.words)
            if (w.letter == 'N') run_.inner.emplace_back(run_.pieces.size(), std::string(text_.substr(w.begin, w.end - w.begin)));
        // With an active one, the comments went ahead of the pass with the rest of the line.
        if (!detail::has_active_comment(line_))
            for (const detail::Comment& c : line_.comments)
                run_.inner.emplace_back(run_.pieces.size() + 1, std::string(text_.substr(c.begin, c.end - c.begin)));
    }
    if (run_.copyable && run_.source_through != static_cast<std::size_t>(line_number_)) {
        for (std::string& held : pending_) run_.source.push_back(std::move(held));
        if (whole_block_piece_) run_.source.insert(run_.source.end(), nurbs_lines_.begin(), nurbs_lines_.end());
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

}  // namespace tpsmooth::io
