#pragma once
// Each subcommand registers its options on the CLI11 app and leaves the work
// to run after parsing in `action`, so that parse errors and run errors stay
// apart (main.cpp maps both to exit statuses).

#include <functional>

#include <CLI/CLI.hpp>

namespace tpsmooth::cli {

using Action = std::function<int()>;

void register_info(CLI::App& app, Action& action);
void register_eval(CLI::App& app, Action& action);
void register_convert(CLI::App& app, Action& action);
void register_analyze(CLI::App& app, Action& action);
void register_profile(CLI::App& app, Action& action);
void register_smooth(CLI::App& app, Action& action);
void register_cases(CLI::App& app, Action& action);
void register_bench(CLI::App& app, Action& action);

}  // namespace tpsmooth::cli
