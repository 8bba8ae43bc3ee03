// The G-code reader line by line: parameters, settings and O-word control flow
// (units gathered, run, expanded or copied).
#include "io/gcode/reader.hpp"

namespace tpsmooth::io {

void GcodeLineReader::Reader::line(std::string_view text) {
    ++line_number_;
    if (line_number_ == 1) text = detail::without_bom(text);
    if (text.size() > options_.max_line_length) {
        fail(static_cast<int>(options_.max_line_length) + 1,
             fmt::format("line longer than {} characters, expected G-code lines (LinuxCNC reads at most 255)",
                         options_.max_line_length));
    }
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    text_before_ = any_text_;
    if (!any_text_) {
        for (const char c : text) any_text_ = any_text_ || (c != ' ' && c != '\t' && c != '\r');
    }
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
            gather_close_ = detail::closer_of(kw);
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
            // LinuxCNC's read-only ones: the tool's data and the current position.
            const int n = a.target.number;
            if (!a.target.runtime && ((n >= 5400 && n <= 5413) || (n >= 5420 && n <= 5428))) {
                fail(a.column, fmt::format("parameter #{} is read-only (the machine sets it), expected another "
                                           "parameter", n));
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
        std::string with(1, w.letter);
        with += detail::format_number(w.value, 8);
        spans.push_back({w.begin, w.end, std::move(with)});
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

}  // namespace tpsmooth::io
