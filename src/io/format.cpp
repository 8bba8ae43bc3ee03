#include "tpsmooth/io/format.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "tpsmooth/io/csv.hpp"
#include "tpsmooth/io/dxf.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/io/json.hpp"

namespace tpsmooth::io {

std::optional<Format> format_from_name(const std::string& raw) {
    std::string name = raw;
    if (!name.empty() && name.front() == '.') name.erase(0, 1);
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    if (name == "json") return Format::json;
    if (name == "csv") return Format::csv;
    if (name == "gcode" || name == "ngc" || name == "nc" || name == "tap" || name == "g-code") return Format::gcode;
    if (name == "dxf") return Format::dxf;
    return std::nullopt;
}

Format format_for(const std::string& path, const std::optional<std::string>& override_name,
                  std::string_view override_option) {
    if (override_name) {
        if (auto f = format_from_name(*override_name)) return *f;
        throw InvalidArgument(fmt::format("unknown format '{}', expected json, csv, gcode or dxf", *override_name));
    }
    const std::string ext = std::filesystem::path(path).extension().string();
    if (auto f = format_from_name(ext)) return *f;
    throw InvalidArgument(path, fmt::format("cannot tell the format from the extension '{}', expected .json, .csv, "
                                            ".ngc, .nc, .gcode, .tap or .dxf (or {})",
                                            ext, override_option));
}

std::string format_name(Format f) {
    switch (f) {
        case Format::json: return "json";
        case Format::csv: return "csv";
        case Format::gcode: return "gcode";
        case Format::dxf: return "dxf";
    }
    return "?";
}

Program read_program(const std::string& path, Format format, const ReadOptions& options) {
    switch (format) {
        case Format::json: return read_json(read_file(path), path);
        case Format::csv: return read_csv(read_file(path), path);
        case Format::gcode: return read_gcode(read_file(path), path, options);
        case Format::dxf: return read_dxf(path, options);
    }
    throw InvalidArgument("unknown format");
}

void write_program(const std::string& path, const Program& program, Format format, const WriteOptions& options) {
    switch (format) {
        case Format::json:
            write_file_atomically(path, [&](std::ostream& out) { write_json(out, program); });
            return;
        case Format::csv:
            write_file_atomically(path, [&](std::ostream& out) { write_csv(out, program); });
            return;
        case Format::gcode:
            write_file_atomically(path, [&](std::ostream& out) { write_gcode(out, program, options); });
            return;
        case Format::dxf:
            write_dxf(path, program);
            return;
    }
}

}  // namespace tpsmooth::io
