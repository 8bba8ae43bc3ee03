#include "io/gcode/lexer.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "io/text_position.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io::detail {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
char upper(char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); }

std::string lower_prefix(std::string_view s, std::size_t n) {
    std::string out;
    for (std::size_t i = 0; i < s.size() && out.size() < n; ++i) {
        if (!is_space(s[i])) out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(s[i]))));
    }
    return out;
}

// "elseif" before "else", which would match its start.
constexpr std::string_view oword_keywords[] = {"sub", "endsub", "return", "call", "do", "while", "endwhile",
                                              "if", "elseif", "else", "endif", "repeat", "endrepeat", "break",
                                              "continue"};

// An O-word at text[i] ('o' or 'O'): its name, keyword and (with `params`)
// its bracketed values; without `params` they are skipped unread. Comments
// may follow it, no other words.
OWord read_oword(std::string_view text, std::size_t& i, const std::string& file, int line_number,
                 const Parameters* params, std::vector<Comment>* comments) {
    Cursor c{text, i + 1, file, line_number};
    OWord o;
    o.column = static_cast<int>(i) + 1;
    if (c.peek() == '<') {
        const std::size_t close = text.find('>', c.pos);
        if (close == std::string_view::npos) c.fail(c.pos, "O-word name not closed, expected '>'");
        o.name.push_back('<');
        for (std::size_t k = c.pos + 1; k < close; ++k)
            if (!is_space(text[k])) o.name.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(text[k]))));
        o.name.push_back('>');
        c.pos = close + 1;
    } else {
        while (is_digit(c.peek())) o.name.push_back(text[c.pos++]);
        if (o.name.empty()) c.fail(i, "O-word without a number or <name>, expected O100 or O<name>");
        o.name.erase(0, std::min(o.name.find_first_not_of('0'), o.name.size() - 1));  // O0100 is O100
    }
    for (const std::string_view k : oword_keywords) {
        if (c.take(k)) {
            o.keyword = std::string(k);
            break;
        }
    }
    if (o.keyword.empty() && std::isalpha(static_cast<unsigned char>(c.peek()))) {
        c.fail(c.pos, "unknown O-word keyword, expected sub endsub return call do while endwhile if elseif else "
                      "endif repeat endrepeat break continue");
    }
    for (;;) {
        const char ch = c.peek();
        if (ch == '[') {
            if (params) {
                o.args.push_back(read_real_value(c, *params));
            } else {
                int depth = 0;
                for (; c.pos < text.size(); ++c.pos) {
                    if (text[c.pos] == '[') ++depth;
                    if (text[c.pos] == ']' && --depth == 0) break;
                }
                if (depth != 0) c.fail(c.pos, "expression not closed, expected ']'");
                ++c.pos;
            }
            continue;
        }
        if (ch == '(' || ch == ';') {
            const std::size_t close = ch == ';' ? text.size() : text.find(')', c.pos + 1);
            if (close == std::string_view::npos) c.fail(c.pos, "unclosed comment '(', expected ')' on the same line");
            if (comments) {
                const std::size_t end = ch == ';' ? close : close + 1;
                comments->push_back({std::string(text.substr(c.pos + 1, close - c.pos - 1)), c.pos, end});
            }
            c.pos = ch == ';' ? text.size() : close + 1;
            continue;
        }
        if (ch == '\0') break;
        c.fail(c.pos, fmt::format("'{}' after the O-word, expected only its [values] and comments on its line",
                                  printable(text.substr(c.pos, 1))));
    }
    i = text.size();
    return o;
}

}  // namespace

std::optional<OWord> lex_oword(std::string_view text, const std::string& file, int line_number) {
    std::size_t i = 0;
    while (i < text.size() && is_space(text[i])) ++i;
    if (i < text.size() && text[i] == '/') ++i;
    while (i < text.size() && is_space(text[i])) ++i;
    if (i < text.size() && (text[i] == 'n' || text[i] == 'N')) {  // an N number before it
        ++i;
        while (i < text.size() && (is_digit(text[i]) || is_space(text[i]) || text[i] == '.')) ++i;
    }
    if (i >= text.size() || (text[i] != 'o' && text[i] != 'O')) return std::nullopt;
    return read_oword(text, i, file, line_number, nullptr, nullptr);
}

LexedLine lex_line(std::string_view text, const std::string& file, int line_number, const Parameters* params) {
    LexedLine out;
    lex_line(text, file, line_number, out, params);
    return out;
}

