#include "input.hpp"

namespace tpsmooth::cli {

void add_input_options(CLI::App& cmd, InputOptions& options) {
    cmd.add_option("--format", options.format, "Input format, overriding the extension: json, csv, gcode, dxf");
    cmd.add_option("--break-angle", options.read.break_angle_deg,
                   "G-code: split a pass at corners sharper than this (degrees)")
        ->check(CLI::Range(0.0, 180.0))
        ->capture_default_str();
}

io::Program load(const std::string& path, const InputOptions& options) {
    return io::read_program(path, io::format_for(path, options.format), options.read);
}

}  // namespace tpsmooth::cli
