#include "io/gcode/expression.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"

namespace tpsmooth::io::detail {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

constexpr double degrees = 180.0 / std::numbers::pi;
// LinuxCNC's TOLERANCE_EQUAL: EQ and NE compare within it.
constexpr double equal_tolerance = 0.0001;

enum class Op { none, power, times, divide, mod, plus, minus, eq, ne, gt, ge, lt, le, and_, or_, xor_, close };

// LinuxCNC's precedence (interp_internal: precedence()); equal ones associate left.
int precedence(Op op) {
    switch (op) {
        case Op::power: return 6;
        case Op::times: case Op::divide: case Op::mod: return 5;
        case Op::plus: case Op::minus: return 4;
        case Op::eq: case Op::ne: case Op::gt: case Op::ge: case Op::lt: case Op::le: return 3;
        case Op::and_: case Op::or_: case Op::xor_: return 2;
        default: return 1;
    }
}

Op read_operation(Cursor& c) {
    const char ch = c.peek();
    const std::size_t at = c.pos;
    switch (ch) {
        case ']': ++c.pos; return Op::close;
        case '+': ++c.pos; return Op::plus;
        case '-': ++c.pos; return Op::minus;
        case '/': ++c.pos; return Op::divide;
        case '*':
            ++c.pos;
            if (c.peek() == '*') {
                ++c.pos;
                return Op::power;
            }
            return Op::times;
        default: break;
    }
    static constexpr std::array<std::pair<std::string_view, Op>, 10> words{{
        {"mod", Op::mod}, {"and", Op::and_}, {"or", Op::or_}, {"xor", Op::xor_}, {"eq", Op::eq},
        {"ne", Op::ne}, {"gt", Op::gt}, {"ge", Op::ge}, {"lt", Op::lt}, {"le", Op::le}}};
    for (const auto& [word, op] : words)
        if (c.take(word)) return op;
    if (ch == '\0') c.fail(at, "expression not closed, expected ']'");
    c.fail(at, fmt::format("unknown operation '{}' in an expression, expected one of ** * / MOD + - EQ NE GT GE LT "
                           "LE AND OR XOR or ']'", c.text.substr(at, 1)));
}

Value apply(Op op, const Value& a, const Value& b, Cursor& c, std::size_t at) {
    const double x = a.number, y = b.number;
    double r = 0.0;
    switch (op) {
        case Op::power:
            if (x < 0.0 && std::floor(y) != y)
                c.fail(at, fmt::format("{} ** {}: a negative number to a non-integer power, expected a whole "
                                       "exponent", x, y));
            r = std::pow(x, y);
            break;
        case Op::times: r = x * y; break;
        case Op::divide:
            if (y == 0.0) c.fail(at, "division by zero in an expression, expected a divisor other than 0");
            r = x / y;
            break;
        case Op::mod:
            if (y == 0.0) c.fail(at, "MOD by zero in an expression, expected a divisor other than 0");
            r = std::fmod(x, y);
            if (r < 0.0) r += std::abs(y);
            break;
        case Op::plus: r = x + y; break;
        case Op::minus: r = x - y; break;
        case Op::eq: r = std::abs(x - y) < equal_tolerance ? 1.0 : 0.0; break;
        case Op::ne: r = std::abs(x - y) >= equal_tolerance ? 1.0 : 0.0; break;
        case Op::gt: r = x > y ? 1.0 : 0.0; break;
        case Op::ge: r = x >= y ? 1.0 : 0.0; break;
        case Op::lt: r = x < y ? 1.0 : 0.0; break;
        case Op::le: r = x <= y ? 1.0 : 0.0; break;
        case Op::and_: r = (x == 0.0 || y == 0.0) ? 0.0 : 1.0; break;
        case Op::or_: r = (x != 0.0 || y != 0.0) ? 1.0 : 0.0; break;
        case Op::xor_: r = ((x == 0.0) != (y == 0.0)) ? 1.0 : 0.0; break;
        default: break;
    }
    if (!std::isfinite(r)) c.fail(at, "expression result is not finite, expected a finite number");
    return combine(r, a, b);
}

// `[` consumed: operands and operations up to the matching ']', reduced by
// precedence with two stacks (as LinuxCNC's read_real_expression).
Value read_expression(Cursor& c, const Parameters& params) {
    std::vector<Value> values;
    std::vector<std::pair<Op, std::size_t>> ops;
    values.push_back(read_real_value(c, params));
    for (;;) {
        c.skip_spaces();
        const std::size_t at = c.pos;
        const Op op = read_operation(c);
        while (!ops.empty() && precedence(ops.back().first) >= precedence(op)) {
            const Value b = values.back();
            values.pop_back();
            values.back() = apply(ops.back().first, values.back(), b, c, ops.back().second);
            ops.pop_back();
        }
        if (op == Op::close) return values.back();
        ops.emplace_back(op, at);
        values.push_back(read_real_value(c, params));
    }
}

Value read_bracketed(Cursor& c, const Parameters& params, std::string_view function) {
    if (c.peek() != '[') {
        c.fail(c.pos, fmt::format("{} without '[', expected {}[value]", function, function));
    }
    ++c.pos;
    return read_expression(c, params);
}

Value read_number(Cursor& c) {
    c.skip_spaces();
    const std::size_t begin = c.pos;
    std::string digits;
    if (c.pos < c.text.size() && (c.text[c.pos] == '+' || c.text[c.pos] == '-')) digits.push_back(c.text[c.pos++]);
    bool any = false, point = false;
    for (;;) {
        c.skip_spaces();
        if (c.pos >= c.text.size()) break;
        const char ch = c.text[c.pos];
        if (is_digit(ch)) {
            any = true;
        } else if (ch == '.' && !point) {
            point = true;
        } else {
            break;
        }
        digits.push_back(ch);
        ++c.pos;
    }
    if (!any) c.fail(begin, "missing number in an expression, expected a number, [expression], #parameter or function");
    double v = 0.0;
    const std::size_t skip = digits.front() == '+' ? 1 : 0;
    std::from_chars(digits.data() + skip, digits.data() + digits.size(), v);
    return {v, false};
}

Value unary(std::string_view name, const Value& a, Cursor& c, std::size_t at) {
    const double x = a.number;
    std::string upper_name(name);
    for (char& ch : upper_name) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    double r = 0.0;
    const auto domain = [&](bool ok, std::string_view expected) {
        if (!ok) c.fail(at, fmt::format("{}[{}] is undefined, expected {}", upper_name, x, expected));
    };
    if (name == "abs") r = std::abs(x);
    else if (name == "acos") domain(x >= -1.0 && x <= 1.0, "an argument from -1 to 1"), r = std::acos(x) * degrees;
    else if (name == "asin") domain(x >= -1.0 && x <= 1.0, "an argument from -1 to 1"), r = std::asin(x) * degrees;
    else if (name == "cos") r = std::cos(x / degrees);
    else if (name == "exp") r = std::exp(x);
    else if (name == "fix") r = std::floor(x);
    else if (name == "fup") r = std::ceil(x);
    else if (name == "ln") domain(x > 0.0, "a positive argument"), r = std::log(x);
    else if (name == "round") r = static_cast<double>(static_cast<long long>(x + (x < 0.0 ? -0.5 : 0.5)));
    else if (name == "sin") r = std::sin(x / degrees);
    else if (name == "sqrt") domain(x >= 0.0, "an argument >= 0"), r = std::sqrt(x);
    else if (name == "tan") r = std::tan(x / degrees);
    if (!std::isfinite(r)) c.fail(at, fmt::format("{}[{}] is not finite, expected a finite result", upper_name, x));
    return {r, a.runtime};
}

}  // namespace

