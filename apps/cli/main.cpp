// tpsmooth command line. The only place that catches the library's errors:
// bad input or usage -> message on stderr, exit 2; anything else -> internal
// error, exit 1.
#include <cstdio>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands.hpp"
#include "tpsmooth/error.hpp"

namespace {

constexpr int exit_bad_input = 2;
constexpr int exit_internal = 1;

// CLI11's messages, on one line, with the usual hint.
int usage_error(const CLI::App& app, const CLI::ParseError& e) {
    std::string msg = e.what();
    for (char& c : msg)
        if (c == '\n') c = ' ';
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : app.get_subcommands()) sub = s;
    const std::string help = sub ? fmt::format("tpsmooth {} --help", sub->get_name()) : "tpsmooth --help";
    fmt::print(stderr, "tpsmooth: error: {} (see '{}')\n", msg, help);
    return exit_bad_input;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"tpsmooth: smooth CNC tool paths inside their tolerance band, with a proof", "tpsmooth"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "tpsmooth 0.1.0");
    tpsmooth::cli::Action action;
    tpsmooth::cli::register_info(app, action);
    tpsmooth::cli::register_eval(app, action);
    tpsmooth::cli::register_convert(app, action);
    tpsmooth::cli::register_analyze(app, action);
    tpsmooth::cli::register_profile(app, action);
    tpsmooth::cli::register_smooth(app, action);
    tpsmooth::cli::register_cases(app, action);
    tpsmooth::cli::register_bench(app, action);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return usage_error(app, e);
    }
    try {
        return action ? action() : 0;
    } catch (const tpsmooth::Error& e) {
        std::fflush(stdout);
        fmt::print(stderr, "{}\n", e.what());
        return exit_bad_input;
    } catch (const std::bad_alloc&) {
        fmt::print(stderr, "tpsmooth: error: out of memory\n");
        return exit_bad_input;
    } catch (const std::exception& e) {
        fmt::print(stderr, "tpsmooth: internal error: {}\n", e.what());
        return exit_internal;
    }
}
