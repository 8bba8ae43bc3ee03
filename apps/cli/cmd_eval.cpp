// tpsmooth eval FILE (--samples N | --at t1,t2,...) [--pass K]: points,
// derivatives and curvature as CSV.
#include <cstdio>
#include <iostream>

#include <fmt/core.h>

#include "commands.hpp"
#include "input.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth::cli {
namespace {

struct EvalArgs {
    std::string file;
    InputOptions input;
    std::size_t samples = 0;
    std::vector<double> at;
    std::size_t pass = 1;
};

int run_eval(const EvalArgs& args) {
    const io::Program program = load(args.file, args.input);
    if (args.pass < 1 || args.pass > program.passes.size())
        throw InvalidArgument(args.file, fmt::format("--pass {}, expected a pass from 1 to {}", args.pass,
                                                     program.passes.size()));
    const BSpline& s = program.passes[args.pass - 1].path;
    std::vector<double> ts = args.at;
    if (args.samples > 0) {
        ts.clear();
        for (std::size_t i = 0; i < args.samples; ++i) {
            const double f = args.samples == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(args.samples - 1);
            ts.push_back(i + 1 == args.samples && args.samples > 1 ? s.t_max() : s.t_min() + f * (s.t_max() - s.t_min()));
        }
    }
    for (double t : ts)
        if (!(t >= s.t_min() && t <= s.t_max()))
            throw InvalidArgument(args.file, fmt::format("--at {}, expected parameters in [{}, {}]", t, s.t_min(),
                                                         s.t_max()));
    const bool three = s.dimension() == 3;
    std::string out = three ? "t,x,y,z,dx,dy,dz,ddx,ddy,ddz,curvature\n" : "t,x,y,dx,dy,ddx,ddy,curvature\n";
    for (double t : ts) {
        const auto d = s.derivatives(t, 2);
        const double k = curvature(s, t);
        if (three)
            out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", t, d[0].x(), d[0].y(), d[0].z(), d[1].x(),
                               d[1].y(), d[1].z(), d[2].x(), d[2].y(), d[2].z(), k);
        else
            out += fmt::format("{},{},{},{},{},{},{},{}\n", t, d[0].x(), d[0].y(), d[1].x(), d[1].y(), d[2].x(),
                               d[2].y(), k);
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    return 0;
}

}  // namespace

void register_eval(CLI::App& app, Action& action) {
    auto args = std::make_shared<EvalArgs>();
    CLI::App* cmd = app.add_subcommand(
        "eval", "Point, first and second derivative and curvature at parameters, as CSV on stdout");
    cmd->add_option("FILE", args->file, "Input file")->required()->check(input_file);
    add_input_options(*cmd, args->input);
    auto* samples = cmd->add_option("--samples", args->samples,
                                    "N parameter-uniform samples over the whole spline, both ends included")
                        ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}).description(""));
    auto* at = cmd->add_option("--at", args->at, "Comma-separated parameters t1,t2,...")->delimiter(',');
    samples->excludes(at);
    cmd->add_option("--pass", args->pass, "Which pass (1-based)")
        ->check(whole_number_from(1))
        ->capture_default_str();
    cmd->callback([args, &action, samples, at] {
        if (samples->count() == 0 && at->count() == 0)
            throw CLI::RequiredError("one of --samples N or --at t1,t2,...");
        action = [args] { return run_eval(*args); };
    });
}

}  // namespace tpsmooth::cli