void Cursor::fail(std::size_t at, const std::string& message) const {
    throw ParseError(file, line, static_cast<int>(at) + 1, message);
}

void Cursor::skip_spaces() {
    while (pos < text.size() && is_space(text[pos])) ++pos;
}

char Cursor::peek() {
    skip_spaces();
    return pos < text.size() ? lower(text[pos]) : '\0';
}

bool Cursor::take(std::string_view word) {
    std::size_t k = pos;
    for (const char w : word) {
        while (k < text.size() && is_space(text[k])) ++k;
        if (k >= text.size() || lower(text[k]) != w) return false;
        ++k;
    }
    pos = k;
    return true;
}

bool starts_computed_value(std::string_view text, std::size_t pos) {
    while (pos < text.size() && is_space(text[pos])) ++pos;
    if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
        ++pos;
        while (pos < text.size() && is_space(text[pos])) ++pos;
    }
    if (pos >= text.size()) return false;
    const char ch = text[pos];
    if (ch == '[' || ch == '#') return true;
    if (!std::isalpha(static_cast<unsigned char>(ch))) return false;
    // A function name (not "nan" or "inf", which the number reader explains).
    static constexpr std::string_view names[] = {"abs", "acos", "asin", "atan", "cos", "exists", "exp",
                                                 "fix", "fup",  "ln",   "round", "sin", "sqrt",  "tan"};
    for (const std::string_view n : names) {
        std::size_t k = pos, m = 0;
        while (k < text.size() && m < n.size() && lower(text[k]) == n[m]) ++k, ++m;
        if (m == n.size()) return true;
    }
    return false;
}

