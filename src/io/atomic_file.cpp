#include "tpsmooth/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"

namespace tpsmooth::io {
namespace fs = std::filesystem;
namespace {

// A name next to the target, so that the final rename stays on one file
// system and is atomic.
fs::path temporary_name_for(const fs::path& target) {
    std::random_device rd;
    const auto tag = fmt::format(".{}.tmp-{:08x}", target.filename().string(), rd());
    return target.parent_path() / tag;
}

}  // namespace

void write_path_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
    const fs::path target(path);
    const fs::path tmp = temporary_name_for(target);
    try {
        write(tmp.string());
        std::error_code ec;
        fs::rename(tmp, target, ec);
        if (ec) throw IoError(path, fmt::format("cannot rename the temporary file into place ({})", ec.message()));
    } catch (...) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw;
    }
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
    write_path_atomically(path, [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw IoError(path, fmt::format("cannot create a temporary file in its folder ({})", std::strerror(errno)));
        write(out);
        out.flush();
        if (!out) throw IoError(path, "write failed, expected a writable file");
    });
}

std::string read_file(const std::string& path, std::size_t max_bytes) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw IoError(path, "is a directory, expected a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path, fmt::format("cannot open ({})", std::strerror(errno)));
    auto too_big = [&](std::uintmax_t bytes) {
        return IoError(path, fmt::format("file of {} MiB or more, expected at most {} MiB for a file read whole "
                                         "(`tpsmooth smooth` streams G-code to G-code)",
                                         bytes >> 20, max_bytes >> 20));
    };
    std::string text;
    const std::uintmax_t size = fs::is_regular_file(path, ec) ? fs::file_size(path, ec) : 0;
    if (!ec && size > max_bytes) throw too_big(size);
    if (!ec && size > 0) text.reserve(static_cast<std::size_t>(size));
    // Chunks, so that a pipe or a growing file is bounded too.
    std::vector<char> chunk(std::size_t{1} << 20);
    while (in) {
        in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
        const auto got = static_cast<std::size_t>(in.gcount());
        if (text.size() + got > max_bytes) throw too_big(text.size() + got);
        text.append(chunk.data(), got);
    }
    if (in.bad()) throw IoError(path, "read failed");
    return text;
}

}  // namespace tpsmooth::io
