#pragma once
// Write a file so that readers see either the old content or the complete
// new one: a temporary file in the same folder, renamed when complete.

#include <functional>
#include <ostream>
#include <string>

namespace tpsmooth::io {

// Calls `write` with a stream on a temporary file next to `path`, flushes,
// then renames it over `path`. On any exception the temporary file is removed
// and `path` is untouched. Throws IoError.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Reads a whole file. Throws IoError.
std::string read_file(const std::string& path);

}  // namespace tpsmooth::io
