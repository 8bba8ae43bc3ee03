#pragma once
// Options every command that writes a path shares, and saving with them.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::cli {

struct OutputOptions {
    std::optional<std::string> format;  // --to: overrides the extension
    io::WriteOptions write;
    bool in_place = false;
    // --controller linuxcnc|grbl|generic; empty: linuxcnc for .ngc, generic for other G-code.
    std::string controller;
    const CLI::Option* chord_option = nullptr;  // --chord, to tell whether it was given
    bool chord_given() const { return chord_option != nullptr && chord_option->count() > 0; }

    // The controller a G-code output `path` is written for.
    std::string controller_for(const std::string& path) const;
    // Whether the output may carry LinuxCNC's own words (G64 P Q, G5, G5.2).
    bool linuxcnc_output(const std::string& path) const { return controller_for(path) == "linuxcnc"; }
    // Settles the style for the controller: arcs (G2/G3 and G1) unless one
    // was asked, for controllers other than LinuxCNC; throws Error for a G5
    // style there. (Their outputs get no G64 either: write.blend stays 0.)
    void settle_style(const std::string& path);
};

void add_output_options(CLI::App& cmd, OutputOptions& options);

// Throws Error when `out` names the same file as `in` and in_place is off:
// an input is never overwritten by accident.
void check_not_overwriting_input(const std::string& in, const std::string& out, bool in_place);

// Writes atomically (temporary file + rename).
void save(const std::string& path, const io::Program& program, const OutputOptions& options);

}  // namespace tpsmooth::cli
