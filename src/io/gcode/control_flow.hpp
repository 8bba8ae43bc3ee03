#pragma once
// O-word control flow as LinuxCNC 2.9 runs it: subroutines (sub, endsub,
// return, call with up to 30 arguments), if / elseif / else / endif,
// while / endwhile, do / while, repeat / endrepeat, break and continue.
// Lines are run through a callback one at a time, in the order the
// controller runs them; a run is bounded in lines (a loop that never ends)
// and in call depth (recursion that never ends).

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/gcode/lexer.hpp"
#include "io/gcode/parameters.hpp"

namespace tpsmooth::io::detail {

struct SourceLine {
    std::string text;
    int number = 0;  // 1-based line of the file
};

// The keyword that closes a block opened by `opener` (sub, while, do, if,
// repeat): endsub, endwhile, while, endif, endrepeat.
std::string closer_of(const std::string& opener);

// Lines with the structure of their O-words resolved: where each block
// closes and where an if's branches begin. Throws ParseError for blocks
// that do not match (an endwhile without its while, ...).
class Block {
public:
    Block(std::vector<SourceLine> lines, const std::string& file);
    struct Line {
        SourceLine source;
        std::optional<OWord> oword;  // name and keyword only
        std::size_t close = 0;       // openers: the line that closes them
        std::vector<std::size_t> branches;  // if: its elseif / else lines, then the endif
    };
    const std::vector<Line>& lines() const { return lines_; }

private:
    std::vector<Line> lines_;
};

// The control flow's values depend on what only the running machine knows
// (a condition on a probe result): the reader cannot follow it.
struct RuntimeFlow {
    int line = 0;
};

class ControlFlow {
public:
    struct Hooks {
        std::function<void(const SourceLine&)> run;            // a line without an O-word
        std::function<LexedLine(const SourceLine&)> evaluate;  // an O-word line, its values read
        std::function<void(const SourceLine&)> control;        // an O-word line as it is passed
    };
    ControlFlow(std::string file, Parameters& params, std::size_t max_lines, Hooks hooks);

    // A subroutine: `block` lines [begin, end) are its body (between sub and endsub).
    void define(const std::string& name, std::shared_ptr<const Block> block, std::size_t begin, std::size_t end);
    bool defined(const std::string& name) const { return subs_.count(name) != 0; }
    // Runs every line of `block`. Throws ParseError, RuntimeFlow.
    void run(const std::shared_ptr<const Block>& block);

private:
    enum class Signal { normal, broke, continued, returned };
    struct Flow {
        Signal signal = Signal::normal;
        std::string name;  // of the loop a break / continue names
    };
    struct Sub {
        std::shared_ptr<const Block> block;
        std::size_t begin = 0, end = 0;
    };
    Flow exec(const std::shared_ptr<const Block>& block, std::size_t begin, std::size_t end);
    double condition(const Block::Line& line);
    void count(const SourceLine& line);
    void call(const Block::Line& line);
    [[noreturn]] void fail(const SourceLine& line, int column, const std::string& message) const;

    std::string file_;
    Parameters& params_;
    std::size_t max_lines_;
    std::size_t lines_run_ = 0;
    Hooks hooks_;
    std::map<std::string, Sub> subs_;
    std::vector<const SourceLine*> loops_;  // the headers of the loops running, innermost last
};

}  // namespace tpsmooth::io::detail
