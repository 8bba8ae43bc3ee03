#include "tpsmooth/error.hpp"

#include <fmt/core.h>

namespace tpsmooth {

ParseError::ParseError(std::string file, int line, int column, const std::string& message)
    : Error(fmt::format("{}:{}:{}", file, line, column), message),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

IoError::IoError(std::string path, const std::string& reason) : Error(std::move(path), reason) {}

}  // namespace tpsmooth
