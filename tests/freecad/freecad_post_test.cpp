// The FreeCAD post-processor (freecad/tpsmooth_post.py) in FreeCAD itself:
// freecadcmd (Debian's FreeCAD 0.20) runs tests/freecad/make_job_and_post.py,
// which makes a CAM job on a box with filleted corners and a filleted pocket
// (a profile and a pocket op), posts it with FreeCAD's LinuxCNC post (the
// reference) and with the tpsmooth post as a Job's post-processor, and calls
// the post as it fails. Then: LinuxCNC's rs274 accepts the output, LinuxCNC's
// own geometry of it lies within R of the reference's (and covers it but at
// rounded corners), and its comment block on top gives what `tpsmooth
// smooth --json` says of the reference.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/corpus.hpp"
#include "support/preview_geometry.hpp"
#include "support/rs274.hpp"
#include "support/run_cli.hpp"

namespace fs = std::filesystem;
using namespace tpsmooth::test;

namespace {

constexpr double R = 0.05;  // the post's --tolerance here, mm
const std::string post_args = "--tolerance 0.05 --style auto";
const fs::path freecadcmd = "/usr/bin/freecadcmd";
const fs::path source = TPSMOOTH_SOURCE_DIR;

struct FreecadRun {
    int status = -1;
    fs::path work;
    std::string log;  // freecadcmd's output, shown when a check fails
    nlohmann::json results;
};

// One freecadcmd run per test process (each test runs in its own process).
const FreecadRun& freecad_run() {
    static const FreecadRun run = [] {
        FreecadRun r;
        r.work = scratch_dir("freecad-post");
        fs::create_directories(r.work / "home");  // FreeCAD's settings stay in the test's folder
        const std::string cmd = "cd '" + r.work.string() + "' && HOME='" + (r.work / "home").string() +
                                "' QT_QPA_PLATFORM=offscreen PYTHONDONTWRITEBYTECODE=1 TPSMOOTH_FREECAD_WORK='" + r.work.string() +
                                "' TPSMOOTH_POST_DIR='" + (source / "freecad").string() + "' TPSMOOTH='" TPSMOOTH_CLI
                                "' TPSMOOTH_POST_ARGS='" + post_args + "' timeout 600 " + freecadcmd.string() + " '" +
                                (source / "tests" / "freecad" / "make_job_and_post.py").string() +
                                "' >freecadcmd.log 2>&1 </dev/null";
        const int raw = std::system(cmd.c_str());
        r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        r.log = slurp(r.work / "freecadcmd.log");
        if (fs::exists(r.work / "results.json")) r.results = nlohmann::json::parse(slurp(r.work / "results.json"));
        return r;
    }();
    return run;
}

// The run, asserted to have finished; its folder.
#define ASSERT_FREECAD_RAN(run)                                                                               \
    ASSERT_TRUE(fs::exists(freecadcmd)) << freecadcmd << " is missing: apt-get install freecad (make deps-test)"; \
    ASSERT_EQ((run).status, 0) << "freecadcmd:\n" << (run).log;                                               \
    ASSERT_TRUE((run).results.is_object()) << "freecadcmd wrote no results.json:\n" << (run).log

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

// A program's lines but the LinuxCNC post's time stamp.
std::vector<std::string> without_output_time(const std::vector<std::string>& lines) {
    std::vector<std::string> out;
    for (const std::string& l : lines)
        if (l.rfind("(Output Time:", 0) != 0) out.push_back(l);
    return out;
}

std::string fixed(double value, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    return buf;
}

TEST(FreecadPost, FoundAsAJobsPostProcessorAndWritesWhatItReturns) {
    const FreecadRun& run = freecad_run();
    ASSERT_FREECAD_RAN(run);
    const auto& available = run.results["available"];
    EXPECT_NE(std::find(available.begin(), available.end(), "tpsmooth"), available.end()) << available.dump();
    EXPECT_EQ(fs::canonical(run.results["loaded_from"].get<std::string>()),
              fs::canonical(source / "freecad" / "tpsmooth_post.py"));
    EXPECT_TRUE(run.results["returned_what_it_wrote"]) << run.log;
    EXPECT_TRUE(run.results["to_stdout"]) << "filename '-' returns the same program";
    EXPECT_TRUE(run.results["wrote_no_dash_file"]);
}

TEST(FreecadPost, Rs274AcceptsTheOutput) {
    const FreecadRun& run = freecad_run();
    ASSERT_FREECAD_RAN(run);
    for (const char* name : {"reference.ngc", "smoothed.ngc"}) {
        const std::string cmd = "cd '" + run.work.string() + "' && timeout 300 /usr/bin/rs274 -t '" +
                                (corpus_dir / "tools.tbl").string() + "' -g '" + (run.work / name).string() +
                                "' canon.txt </dev/null >rs274.out 2>rs274.err";
        const int raw = system_one_rs274(cmd);
        const std::string err = slurp(run.work / "rs274.err");
        EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << name << ": " << err;
        EXPECT_EQ(err, "executing\n") << name;
        EXPECT_NE(slurp(run.work / "canon.txt").find("STRAIGHT_FEED"), std::string::npos) << name;
    }
}

TEST(FreecadPost, LiesWithinROfFreecadsOwnProgram) {
    const FreecadRun& run = freecad_run();
    ASSERT_FREECAD_RAN(run);
    const auto reference = feed_segments(preview_dump(run.work / "reference.ngc", run.work));
    const auto smoothed = feed_segments(preview_dump(run.work / "smoothed.ngc", run.work));
    ASSERT_GT(reference.size(), 20u);
    ASSERT_GT(smoothed.size(), 20u);
    const SegmentGrid grid(reference, 2 * R);
    EXPECT_LE(largest_distance(smoothed, grid, R / 20), R + 1e-6);
    // Nothing of FreeCAD's path is left out, but where a corner was rounded within R.
    EXPECT_LE(uncovered_beyond_rounding(reference, smoothed, R, R / 20), 1e-6);
}

TEST(FreecadPost, CommentBlockOnTopGivesTpsmoothsSummary) {
    const FreecadRun& run = freecad_run();
    ASSERT_FREECAD_RAN(run);
    // What the command makes of FreeCAD's program with the post's arguments.
    const fs::path cli_out = run.work / "cli.ngc";
    const CliResult cli = run_cli("smooth '" + (run.work / "reference.ngc").string() + "' -o '" + cli_out.string() +
                                  "' --tolerance 0.05 --gcode-style auto --json");
    ASSERT_EQ(cli.status, 0) << cli.err;
    const nlohmann::json report = nlohmann::json::parse(cli.out);
    const auto& time = report["program_time"];

    const std::vector<std::string> lines = lines_of(slurp(run.work / "smoothed.ngc"));
    std::size_t block = 0;
    while (block < lines.size() && lines[block].rfind("(tpsmooth: ", 0) == 0) {
        const std::string& l = lines[block];
        EXPECT_EQ(l.back(), ')') << l;
        EXPECT_EQ(l.find_first_of("()", 1), l.size() - 1) << "one comment, nothing nested: " << l;
        ++block;
    }
    ASSERT_GE(block, 4u) << "the block is on top";
    const std::vector<std::string> body(lines.begin() + static_cast<long>(block), lines.end());
    EXPECT_EQ(body.front(), "(Exported by FreeCAD)");
    EXPECT_EQ(without_output_time(body), without_output_time(lines_of(slurp(cli_out))))
        << "after the block: tpsmooth's program";
    EXPECT_NE(without_output_time(body), without_output_time(lines_of(slurp(run.work / "reference.ngc"))))
        << "something was smoothed";

    std::string text;
    for (std::size_t i = 0; i < block; ++i) text += lines[i] + "\n";
    std::size_t kept = 0;
    for (const auto& p : report["passes"]) kept += p["unchanged"].get<bool>() ? 1 : 0;
    const std::size_t smoothed = report["passes"].size() - kept;
    EXPECT_GT(smoothed, 0u);
    EXPECT_NE(text.find("(tpsmooth: R = 0.05 mm, style auto: " + std::to_string(smoothed) + " passes smoothed, " +
                        std::to_string(kept) + " kept as programmed, 0 corners rounded)"),
              std::string::npos)
        << text;
    // FreeCAD writes no G64 P: LinuxCNC blends its moves without a bound, so
    // the time to beat is the program's within R.
    ASSERT_TRUE(time.contains("within_band")) << time.dump();
    const double within = time["within_band"], after = time["after"];
    EXPECT_LT(after, within);
    EXPECT_NE(text.find("(tpsmooth: time on the LinuxCNC model " + fixed(time["before"], 3) + " s as programmed"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("(tpsmooth: time within R " + fixed(within, 3) + " s -> " + fixed(after, 3) + " s, saved " +
                        fixed(within - after, 3) + " s = " + fixed(100 * (within - after) / within, 2) + " %)"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("(tpsmooth: motion lines " + std::to_string(time["motion_lines_before"].get<int>()) + " -> " +
                        std::to_string(time["motion_lines_after"].get<int>()) + ")"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("(tpsmooth: deviation from the programmed path " + fixed(report["deviation_programmed"], 4) +
                        " mm, certified"),
              std::string::npos)
        << text;
}

TEST(FreecadPost, FailsSayingWhyAndLeavesTheFileAsItWas) {
    const FreecadRun& run = freecad_run();
    ASSERT_FREECAD_RAN(run);
    const auto& failing = run.results["failing"];
    ASSERT_EQ(failing.size(), 3u) << failing.dump();
    for (const auto& [name, call] : failing.items()) {
        EXPECT_TRUE(call["returned"].is_null()) << name;
        EXPECT_EQ(call["file"], "(left as it was)\n") << name;
    }
    EXPECT_NE(run.log.find("tpsmooth post: tpsmooth not found"), std::string::npos) << run.log;
    EXPECT_NE(run.log.find("exited with 2:\ntpsmooth: error: --machine"), std::string::npos) << run.log;
    EXPECT_NE(run.log.find("tpsmooth post: bad post arguments: " + post_args + " --style g7"), std::string::npos)
        << run.log;
}

}  // namespace
