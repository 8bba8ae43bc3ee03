// tpsmooth cases DIR: writes the five test cases of the paper's section 4
// (tpsmooth's own, built from the paper's descriptions) as JSON splines.
#include <filesystem>

#include <fmt/core.h>

#include "commands.hpp"
#include "tpsmooth/bspline/arc_length.hpp"
#include "tpsmooth/cases/paper_cases.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/format.hpp"

namespace tpsmooth::cli {

void register_cases(CLI::App& app, Action& action) {
    auto dir = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("cases", "Write the five test cases of the paper's section 4 as JSON splines");
    cmd->add_option("DIR", *dir, "Folder to write case1-simple.json ... case5-line.json into")->required();
    cmd->callback([dir, &action] {
        action = [dir] {
            std::error_code ec;
            std::filesystem::create_directories(*dir, ec);
            if (ec) throw IoError(*dir, fmt::format("cannot create the folder ({})", ec.message()));
            for (const cases::TestCase& c : cases::paper_cases()) {
                io::Program p;
                p.passes.emplace_back(c.path);
                const std::string path = (std::filesystem::path(*dir) / c.file_name).string();
                io::write_program(path, p, io::Format::json);
                const CurvatureStats k = curvature_stats(c.path);
                fmt::print("{}: {} — {} control points, length {:.2f} mm, curvature avg {:.6f} max {:.4f} /mm\n",
                           path, c.title, c.path.size(), arc_length(c.path), k.average, k.maximum);
            }
            return 0;
        };
    });
}

}  // namespace tpsmooth::cli
