// The G-code reader on one line: its words sorted, modal groups checked, the
// modal state updated, and its motion turned into a piece or a verbatim line.
#include "io/gcode/reader.hpp"

namespace tpsmooth::io {

// The line just lexed into line_ (its settings applied), `text` as written out.
void GcodeLineReader::Reader::process(std::string_view text) {
    const LexedLine& line = line_;
    text_ = text;
    line_whole_ = true;
    line_move_.reset();
    if (line.percent) {
        // LinuxCNC: a '%' alone on the first line opens the program and the
        // next one ends it; any other '%' is "Bad character '%' used".
        if (!percent_open_ && text_before_) {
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
        if (detail::has_active_comment(line) || line.block_delete) {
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
                fail(x.column, fmt::format("{} word with {}{}, expected it only with G2, G3, G5, G5.1 or a G-code "
                                           "that takes it", l, name,
                                           motion_code == mode_none && g1_after_spline_
                                               ? " (in effect after G5 and G5.1, which leave G1 modal)" : ""));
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
    // An active comment (MSG, LOG, ...) runs before its line's motion: it
    // opens the line's pass, ahead of it, as a word the pass does not take.
    if (detail::has_active_comment(line)) pure = false;
    const bool only_motion_words = pure;  // motion, axes, F and N: nothing else set on the line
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
            nurbs_whole_ = pure;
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
        std::vector<BSpline> parts = cut_at_corners(block, options_.break_angle_deg);
        // Uncut, with no other line inside it (a comment, a blank line), the block is its pass's own lines.
        const bool contiguous = nurbs_lines_.size() == static_cast<std::size_t>(line_number_ - nurbs_line_);
        whole_block_piece_ = nurbs_whole_ && pure && contiguous && parts.size() == 1;
        add_parts(std::move(parts), nurbs_feed_word_, static_cast<std::size_t>(nurbs_line_));
        whole_block_piece_ = false;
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
    // LinuxCNC 2.9 leaves G1 in effect after G5 and G5.1: a following line
    // with axis words only is a straight feed (rs274: STRAIGHT_FEED).
    const bool spline_move = mode == mode_cubic || mode == mode_quadratic;
    motion_ = spline_move ? mode_line : mode;
    g1_after_spline_ = spline_move;
    line_motion_word_ = motion_word != nullptr;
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
        // A copied line in the modal G2 or G3 of the pass before it: that
        // pass must keep its own last motion word.
        if (motion_word == nullptr && mode != mode_rapid && mode != mode_line && run_.open)
            run_.keep_reason = fmt::format("kept: line {} after it relies on its modal {}", line_number_, g_name(mode));
        if (mode == mode_cubic && !word('I')) mirror_g5_line_ = line_number_;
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
        pos_ = end;
        ended_ = program_end;
        close_run();
        if (mode == mode_cubic && word('P') && word('Q')) set_g5_offset(*word('P'), *word('Q'));
        verbatim(text);
        copied_feed_ = mode != mode_rapid && start_known && (end - start).norm() >= tol::same_point;
        return;
    }
    require_feed(column);
    const bool xy_moves = std::hypot(end.x() - start.x(), end.y() - start.y()) >= tol::same_point;
    const bool z_moves = std::abs(end.z() - start.z()) >= tol::same_point;
    if (mode == mode_line && !xy_moves) {
        if (start_known) move(motion(feed::MoveKind::line, start, end));  // a zero-length one too, as rs274
        update_known();
        pos_ = end;
        if (!z_moves && pure && !feed_word) {
            hold(text);  // zero-length move
        } else {
            close_run();
            verbatim(text, !only_motion_words ? CopiedRole::other : z_moves ? CopiedRole::feed_move : CopiedRole::inert);
            if (z_moves) copied_feed_ = true;  // a plunge
        }
        return;
    }

    Piece piece;
    piece.start = start;
    piece.end = end;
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
        } else if (mode == mode_cubic) {
            require_g5_offset(column);
            c1 = start + Vec3(g5_offset_[0] * s, g5_offset_[1] * s, 0.0);
            mirror_g5_line_ = line_number_;
            // The G5 before may be in a pass already out (a line came between):
            // this line's pass is written from its path, with its I J.
            if (!run_.open) next_run_cut_ = true;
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
    if (mode == mode_cubic) set_g5_offset(*word('P'), *word('Q'));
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

}  // namespace tpsmooth::io
