#include "output.hpp"

#include <filesystem>
#include <cctype>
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
                                                        {"g5.2", io::GcodeStyle::g5_2},
                                                        {"arcs", io::GcodeStyle::arcs}};
    cmd.add_option("--gcode-style", options.write.gcode_style,
                   "G-code motion: auto (per pass, the form LinuxCNC's model runs fastest: G1, or arcs or helices where they are no slower), g1, g5 (G5 for XY passes, G1 for "
                   "3-D), g5.2 (NURBS blocks for XY passes), arcs (G2/G3 tangent arcs within the chord in the pass's plane, helices where it lies in none)")
        ->transform(CLI::Validator(
            [styles](std::string& s) -> std::string {
                std::string name = s;
                for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                const auto it = styles.find(name);
                if (it == styles.end()) return fmt::format("'{}', expected auto, g1, g5, g5.2 or arcs", s);
                s = std::to_string(static_cast<int>(it->second));
                return {};
            },
            ""))
        ->type_name("auto|g1|g5|g5.2|arcs");
    cmd.add_option("--chord", options.write.chord,
                   fmt::format("Largest distance of a G1 polyline or arc drawing from its spline (mm, >= {})", io::min_chord))
        ->check(positive_finite)
        ->check(at_least(io::min_chord, "mm, 1 nm: the finest chord"))
        ->capture_default_str();
    options.chord_option = cmd.get_option_no_throw("--chord");
    cmd.add_option("--controller", options.controller,
                   "The controller the G-code is for: linuxcnc (G1, G5 and G64 P Q as LinuxCNC 2.9 runs them "
                   "fastest; the default for .ngc), grbl or generic (G0-G3 only, G2/G3 arcs by default, no "
                   "path-control words; the default for other G-code extensions)")
        ->check(CLI::IsMember({"linuxcnc", "grbl", "generic"}).description(""))
        ->type_name("linuxcnc|grbl|generic");
    cmd.add_flag("--in-place", options.in_place, "Allow the output to replace the input file");
}

std::string OutputOptions::controller_for(const std::string& path) const {
    if (!controller.empty()) return controller;
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".ngc" ? "linuxcnc" : "generic";
}

void OutputOptions::settle_style(const std::string& path) {
    if (io::format_for(path, format, "--to") != io::Format::gcode || linuxcnc_output(path)) return;
    const io::GcodeStyle s = write.gcode_style;
    if (s == io::GcodeStyle::g5 || s == io::GcodeStyle::g5_2) {
        throw InvalidArgument(fmt::format("--gcode-style {} writes G5 curves, which a {} controller cannot run (Grbl, "
                                          "Fanuc, Haas and Mach3 have none), expected g1 or arcs (or --controller linuxcnc)",
                                          s == io::GcodeStyle::g5 ? "g5" : "g5.2", controller_for(path)));
    }
    if (s == io::GcodeStyle::automatic) write.gcode_style = io::GcodeStyle::arcs;
}

void check_not_overwriting_input(const std::string& in, const std::string& out, bool in_place) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!in_place && fs::exists(out, ec) && fs::equivalent(in, out, ec))
        throw InvalidArgument(out, "the output is the input file, expected another output file (or --in-place to "
                              "replace it)");
}

void save(const std::string& path, const io::Program& program, const OutputOptions& options) {
    io::write_program(path, program, io::format_for(path, options.format, "--to"), options.write);
}

}  // namespace tpsmooth::cli
