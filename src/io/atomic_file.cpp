#include "tpsmooth/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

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

std::string read_file(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw IoError(path, "is a directory, expected a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path, fmt::format("cannot open ({})", std::strerror(errno)));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw IoError(path, "read failed");
    return std::move(ss).str();
}

}  // namespace tpsmooth::io