ParameterName read_parameter_name(Cursor& c, const Parameters& params) {
    c.skip_spaces();
    const std::size_t at = c.pos;
    ++c.pos;  // '#'
    ParameterName out;
    if (c.peek() == '<') {
        const std::size_t close = c.text.find('>', c.pos);
        if (close == std::string_view::npos) c.fail(c.pos, "named parameter not closed, expected '>'");
        for (std::size_t k = c.pos + 1; k < close; ++k)
            if (!is_space(c.text[k])) out.name.push_back(lower(c.text[k]));
        if (out.name.empty()) c.fail(at, "empty parameter name #<>, expected #<name>");
        c.pos = close + 1;
        return out;
    }
    const Value index = read_real_value(c, params);
    const double rounded = std::round(index.number);
    if (std::abs(index.number - rounded) > 0.0001)
        c.fail(at, fmt::format("parameter number {} is not a whole number, expected #1 to #{}", index.number,
                               Parameters::count - 1));
    if (rounded < 1.0 || rounded >= Parameters::count) {
        if (!index.runtime)
            c.fail(at, fmt::format("parameter number {} out of range, expected #1 to #{}", rounded,
                                   Parameters::count - 1));
        out.number = 1;  // any parameter: the value is known only at run time
    } else {
        out.number = static_cast<int>(rounded);
    }
    out.runtime = index.runtime;
    return out;
}

Value read_real_value(Cursor& c, const Parameters& params) {
    const char ch = c.peek();
    const std::size_t at = c.pos;
    if (ch == '[') {
        ++c.pos;
        return read_expression(c, params);
    }
    if (ch == '#') {
        const ParameterName p = read_parameter_name(c, params);
        if (p.name.empty()) {
            Value v = params.number(p.number);
            v.runtime = v.runtime || p.runtime;
            return v;
        }
        if (auto v = params.named(p.name)) return *v;
        c.fail(at, fmt::format("named parameter #<{}> is not defined, expected it set before it is read", p.name));
    }
    if (ch == '+' || ch == '-') {
        std::size_t k = c.pos + 1;
        while (k < c.text.size() && is_space(c.text[k])) ++k;
        if (k < c.text.size() && !is_digit(c.text[k]) && c.text[k] != '.') {
            c.pos = k;
            Value v = read_real_value(c, params);
            if (ch == '-') v.number = -v.number;
            return v;
        }
        return read_number(c);
    }
    if (std::isalpha(static_cast<unsigned char>(ch))) {
        if (c.take("exists")) {
            if (c.peek() != '[') c.fail(c.pos, "EXISTS without '[', expected EXISTS[#<name>]");
            ++c.pos;
            if (c.peek() != '#') c.fail(c.pos, "EXISTS of something else than a named parameter, expected EXISTS[#<name>]");
            const ParameterName p = read_parameter_name(c, params);
            if (c.peek() != ']') c.fail(c.pos, "EXISTS not closed, expected ']'");
            ++c.pos;
            return {params.named(p.name) ? 1.0 : 0.0, false};
        }
        if (c.take("atan")) {
            const Value y = read_bracketed(c, params, "ATAN");
            if (c.peek() != '/') c.fail(c.pos, "ATAN without '/', expected ATAN[y]/[x]");
            ++c.pos;
            const Value x = read_bracketed(c, params, "ATAN");
            return combine(std::atan2(y.number, x.number) * degrees, y, x);
        }
        static constexpr std::array<std::string_view, 12> functions{"abs", "acos", "asin", "cos", "exp", "fix",
                                                                    "fup", "ln", "round", "sin", "sqrt", "tan"};
        for (const std::string_view f : functions) {
            if (c.take(f)) return unary(f, read_bracketed(c, params, f), c, at);
        }
        c.fail(at, fmt::format("unknown function '{}', expected ABS ACOS ASIN ATAN COS EXISTS EXP FIX FUP LN ROUND "
                               "SIN SQRT TAN", c.text.substr(at, 1)));
    }
    return read_number(c);
}

}  // namespace tpsmooth::io::detail
