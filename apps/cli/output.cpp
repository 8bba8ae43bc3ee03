#include "output.hpp"

#include <filesystem>
#include <map>

#include <fmt/core.h>

#include "input.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth::cli {

void add_output_options(CLI::App& cmd, OutputOptions& options) {
    cmd.add_option("--to", options.format, "Output format, overriding the extension: json, csv, gcode, dxf")
        ->check(format_name_check);
    const std::map<std::string, io::GcodeStyle> styles{{"auto", io::GcodeStyle::automatic},
                                                        {"g1", io::GcodeStyle::g1},
                                                        {"g5", io::GcodeStyle::g5},
                                                        {"g5.2", io::GcodeStyle::g5_2}};
    cmd.add_option("--gcode-style", options.write.gcode_style,
                   "G-code motion: auto (the form LinuxCNC runs fastest: G1), g1, g5 (G5 for XY passes, G1 for "
                   "3-D), g5.2 (NURBS blocks for XY passes)")
        ->transform(CLI::CheckedTransformer(styles, CLI::ignore_case).description("auto, g1, g5 or g5.2"))
        ->type_name("STYLE");
    cmd.add_option("--chord", options.write.chord,
                   fmt::format("Largest distance of a G1 polyline from its spline (mm, >= {})", io::min_chord))
        ->check(positive_finite)
        ->check(at_least(io::min_chord, "mm, 1 nm: the finest chord"))
        ->capture_default_str();
    options.chord_option = cmd.get_option_no_throw("--chord");
    cmd.add_flag("--in-place", options.in_place, "Allow the output to replace the input file");
}

void check_not_overwriting_input(const std::string& in, const std::string& out, bool in_place) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!in_place && fs::exists(out, ec) && fs::equivalent(in, out, ec))
        throw Error(fmt::format("{}: error: the output is the input file, expected another output file "
                                "(or --in-place to replace it)",
                                out));
}

void save(const std::string& path, const io::Program& program, const OutputOptions& options) {
    io::write_program(path, program, io::format_for(path, options.format, "--to"), options.write);
}

}  // namespace tpsmooth::cli
