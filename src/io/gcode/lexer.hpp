#pragma once
// Splitting one RS274NGC line into words and comments (LinuxCNC dialect),
// with the column of every word for error messages. Internal to io.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/gcode/expression.hpp"

namespace tpsmooth::io::detail {

// A letter and its number, as written: `G5.1`, `X-1.25`.
struct Word {
    char letter = 0;      // upper case
    double value = 0.0;   // finite
    int column = 0;       // 1-based column of the letter
    std::size_t begin = 0;  // [begin, end): the characters of the word in the line
    std::size_t end = 0;
    bool computed = false;  // an expression, parameter or function gave the value
    bool runtime = false;   // the value is known only when the program runs
};

// A parameter setting `#n = value` / `#<name> = value`: it takes effect once
// the whole line is read (LinuxCNC: `#1=2 X#1` moves to the old #1).
struct Assignment {
    ParameterName target;
    Value value;
    int column = 0;
    std::size_t begin = 0;  // [begin, end): its characters in the line
    std::size_t end = 0;
};

// An O-word: `o100 while [#1 LT 3]`, `o<probe> call [1] [2]`; a keyword-less
// one (`O1001`) is a program number.
struct OWord {
    std::string name;     // "100" or "<probe>", lower case
    std::string keyword;  // sub endsub return call do while endwhile if elseif else endif repeat endrepeat break continue, or ""
    std::vector<Value> args;  // the bracketed values after the keyword, read when the line is
    int column = 0;
};

struct Comment {
    std::string text;  // without the parentheses or the ';'
    std::size_t begin = 0;
    std::size_t end = 0;
};

struct LexedLine {
    std::vector<Word> words;
    std::vector<Comment> comments;
    bool block_delete = false;  // the line starts with '/'
    bool percent = false;       // a '%' program delimiter line
    std::vector<Assignment> assignments;
    std::optional<OWord> oword;
    // Any value of it computed (expressions, parameters, O-words, settings):
    // its text does not say alone what it does.
    bool computed = false;
    // No words (blank, or comments only).
    bool empty() const { return words.empty(); }
    // No words but N line numbers.
    bool only_line_numbers() const {
        for (const Word& w : words)
            if (w.letter != 'N') return false;
        return true;
    }
};

// Throws ParseError(file, line_number, column, ...) for what the reader does
// not accept: missing or non-finite numbers, X Y Z I J K P Q R beyond
// tol::max_coordinate, exponent notation, unclosed or nested comments, stray
// characters. Values are evaluated against `params`; without it parameters
// (#), expressions ([ ]) and O-words are refused.
LexedLine lex_line(std::string_view text, const std::string& file, int line_number,
                   const Parameters* params = nullptr);
// The same into `out`, reusing its storage (the reader's per-line loop).
void lex_line(std::string_view text, const std::string& file, int line_number, LexedLine& out,
              const Parameters* params = nullptr);
// Only the O-word of a line, if it has one (control flow finding the end of a block).
std::optional<OWord> lex_oword(std::string_view text, const std::string& file, int line_number);

// The word's G or M number times ten (G5.1 -> 51, G90.1 -> 901, G1 -> 10);
// -1 when the number has more than one decimal (G5.12) or is beyond 10^8.
int code_times_ten(double value);

// Fixed-point text for G-code: at most `decimals` decimals, trailing zeros
// trimmed, never exponent notation, never "-0".
std::string format_number(double value, int decimals);

// A comment LinuxCNC acts on: (MSG, ...), (DEBUG, ...), (PRINT, ...),
// (LOG...), (PROBEOPEN...), (PROBECLOSE), (ABORT, ...).
bool is_active_comment(const Comment& comment);
// Whether any comment of the line is active.
bool has_active_comment(const LexedLine& line);

// The line the writer puts between two passes that meet with nothing between
// them (a feed run split at a corner sharper than the break angle). A comment
// to the controller; to our reader the end of a pass, then dropped. Without
// it a reread would judge the corner by the written G5 tangents, not the G1
// chords it was split at, and could merge the passes.
inline constexpr std::string_view pass_break_line = "(tpsmooth: pass break)";
// The line is pass_break_line (case and spaces inside the comment aside).
bool is_pass_break(const LexedLine& line);
// A line our reader absorbs into a pass around it: blank or plain comments.
bool is_absorbed(const LexedLine& line);

}  // namespace tpsmooth::io::detail
