#pragma once
// Options every command that reads a path shares, and loading with them.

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

// Validators shared by commands.
inline const auto positive_finite = CLI::Validator(
    [](std::string& s) -> std::string {
        double v = 0;
        try {
            std::size_t used = 0;
            v = std::stod(s, &used);
            if (used != s.size()) return "'" + s + "' is not a number";
        } catch (...) {
            return "'" + s + "' is not a number";
        }
        if (!(v > 0) || v == std::numeric_limits<double>::infinity()) return "'" + s + "' must be a positive finite number";
        return {};
    },
    "POSITIVE");

}  // namespace tpsmooth::cli
