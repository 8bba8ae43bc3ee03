// tpsmooth convert IN OUT: read any format, write any format.
#include <filesystem>

#include <fmt/core.h>

#include "commands.hpp"
#include "input.hpp"
#include "output.hpp"

namespace tpsmooth::cli {
namespace {

struct ConvertArgs {
    std::string in;
    std::string out;
    InputOptions input;
    OutputOptions output;
};

int run_convert(const ConvertArgs& args) {
    check_not_overwriting_input(args.in, args.out, args.output.in_place);
    const io::Program program = load(args.in, args.input);
    OutputOptions output = args.output;
    output.settle_style(args.out);
    save(args.out, program, output);
    fmt::print(stderr, "{}: wrote {} pass{}\n", args.out, program.passes.size(),
               program.passes.size() == 1 ? "" : "es");
    return 0;
}

}  // namespace

void register_convert(CLI::App& app, Action& action) {
    auto args = std::make_shared<ConvertArgs>();
    CLI::App* cmd = app.add_subcommand("convert", "Read a path in any format and write it in any format");
    cmd->add_option("IN", args->in, "Input file")->required()->check(input_file);
    cmd->add_option("OUT", args->out, "Output file (format from its extension, or --to)")->required()->check(output_file);
    add_input_options(*cmd, args->input);
    add_output_options(*cmd, args->output);
    cmd->callback([args, &action] { action = [args] { return run_convert(*args); }; });
}

}  // namespace tpsmooth::cli
