#include "tpsmooth/error.hpp"

#include <fmt/core.h>

namespace tpsmooth {

InvalidSpline::InvalidSpline(const std::string& message)
    : Error(fmt::format("error: invalid spline: {}", message)) {}

ParseError::ParseError(std::string file, int line, int column, const std::string& message)
    : Error(fmt::format("{}:{}:{}: error: {}", file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(message) {}

IoError::IoError(std::string path, const std::string& reason)
    : Error(fmt::format("{}: error: {}", path, reason)), path_(std::move(path)) {}

Unsupported::Unsupported(const std::string& message)
    : Error(fmt::format("error: {}", message)) {}

}  // namespace tpsmooth
