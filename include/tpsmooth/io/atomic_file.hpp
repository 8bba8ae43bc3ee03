#pragma once
// Write a file so that readers see either the old content or the complete
// new one: a temporary file in the same folder, renamed when complete.

#include <cstddef>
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

// The largest file read whole into memory (every reader but the streaming
// G-code one): larger files are refused with a clear error instead of
// exhausting memory.
inline constexpr std::size_t max_whole_file_bytes = std::size_t{1} << 30;

// Reads a whole file. Throws IoError (also when it exceeds max_bytes).
std::string read_file(const std::string& path, std::size_t max_bytes = max_whole_file_bytes);

}  // namespace tpsmooth::io