void lex_line(std::string_view text, const std::string& file, int line_number, LexedLine& out,
              const Parameters* params) {
    out.words.clear();
    out.comments.clear();
    out.assignments.clear();
    out.oword.reset();
    out.computed = false;
    out.block_delete = false;
    out.percent = false;
    auto fail = [&](std::size_t pos, const std::string& message) -> void {
        throw ParseError(file, line_number, static_cast<int>(pos) + 1, message);
    };
    std::size_t i = 0;
    const std::size_t n = text.size();
    while (i < n && is_space(text[i])) ++i;
    if (i < n && text[i] == '%') {
        std::size_t j = i + 1;
        while (j < n && is_space(text[j])) ++j;
        if (j == n) {
            out.percent = true;
            return;
        }
    }
    if (i < n && text[i] == '/') {
        out.block_delete = true;
        ++i;
    }
    while (i < n) {
        const char c = text[i];
        if (is_space(c)) {
            ++i;
            continue;
        }
        if (c == '(') {
            const std::size_t close = text.find(')', i + 1);
            const std::size_t nested = text.find('(', i + 1);
            if (close == std::string_view::npos) fail(i, "unclosed comment '(', expected ')' on the same line");
            if (nested != std::string_view::npos && nested < close)
                fail(nested, "nested comment '(' inside a comment, expected ')' first");
            out.comments.push_back({std::string(text.substr(i + 1, close - i - 1)), i, close + 1});
            i = close + 1;
            continue;
        }
        if (c == ';') {
            out.comments.push_back({std::string(text.substr(i + 1)), i, n});
            break;
        }
        if (c == '#' && params) {  // a parameter setting
            Cursor cur{text, i, file, line_number};
            Assignment a;
            a.column = static_cast<int>(i) + 1;
            a.target = read_parameter_name(cur, *params);
            if (cur.peek() != '=') cur.fail(cur.pos, "parameter without '=', expected #<parameter> = <value>");
            ++cur.pos;
            a.value = read_real_value(cur, *params);
            a.begin = i;
            a.end = cur.pos;
            out.assignments.push_back(std::move(a));
            out.computed = true;
            i = cur.pos;
            continue;
        }
        if (c == '#') fail(i, "unsupported parameter '#' (named or numbered parameters), expected plain numbers");
        if (c == '[') fail(i, "unsupported expression '[' (expressions), expected plain numbers");
        if (!std::isalpha(static_cast<unsigned char>(c))) {
            fail(i, fmt::format("unexpected character '{}', expected a word such as G1 or X1.5",
                                printable(text.substr(i, 1))));
        }
        const char letter = upper(c);
        if (letter == 'O' && params) {
            if (!out.words.empty() && !(out.words.size() == 1 && out.words.front().letter == 'N'))
                fail(i, "O-word after other words, expected it first on its line");
            out.oword = read_oword(text, i, file, line_number, params, &out.comments);
            out.computed = true;
            break;
        }
        if (letter == 'O') fail(i, "unsupported O-word (subroutines and control flow), expected plain G-code words");
        const std::size_t begin = i;
        std::size_t j = i + 1;
        while (j < n && is_space(text[j])) ++j;
        const std::size_t number_begin = j;
        if (params && starts_computed_value(text, j)) {
            Cursor cur{text, j, file, line_number};
            const Value v = read_real_value(cur, *params);
            if (std::string_view("XYZIJKPQR").find(letter) != std::string_view::npos &&
                std::abs(v.number) > tol::max_coordinate)
                fail(begin, fmt::format("value of {} is {}, expected at most {:g} in magnitude", letter, v.number,
                                        tol::max_coordinate));
            out.words.push_back({letter, v.number, static_cast<int>(begin) + 1, begin, cur.pos, true, v.runtime});
            out.computed = true;
            i = cur.pos;
            continue;
        }
        if (j < n && text[j] == '[') fail(j, "unsupported expression '[' (expressions), expected plain numbers");
        if (j < n && text[j] == '#') {
            fail(j, "unsupported parameter '#' (named or numbered parameters), expected plain numbers");
        }
        // The number is parsed in place (from_chars, no copy); its text with
        // the sign is built only for messages.
        const std::size_t sign_at = j;
        const bool has_sign = j < n && (text[j] == '+' || text[j] == '-');
        if (has_sign) ++j;
        while (j < n && is_space(text[j])) ++j;
        const std::size_t digits_begin = j;
        // RS274NGC ignores white space inside a number too ("X1 0.5" is
        // X10.5, as LinuxCNC reads it): a space run followed by a digit (or
        // the point) continues it, and only then is the number copied.
        bool any_digit = false, spaced = false;
        const auto continues = [&](auto is_part) {
            if (j < n && is_part(text[j])) return true;
            std::size_t k = j;
            while (k < n && is_space(text[k])) ++k;
            if (k == j || k == n || !is_part(text[k])) return false;
            j = k;
            spaced = true;
            return true;
        };
        while (continues(is_digit)) {
            ++j;
            any_digit = true;
        }
        if (continues([](char ch) { return ch == '.'; })) {
            ++j;
            while (continues(is_digit)) {
                ++j;
                any_digit = true;
            }
        }
        std::string compact;
        if (spaced) {
            for (std::size_t k = digits_begin; k < j; ++k)
                if (!is_space(text[k])) compact.push_back(text[k]);
        }
        const std::string_view number = spaced ? std::string_view(compact) : text.substr(digits_begin, j - digits_begin);
        const auto digits = [&] { return fmt::format("{}{}", has_sign ? text.substr(sign_at, 1) : "", number); };
        if (!any_digit) {
            const std::string rest = lower_prefix(text.substr(number_begin), 4);
            const bool signless = !rest.empty() && (rest[0] == '+' || rest[0] == '-');
            const std::string word = signless ? rest.substr(1) : rest;
            if (word.rfind("nan", 0) == 0 || word.rfind("inf", 0) == 0) {
                fail(begin, fmt::format("number of {} is not finite ({}), expected a finite decimal number",
                                        letter, word.substr(0, 3)));
            }
            fail(begin, fmt::format("missing number after {}, expected a number such as {}1.5", letter, letter));
        }
        if (j < n && (text[j] == 'e' || text[j] == 'E')) {
            std::size_t k = j + 1;
            if (k < n && (text[k] == '+' || text[k] == '-')) ++k;
            if (k < n && is_digit(text[k]))
                fail(begin, fmt::format("exponent notation in {}{}e..., expected a plain decimal number",
                                        letter, digits()));
        }
        double value = 0.0;
        const auto parsed = std::from_chars(number.data(), number.data() + number.size(), value);
        if (parsed.ec != std::errc{} || parsed.ptr != number.data() + number.size()) {
            value = std::strtod(digits().c_str(), nullptr);  // out of range: strtod's inf or 0, as before
        } else if (has_sign && text[sign_at] == '-') {
            value = -value;
        }
        if (!std::isfinite(value))
            fail(begin, fmt::format("number of {} is not finite ({}), expected a finite decimal number", letter,
                                    digits()));
        // Coordinates beyond it lose same_point resolution, and a G1 polyline
        // of such a spline within `chord` would have millions of points.
        if (std::string_view("XYZIJKPQR").find(letter) != std::string_view::npos &&
            std::abs(value) > tol::max_coordinate)
            fail(begin, fmt::format("number of {} is {}, expected at most {:g} in magnitude", letter, digits(),
                                    tol::max_coordinate));
        out.words.push_back({letter, value, static_cast<int>(begin) + 1, begin, j, false, false});
        i = j;
    }
    return;
}

