// tpsmooth profile FILE [limits] [--dt 0.001] -o profile.csv: the planned
// motion sampled at a fixed period, t,s,v,a,j,x,y[,z].
#include <iostream>

#include <fmt/core.h>

#include "commands.hpp"
#include "input.hpp"
#include "limits_options.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/planner.hpp"
#include "tpsmooth/io/atomic_file.hpp"

namespace tpsmooth::cli {
namespace {

struct ProfileArgs {
    std::string file;
    std::string out;
    InputOptions input;
    feed::FeedLimits limits;
    feed::PlanOptions plan;
    double dt = 0.001;
    std::size_t pass = 0;  // 0: every pass, one after the other
};

void write_profile(std::ostream& os, const io::Program& program, const ProfileArgs& args) {
    bool three_d = false;
    for (std::size_t i = 0; i < program.passes.size(); ++i)
        if ((args.pass == 0 || args.pass == i + 1) && program.passes[i].path.dimension() == 3) three_d = true;
    os << (three_d ? "t,s,v,a,j,x,y,z\n" : "t,s,v,a,j,x,y\n");
    // Passes run one after the other, each rest to rest: t and s continue.
    double t0 = 0.0, s0 = 0.0;
    for (std::size_t i = 0; i < program.passes.size(); ++i) {
        if (args.pass != 0 && args.pass != i + 1) continue;
        const BSpline& path = program.passes[i].path;
        const feed::PlanResult r = feed::plan(path, args.limits, args.plan);
        const ArcLengthMap map(path);
        // The planner's arc length and the map's agree to tol::arc_length_rel;
        // scale so the last sample lands on the end point.
        const double scale = r.length > 0.0 ? map.length() / r.length : 1.0;
        for (const feed::ProfileSample& p : r.plan.sample(args.dt)) {
            const Vec3 x = path.eval(map.t_at(p.state.s * scale));
            os << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", t0 + p.t, s0 + p.state.s, p.state.v,
                              p.state.a, p.state.j, x.x(), x.y());
            if (three_d) os << fmt::format(",{:.9g}", x.z());
            os << '\n';
        }
        t0 += r.time;
        s0 += r.length;
    }
}

int run_profile(const ProfileArgs& args) {
    feed::validate(args.limits);
    const io::Program program = load(args.file, args.input);
    if (args.pass > program.passes.size())
        throw InvalidArgument(args.file, fmt::format("--pass {}, expected a pass from 1 to {}", args.pass,
                                                     program.passes.size()));
    if (args.out.empty() || args.out == "-") {
        write_profile(std::cout, program, args);
    } else {
        io::write_file_atomically(args.out, [&](std::ostream& os) { write_profile(os, program, args); });
    }
    return 0;
}

}  // namespace

void register_profile(CLI::App& app, Action& action) {
    auto args = std::make_shared<ProfileArgs>();
    CLI::App* cmd = app.add_subcommand("profile", "The planned motion sampled at a fixed period: t,s,v,a,j,x,y[,z]");
    cmd->add_option("FILE", args->file, "Input file (.json .csv .ngc .nc .gcode .tap .dxf)")->required()->check(input_file);
    cmd->add_option("-o,--output", args->out, "CSV file to write (default: standard output)");
    add_input_options(*cmd, args->input);
    add_limits_options(*cmd, args->limits);
    add_plan_options(*cmd, args->plan);
    cmd->add_option("--dt", args->dt, "Sampling period (s), a controller's servo cycle")
        ->check(positive_finite)
        ->capture_default_str();
    cmd->add_option("--pass", args->pass, "Only this pass (1-based; default every pass, one after the other)")
        ->check(whole_number_from(1));
    cmd->callback([args, &action] { action = [args] { return run_profile(*args); }; });
}

}  // namespace tpsmooth::cli
