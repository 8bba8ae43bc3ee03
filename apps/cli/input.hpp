#pragma once
// Options every command that reads a path shares, and loading with them.

#include <limits>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "tpsmooth/io/format.hpp"

namespace tpsmooth::cli {

struct InputOptions {
    std::optional<std::string> format;  // overrides the extension
    io::ReadOptions read;
};

void add_input_options(CLI::App& cmd, InputOptions& options);
io::Program load(const std::string& path, const InputOptions& options);

// Validators shared by commands. CLI11's own Range lets NaN through (every
// comparison with NaN is false), and a number out of double's range (1e400)
// is not "not a number": both get messages of their own here.
enum class NumberCheck { finite, positive_finite };
std::string check_number(const std::string& s, NumberCheck check);

inline const auto positive_finite = CLI::Validator(
    [](std::string& s) { return check_number(s, NumberCheck::positive_finite); }, "POSITIVE");
inline const auto finite_number =
    CLI::Validator([](std::string& s) { return check_number(s, NumberCheck::finite); }, "");
// A number of at least `min` (after positive_finite): finer values of an
// option only multiply the work without bound. `why` ends the message.
CLI::Validator at_least(double min, const std::string& why);
// A whole number of at least `min` in decimal digits (a std::size_t option
// would otherwise take "-1" as 2^64 - 1).
CLI::Validator whole_number_from(unsigned long long min);
// An input file: not '-' or a folder (a missing one is told where it is opened).
extern const CLI::Validator input_file;
// An output file: not '-' or a folder.
extern const CLI::Validator output_file;
// A path whose folder exists: checked before anything is written, so that a
// failing --report or --svg leaves no output behind.
extern const CLI::Validator in_existing_folder;
// A format name json, csv, gcode (ngc, nc, tap) or dxf, as --format and --to take.
extern const CLI::Validator format_name_check;

}  // namespace tpsmooth::cli
