#pragma once
// RS274NGC values as LinuxCNC 2.9 reads them: numbers, [expressions] with
// its operators and precedence, #parameters (numbered, named, indirect) and
// unary functions, evaluated against the parameters as the line is read.

#include <cstddef>
#include <string>
#include <string_view>

#include "io/gcode/parameters.hpp"

namespace tpsmooth::io::detail {

// A reading position in one line; errors name the file, line and column.
struct Cursor {
    std::string_view text;
    std::size_t pos = 0;
    const std::string& file;
    int line = 0;

    [[noreturn]] void fail(std::size_t at, const std::string& message) const;
    void skip_spaces();
    // The next character after spaces, lower case ('\0' at the end).
    char peek();
    // Consumes `word` (lower case letters; spaces between them allowed, as
    // LinuxCNC removes them) when it comes next.
    bool take(std::string_view word);
};

// Whether a value other than a plain number starts at text[pos]: '[', '#',
// a unary function (ABS[...]), or a sign before one of them.
bool starts_computed_value(std::string_view text, std::size_t pos);

// A real value at the cursor: a number, [expression], #parameter, unary
// function, or '-' / '+' before any of them.
Value read_real_value(Cursor& c, const Parameters& params);

// The parameter named after '#' at the cursor (the '#' is consumed): a
// number (name empty) or a lower-case name without spaces.
struct ParameterName {
    int number = 0;
    std::string name;
    bool runtime = false;  // the index itself is known only at run time
};
ParameterName read_parameter_name(Cursor& c, const Parameters& params);

}  // namespace tpsmooth::io::detail
