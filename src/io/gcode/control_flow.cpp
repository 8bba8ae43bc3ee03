#include "io/gcode/control_flow.hpp"

#include <cmath>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"

namespace tpsmooth::io::detail {
std::string closer_of(const std::string& opener) {
    if (opener == "sub") return "endsub";
    if (opener == "while") return "endwhile";
    if (opener == "do") return "while";
    if (opener == "if") return "endif";
    return "endrepeat";
}

Block::Block(std::vector<SourceLine> lines, const std::string& file) {
    lines_.reserve(lines.size());
    std::vector<std::size_t> open;  // indices of the blocks not yet closed
    const auto fail = [&](std::size_t k, const std::string& message) {
        throw ParseError(file, lines_[k].source.number, lines_[k].oword->column, message);
    };
    for (SourceLine& source : lines) {
        const std::size_t k = lines_.size();
        Line line{.source = std::move(source), .oword = std::nullopt, .close = 0, .branches = {}};
        line.oword = lex_oword(line.source.text, file, line.source.number);
        lines_.push_back(std::move(line));
        if (!lines_[k].oword) continue;
        const OWord& o = *lines_[k].oword;
        const std::string& kw = o.keyword;
        const bool closes_do = kw == "while" && !open.empty() && lines_[open.back()].oword->keyword == "do" &&
                               lines_[open.back()].oword->name == o.name;
        if (kw == "sub" || kw == "do" || kw == "if" || kw == "repeat" || (kw == "while" && !closes_do)) {
            open.push_back(k);
            continue;
        }
        const bool closer = kw == "endsub" || kw == "endwhile" || kw == "endif" || kw == "endrepeat" || closes_do;
        if (closer || kw == "elseif" || kw == "else") {
            if (open.empty() || lines_[open.back()].oword->name != o.name) {
                fail(k, fmt::format("o{} {} without its opening block{}, expected the block's own O-word", o.name, kw,
                                    open.empty() ? "" : fmt::format(" (o{} {} on line {} is open)",
                                                                    lines_[open.back()].oword->name,
                                                                    lines_[open.back()].oword->keyword,
                                                                    lines_[open.back()].source.number)));
            }
            Line& opener = lines_[open.back()];
            const std::string expected = closer_of(opener.oword->keyword);
            if (kw == "elseif" || kw == "else") {
                if (opener.oword->keyword != "if") fail(k, fmt::format("o{} {} outside an if, expected o{} if first", o.name, kw, o.name));
                opener.branches.push_back(k);
                continue;
            }
            if (kw != expected) {
                fail(k, fmt::format("o{} {} closes o{} {} (line {}), expected o{} {}", o.name, kw, o.name,
                                    opener.oword->keyword, opener.source.number, o.name, expected));
            }
            opener.branches.push_back(k);
            opener.close = k;
            open.pop_back();
        }
    }
    if (!open.empty()) {
        const Line& opener = lines_[open.back()];
        throw ParseError(file, opener.source.number, opener.oword->column,
                         fmt::format("o{} {} not closed, expected o{} {} after it", opener.oword->name,
                                     opener.oword->keyword, opener.oword->name, closer_of(opener.oword->keyword)));
    }
}

ControlFlow::ControlFlow(std::string file, Parameters& params, std::size_t max_lines, Hooks hooks)
    : file_(std::move(file)), params_(params), max_lines_(max_lines), hooks_(std::move(hooks)) {}

void ControlFlow::fail(const SourceLine& line, int column, const std::string& message) const {
    throw ParseError(file_, line.number, column, message);
}

void ControlFlow::define(const std::string& name, std::shared_ptr<const Block> block, std::size_t begin,
                         std::size_t end) {
    subs_[name] = Sub{std::move(block), begin, end};
}

void ControlFlow::run(const std::shared_ptr<const Block>& block) {
    const Flow f = exec(block, 0, block->lines().size());
    if (f.signal == Signal::broke || f.signal == Signal::continued) {
        // A break or continue outside its loop: LinuxCNC stops there too.
        const Block::Line& last = block->lines().front();
        fail(last.source, 1, fmt::format("o{} {} outside its loop, expected it inside o{} while, do or repeat",
                                         f.name, f.signal == Signal::broke ? "break" : "continue", f.name));
    }
}

void ControlFlow::count(const SourceLine& line) {
    if (++lines_run_ <= max_lines_) return;
    const SourceLine& where = loops_.empty() ? line : *loops_.front();
    fail(where, 1, fmt::format("control flow ran more than {} lines (a loop that does not end?), expected a program "
                               "that finishes within the reader's bound (--max-memory)", max_lines_));
}

double ControlFlow::condition(const Block::Line& line) {
    const LexedLine l = hooks_.evaluate(line.source);
    if (!l.oword || l.oword->args.empty()) {
        fail(line.source, line.oword->column, fmt::format("o{} {} without a [condition], expected o{} {} [value]",
                                                          line.oword->name, line.oword->keyword, line.oword->name,
                                                          line.oword->keyword));
    }
    if (l.oword->args.front().runtime) throw RuntimeFlow{line.source.number};
    return l.oword->args.front().number;
}

void ControlFlow::call(const Block::Line& line) {
    const LexedLine l = hooks_.evaluate(line.source);
    const auto it = subs_.find(line.oword->name);
    if (it == subs_.end()) {
        fail(line.source, line.oword->column,
             fmt::format("o{} call of a subroutine not defined before it, expected o{} sub ... o{} endsub earlier in "
                         "the file (subroutine files are not read)", line.oword->name, line.oword->name,
                         line.oword->name));
    }
    if (params_.call_level() >= Parameters::max_call_depth) {
        fail(line.source, line.oword->column,
             fmt::format("o{} call nested deeper than {} calls (recursion that does not end?), expected at most {}",
                         line.oword->name, Parameters::max_call_depth, Parameters::max_call_depth));
    }
    if (l.oword->args.size() > 30) fail(line.source, line.oword->column, "call with more than 30 arguments, expected at most 30");
    params_.set_named("_value_returned", {0.0, false});
    params_.call(l.oword->args);
    const Sub sub = it->second;  // a copy: the body may define subroutines again
    const std::vector<const SourceLine*> loops = std::move(loops_);
    loops_.clear();
    Flow f;
    try {
        f = exec(sub.block, sub.begin, sub.end);
    } catch (...) {
        params_.leave();
        throw;
    }
    loops_ = loops;
    params_.leave();
    if (f.signal == Signal::broke || f.signal == Signal::continued) {
        fail(line.source, line.oword->column, fmt::format("o{} {} outside its loop in subroutine o{}, expected it "
                                                          "inside o{} while, do or repeat", f.name,
                                                          f.signal == Signal::broke ? "break" : "continue",
                                                          line.oword->name, f.name));
    }
}

ControlFlow::Flow ControlFlow::exec(const std::shared_ptr<const Block>& block, std::size_t begin, std::size_t end) {
    const std::vector<Block::Line>& lines = block->lines();
    for (std::size_t pc = begin; pc < end; ++pc) {
        const Block::Line& line = lines[pc];
        count(line.source);
        if (!line.oword || line.oword->keyword.empty()) {
            hooks_.run(line.source);
            continue;
        }
        const std::string& kw = line.oword->keyword;
        const std::string& name = line.oword->name;
        hooks_.control(line.source);
        if (kw == "sub") {
            define(name, block, pc + 1, line.close);
            pc = line.close;
            continue;
        }
        if (kw == "call") {
            call(line);
            continue;
        }
        if (kw == "return" || kw == "endsub") {
            const LexedLine l = hooks_.evaluate(line.source);
            if (!l.oword->args.empty()) {
                if (l.oword->args.front().runtime) throw RuntimeFlow{line.source.number};
                params_.set_named("_value", l.oword->args.front());
                params_.set_named("_value_returned", {1.0, false});
            }
            return {Signal::returned, {}};
        }
        if (kw == "break") return {Signal::broke, name};
        if (kw == "continue") return {Signal::continued, name};
        if (kw == "if") {
            std::size_t from = pc;  // the if or elseif whose condition is read
            std::size_t taken = line.close;
            for (std::size_t b = 0;; ++b) {
                const std::size_t next = line.branches[b];
                const Block::Line& head = lines[from];
                if (head.oword->keyword == "else" || condition(head) != 0.0) {
                    taken = from;
                    break;
                }
                if (next == line.close) break;
                hooks_.control(lines[next].source);
                from = next;
            }
            if (taken != line.close) {
                std::size_t branch_end = line.close;
                for (const std::size_t b : line.branches)
                    if (b > taken) {
                        branch_end = b;
                        break;
                    }
                const Flow f = exec(block, taken + 1, branch_end);
                if (f.signal != Signal::normal) return f;
            }
            hooks_.control(lines[line.close].source);
            pc = line.close;
            continue;
        }
        // Loops.
        loops_.push_back(&line.source);
        std::size_t remaining = 0;
        if (kw == "repeat") {
            const double n = condition(line);
            remaining = n > 0.0 ? static_cast<std::size_t>(std::llround(std::floor(n + 0.0001))) : 0;
        }
        for (std::size_t turn = 0;; ++turn) {
            if (kw == "while" && condition(lines[pc]) == 0.0) break;
            if (kw == "repeat" && turn >= remaining) break;
            count(line.source);
            const Flow f = exec(block, pc + 1, line.close);
            if (f.signal == Signal::returned) {
                loops_.pop_back();
                return f;
            }
            if ((f.signal == Signal::broke || f.signal == Signal::continued) && f.name != name) {
                loops_.pop_back();
                return f;  // names an outer loop
            }
            if (f.signal == Signal::broke) break;
            if (kw == "do") {
                hooks_.control(lines[line.close].source);
                if (condition(lines[line.close]) == 0.0) break;
            }
        }
        loops_.pop_back();
        if (kw != "do") hooks_.control(lines[line.close].source);
        pc = line.close;
    }
    return {};
}

}  // namespace tpsmooth::io::detail
