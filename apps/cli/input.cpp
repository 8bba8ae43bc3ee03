#include "input.hpp"

#include <filesystem>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fmt/core.h>

namespace tpsmooth::cli {

void add_input_options(CLI::App& cmd, InputOptions& options) {
    cmd.add_option("--format", options.format, "Input format, overriding the extension: json, csv, gcode, dxf")
        ->check(format_name_check);
    cmd.add_option("--break-angle", options.read.break_angle_deg,
                   "G-code: split a pass at corners sharper than this (degrees)")
        ->check(CLI::Range(0.0, 180.0).description(""))
        ->capture_default_str();
}

std::string check_number(const std::string& s, NumberCheck check) {
    // strtod, not stod: it reports overflow through errno instead of throwing.
    const char* begin = s.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (s.empty() || end != begin + s.size() || std::isspace(static_cast<unsigned char>(s.front())))
        return fmt::format("'{}' is not a number", s);
    const bool positive = check == NumberCheck::positive_finite;
    const char* expected = positive ? "a positive finite number" : "a finite number";
    if (errno == ERANGE && std::isinf(v)) return fmt::format("'{}' is out of range, expected {}", s, expected);
    if (!std::isfinite(v)) return fmt::format("'{}' is not finite, expected {}", s, expected);
    if (positive && !(v > 0)) return fmt::format("'{}' must be a positive finite number", s);
    return {};
}

CLI::Validator at_least(double min, const std::string& why) {
    return CLI::Validator(
        [min, why](std::string& s) -> std::string {
            if (std::strtod(s.c_str(), nullptr) >= min) return {};
            return fmt::format("'{}' is below {}, expected at least {} ({})", s, min, min, why);
        },
        "");
}

CLI::Validator whole_number_from(unsigned long long min) {
    return CLI::Validator(
        [min](std::string& s) -> std::string {
            errno = 0;
            const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
            if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE || v < min)
                return fmt::format("'{}', expected a whole number of at least {}", s, min);
            return {};
        },
        "");
}

namespace {

// A file path that is not '-' (refused with `dash`, why) nor a folder.
CLI::Validator file_path(std::string dash) {
    return CLI::Validator(
        [dash = std::move(dash)](std::string& s) -> std::string {
            std::error_code ec;
            if (s == "-") return dash;
            if (std::filesystem::is_directory(s, ec)) return fmt::format("'{}' is a directory, expected a file", s);
            return {};
        },
        "FILE");
}

}  // namespace

const CLI::Validator input_file = file_path(
    "'-' (standard input) is not read: a program is read twice (smoothed, then timed), expected the name of a file");
const CLI::Validator output_file = file_path(
    "'-' (standard output) is not written: the output goes to a file whole, then replaces it (never a partial one), "
    "expected the name of a file");

// The folder a file is to be written into exists (checked before any output is written).
const CLI::Validator in_existing_folder(
    [](std::string& s) -> std::string {
        std::error_code ec;
        const auto parent = std::filesystem::path(s).parent_path();
        if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
            return fmt::format("'{}': its folder '{}' does not exist, expected an existing folder", s, parent.string());
        return {};
    },
    "PATH");

const CLI::Validator format_name_check(
    [](std::string& s) -> std::string {
        if (io::format_from_name(s)) return {};
        return fmt::format("unknown format '{}', expected json, csv, gcode or dxf", s);
    },
    "FORMAT");

io::Program load(const std::string& path, const InputOptions& options) {
    return io::read_program(path, io::format_for(path, options.format), options.read);
}

}  // namespace tpsmooth::cli
