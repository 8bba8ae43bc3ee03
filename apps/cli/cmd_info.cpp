// tpsmooth info FILE [--json]: what a file holds, pass by pass.
#include <iostream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "input.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/curvature/curvature.hpp"

namespace tpsmooth::cli {
namespace {

struct InfoArgs {
    std::string file;
    InputOptions input;
    bool json = false;
    int precision = 5;
};

int run_info(const InfoArgs& args) {
    const io::Program program = load(args.file, args.input);
    nlohmann::json passes = nlohmann::json::array();
    if (!args.json)
        fmt::print("{}: {} pass{}\n", args.file, program.passes.size(), program.passes.size() == 1 ? "" : "es");
    for (std::size_t i = 0; i < program.passes.size(); ++i) {
        const io::Pass& pass = program.passes[i];
        const BSpline& s = pass.path;
        const double length = arc_length(s);
        const CurvatureStats k = curvature_stats(s, args.precision);
        if (args.json) {
            passes.push_back({{"degree", s.degree()},
                              {"control_points", s.size()},
                              {"length", length},
                              {"curvature_avg", k.average},
                              {"curvature_max", k.maximum},
                              {"dimension", s.dimension()},
                              {"spans", s.span_count()},
                              {"curvature_max_t", k.t_at_maximum},
                              {"source_line", pass.source_line}});
        } else {
            const std::string line = pass.source_line ? fmt::format(" (line {})", pass.source_line) : "";
            fmt::print("pass {}{}: degree {}, {}-D, {} control points, {} span{}, length {:.6f} mm, "
                       "curvature avg {:.6g} /mm, max {:.6g} /mm at t = {:.6g}\n",
                       i + 1, line, s.degree(), s.dimension(), s.size(), s.span_count(),
                       s.span_count() == 1 ? "" : "s", length, k.average, k.maximum, k.t_at_maximum);
        }
    }
    if (args.json) std::cout << nlohmann::json{{"passes", passes}}.dump(2) << '\n';
    return 0;
}

}  // namespace

void register_info(CLI::App& app, Action& action) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* cmd = app.add_subcommand("info", "Passes, degree, control points, spans, length and curvature per pass");
    cmd->add_option("FILE", args->file, "Input file (.json .csv .ngc .nc .gcode .tap .dxf)")->required()->check(input_file);
    add_input_options(*cmd, args->input);
    cmd->add_flag("--json", args->json, "Print one JSON object instead of text");
    cmd->add_option("--precision", args->precision, "Curvature samples per knot span for the average")
        ->check(CLI::Range(1, 1000).description(""))
        ->capture_default_str();
    cmd->callback([args, &action] { action = [args] { return run_info(*args); }; });
}

}  // namespace tpsmooth::cli
