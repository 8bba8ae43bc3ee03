// --controller: what the output may contain for each controller. LinuxCNC
// (.ngc by default) gets its path-control words around rewritten passes;
// grbl and generic (other G-code extensions by default) get G0-G3 only, as
// arcs, and no G5 style at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <fmt/core.h>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using tpsmooth::test::run_cli;
using tpsmooth::test::scratch_dir;
using tpsmooth::test::slurp;

namespace {

const std::string example = TPSMOOTH_SOURCE_DIR "/examples/programs/04_noisy_contour_2d.ngc";

std::string q(const fs::path& p) { return fmt::format("'{}'", p.string()); }

// The G codes of the lines tpsmooth wrote (those not in the input).
std::set<std::string> written_codes(const std::string& input, const std::string& output) {
    std::set<std::string> in_lines;
    std::istringstream in(input), out(output);
    for (std::string l; std::getline(in, l);) in_lines.insert(l);
    std::set<std::string> codes;
    const std::regex g(R"(G\d+(\.\d+)?)");
    for (std::string l; std::getline(out, l);) {
        if (in_lines.count(l) || l.starts_with("(")) continue;
        for (auto it = std::sregex_iterator(l.begin(), l.end(), g); it != std::sregex_iterator(); ++it)
            codes.insert(it->str());
    }
    return codes;
}

}  // namespace

TEST(ControllerOption, GrblAndGenericOutputsHaveOnlyG0ToG3Arcs) {
    const fs::path dir = scratch_dir("controller-option");
    for (const std::string& args : {"--controller grbl -o " + q(dir / "out.ngc"), std::string("-o ") + q(dir / "out.nc")}) {
        SCOPED_TRACE(args);
        fs::remove(dir / "out.ngc"), fs::remove(dir / "out.nc");
        const auto r = run_cli("smooth " + q(example) + " -R 0.05 " + args);
        ASSERT_EQ(r.status, 0) << r.err;
        const fs::path out = fs::exists(dir / "out.nc") ? dir / "out.nc" : dir / "out.ngc";
        const std::set<std::string> codes = written_codes(slurp(example), slurp(out));
        EXPECT_TRUE(codes.count("G3") || codes.count("G2")) << "no arcs written";
        for (const std::string& c : codes) EXPECT_TRUE(c == "G0" || c == "G1" || c == "G2" || c == "G3") << c;
    }
}

TEST(ControllerOption, LinuxcncOutputWrapsRewrittenPassesInItsBlending) {
    const fs::path dir = scratch_dir("controller-option-lcnc");
    const auto r = run_cli("smooth " + q(example) + " -R 0.05 -o " + q(dir / "out.ngc"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(written_codes(slurp(example), slurp(dir / "out.ngc")).count("G64"));
}

TEST(ControllerOption, G5StyleForAnotherControllerIsAUsageError) {
    const fs::path dir = scratch_dir("controller-option-g5");
    const auto r = run_cli("smooth " + q(example) + " -R 0.05 --gcode-style g5 -o " + q(dir / "out.nc"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("error: --gcode-style g5 writes G5 curves, which a generic controller cannot run"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.nc"));
    const auto lcnc = run_cli("smooth " + q(example) + " -R 0.05 --gcode-style g5 --controller linuxcnc -o " +
                              q(dir / "out.nc"));
    EXPECT_EQ(lcnc.status, 0) << lcnc.err;
}
