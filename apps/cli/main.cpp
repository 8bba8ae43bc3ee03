// tpsmooth command line. The only place that catches the library's errors:
// bad input or usage -> message on stderr, exit 2; anything else -> internal
// error, exit 1.
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands.hpp"
#include "input.hpp"
#include "usage.hpp"
#include "tpsmooth/error.hpp"

namespace {

constexpr int exit_bad_input = 2;
constexpr int exit_internal = 1;

// CLI11's messages, on one line and in plain words, with the usual hint.
int usage_error(const CLI::App& app, const CLI::ParseError& e) {
    const std::string msg = tpsmooth::cli::plain_message(e);
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : app.get_subcommands()) sub = s;
    const std::string help = sub ? fmt::format("tpsmooth {} --help", sub->get_name()) : "tpsmooth --help";
    fmt::print(stderr, "tpsmooth: error: {} (see '{}')\n", msg, help);
    return exit_bad_input;
}

// A first argument that is neither a subcommand nor a top-level flag: CLI11
// would only say "A subcommand is required"; name what was given instead.
std::optional<std::string> unknown_first_argument(const CLI::App& app, int argc, char** argv) {
    if (argc < 2) return std::nullopt;
    const std::string first = argv[1];
    if (first == "-h" || first == "--help" || first == "--version") return std::nullopt;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
        if (sub->get_name() == first) return std::nullopt;
        names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!first.empty() && first.front() == '-')
        return fmt::format("unknown option '{}', expected a subcommand first ({})", first, names);
    return fmt::format("unknown subcommand '{}', expected one of {}", first, names);
}

// Every floating-point option rejects NaN and infinities: CLI11's Range checks
// let NaN through, and no option of tpsmooth means anything at infinity.
void require_finite_numbers(CLI::App& app) {
    for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        for (CLI::Option* opt : sub->get_options())
            if (opt->get_type_name().find("FLOAT") != std::string::npos) opt->check(tpsmooth::cli::finite_number);
}

// Smoothing a program allocates and frees the same large buffers for every
// pass (banded systems, vlim samples: megabytes each). By default glibc gives
// the freed top of the heap back to the kernel and takes fresh zeroed pages
// on the next pass: on a 10^5-line raster 81 000 page faults and ~11 % of the
// CPU. A top pad of 64 MiB keeps that much freed memory in the heap (2 800
// page faults); only pages in use count in the resident size.
void keep_freed_memory() {
#if defined(__GLIBC__)
    mallopt(M_TOP_PAD, 64 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
    keep_freed_memory();
    CLI::App app{"tpsmooth: smooth CNC tool paths inside their tolerance band, with a proof", "tpsmooth"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "tpsmooth 0.1.0");
    app.formatter(tpsmooth::cli::plain_formatter());  // before the subcommands, which take it over
    tpsmooth::cli::Action action;
    tpsmooth::cli::register_info(app, action);
    tpsmooth::cli::register_eval(app, action);
    tpsmooth::cli::register_convert(app, action);
    tpsmooth::cli::register_analyze(app, action);
    tpsmooth::cli::register_profile(app, action);
    tpsmooth::cli::register_smooth(app, action);
    tpsmooth::cli::register_cases(app, action);
    tpsmooth::cli::register_bench(app, action);
    require_finite_numbers(app);
    if (argc <= 1) {  // no arguments: what the commands are, not an error
        std::cout << app.help();
        return 0;
    }
    if (const auto unknown = unknown_first_argument(app, argc, argv)) {
        fmt::print(stderr, "tpsmooth: error: {} (see 'tpsmooth --help')\n", *unknown);
        return exit_bad_input;
    }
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
        // "FILE:LINE:COL: error: ..." or "PATH: error: ..."; without a place, the program's name.
        fmt::print(stderr, "{}: error: {}\n", e.where().empty() ? "tpsmooth" : e.where(), e.what());
        return exit_bad_input;
    } catch (const std::bad_alloc&) {
        fmt::print(stderr, "tpsmooth: error: out of memory\n");
        return exit_bad_input;
    } catch (const std::exception& e) {
        fmt::print(stderr, "tpsmooth: internal error: {}\n", e.what());
        return exit_internal;
    }
}
