#pragma once
// Help and usage errors in the words of the domain: no CLI11 type names
// (TEXT, UINT, FLOAT:POSITIVE), labels (REQUIRED, Excludes) or set notation.

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

namespace tpsmooth::cli {

// The formatter of every command's --help: `--jobs N`, `--method paper|optimal`,
// `--feed NUMBER=400`, `(required)`, `(not with --at)`.
std::shared_ptr<CLI::Formatter> plain_formatter();

// CLI11's message for a usage error, reworded where it names its internals
// ("At Most 1 required but received 2", "Check x value in {a->0} OR {0} FAILED").
std::string plain_message(const CLI::ParseError& e);

}  // namespace tpsmooth::cli
