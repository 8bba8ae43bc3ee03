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

// The same for writers that need a file name (dxflib): `write` creates the
// temporary file at the path it is given; it is renamed over `path` when
// `write` returns, and removed when it throws.
void write_path_atomically(const std::string& path, const std::function<void(const std::string& temporary)>& write);

// Reads a whole file. Throws IoError.
std::string read_file(const std::string& path);

}  // namespace tpsmooth::io
