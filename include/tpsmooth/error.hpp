#pragma once
// Error types of the tpsmooth library. Only apps/cli/main.cpp catches them.
// what() always reads "WHERE: error: <what is wrong>, expected <what>".

#include <stdexcept>
#include <string>

namespace tpsmooth {

// Base of every error the library throws on bad input.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A spline whose degree, knots or control points break an invariant.
class InvalidSpline : public Error {
public:
    explicit InvalidSpline(const std::string& message);
};

// Bad content of an input file, located by file, line and column (1-based).
class ParseError : public Error {
public:
    ParseError(std::string file, int line, int column, const std::string& message);
    const std::string& file() const { return file_; }
    int line() const { return line_; }
    int column() const { return column_; }
    // The message without the "FILE:LINE:COL: error: " prefix.
    const std::string& message() const { return message_; }

private:
    std::string file_;
    int line_;
    int column_;
    std::string message_;
};

// A file that cannot be opened, read, written or renamed.
class IoError : public Error {
public:
    IoError(std::string path, const std::string& reason);
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// A request that is valid input but that the operation cannot do
// (for example a 3-D pass given to a planar-only method).
class Unsupported : public Error {
public:
    explicit Unsupported(const std::string& message);
};

}  // namespace tpsmooth