int code_times_ten(double value) {
    const double scaled = value * 10.0;
    const double rounded = std::round(scaled);
    // A code too large for an int is no code at all (and the cast would be UB).
    if (std::abs(scaled - rounded) > 1e-6 || std::abs(rounded) > 1e9) return -1;
    return static_cast<int>(rounded);
}

std::string format_number(double value, int decimals) {
    std::string s = fmt::format("{:.{}f}", value, decimals);
    if (s.find('.') != std::string::npos) {
        while (!s.empty() && s.back() == '0') s.pop_back();
        if (!s.empty() && s.back() == '.') s.pop_back();
    }
    if (s.empty() || s == "-0") return std::string(1, '0');
    return s;
}

bool is_active_comment(const Comment& comment) {
    std::string head;
    for (const char c : comment.text) {
        if (is_space(c)) {
            if (head.empty()) continue;
            break;
        }
        if (c == ',') break;
        head.push_back(upper(c));
        if (head.size() > 12) break;
    }
    return head == "MSG" || head == "DEBUG" || head == "PRINT" || head.rfind("LOG", 0) == 0 ||
           head == "PROBEOPEN" || head == "PROBECLOSE" || head == "ABORT";
}

bool has_active_comment(const LexedLine& line) {
    return std::any_of(line.comments.begin(), line.comments.end(), [](const Comment& c) { return is_active_comment(c); });
}

bool is_pass_break(const LexedLine& line) {
    if (!line.empty() || line.block_delete || line.percent || line.comments.size() != 1) return false;
    std::string squeezed;
    for (const char c : line.comments.front().text)
        if (!is_space(c)) squeezed.push_back(upper(c));
    return squeezed == "TPSMOOTH:PASSBREAK";
}

bool is_absorbed(const LexedLine& line) {
    if (!line.only_line_numbers() || line.block_delete || line.percent || !line.assignments.empty() || line.oword)
        return false;
    return !has_active_comment(line) && !is_pass_break(line);
}

}  // namespace tpsmooth::io::detail
