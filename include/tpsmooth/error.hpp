#pragma once
// Error types of the tpsmooth library. Only apps/cli/main.cpp catches them.
// Contract: what() is the plain message ("<what is wrong>, expected <what>"), never "error: ";
// where() is the file (and line and column) it is about, or empty; only the CLI formats the two.

#include <stdexcept>
#include <string>
#include <utility>

namespace tpsmooth {

// Base of every error the library throws on bad input.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
    Error(std::string where, const std::string& message) : std::runtime_error(message), where_(std::move(where)) {}
    // "FILE:LINE:COL", "PATH" or another place in the input; empty when the error has none.
    const std::string& where() const { return where_; }

private:
    std::string where_;
};

// A bad option or argument given to a function (a tolerance, a pass number,
// a method name), optionally about a file.
class InvalidArgument : public Error {
public:
    using Error::Error;
};

// A spline whose degree, knots or control points break an invariant.
class InvalidSpline : public Error {
public:
    using Error::Error;
};

// A numerical method that failed on valid input (a pivot that is not
// positive, an iteration that does not converge).
class SolverFailure : public Error {
public:
    using Error::Error;
};

// Bad content of an input file, located by file, line and column (1-based);
// where() is "FILE:LINE:COL".
class ParseError : public Error {
public:
    ParseError(std::string file, int line, int column, const std::string& message);
    const std::string& file() const { return file_; }
    int line() const { return line_; }
    int column() const { return column_; }

private:
    std::string file_;
    int line_;
    int column_;
};

// A file that cannot be opened, read, written or renamed; where() is its path.
class IoError : public Error {
public:
    IoError(std::string path, const std::string& reason);
    const std::string& path() const { return where(); }
};

// A request that is valid input but that the operation cannot do
// (for example a 3-D pass given to a planar-only method).
class Unsupported : public Error {
public:
    using Error::Error;
};

}  // namespace tpsmooth
