// Streaming whole programs: `tpsmooth smooth` on G-code reads, smooths and
// writes pass by pass (smooth::OrderedPipeline) and must write what the
// whole-program functions write; huge inputs fail cleanly.

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "support/programs.hpp"
#include "support/run_cli.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/gcode.hpp"
#include "tpsmooth/smooth/program.hpp"

using namespace tpsmooth;
namespace fs = std::filesystem;

namespace {

std::string smoothed_whole(const std::string& file, double R, const io::WriteOptions& w) {
    io::Program p = io::read_gcode(test::slurp(file), file);
    smooth::ProgramOptions o;
    o.smooth.tolerance = R;
    o.jobs = 1;
    o.chord = w.chord;
    o.chord_everywhere = w.gcode_style == io::GcodeStyle::g1 || w.gcode_style == io::GcodeStyle::automatic;
    o.blend = w.blend;
    o.style = w.gcode_style;
    o.controller = feed::Machine{};  // the CLI's default judge: LinuxCNC at --feed 400 --accel 4000
    o.servo_period = w.servo_period;
    smooth::smooth_program(p, o);
    std::ostringstream out;
    io::write_gcode(out, p, w);
    return out.str();
}

// The program with every pass written as programmed: its own lines, or,
// where they are not its alone (a NURBS block), its path exactly.
std::string as_programmed(const std::string& file, const io::WriteOptions& w) {
    io::Program p = io::read_gcode(test::slurp(file), file);
    for (io::Pass& pass : p.passes) pass.write_source = true;
    std::ostringstream out;
    io::write_gcode(out, p, w);
    return out.str();
}

}  // namespace

// Given every bundled program, when the CLI smooths it (streaming, 2 jobs)
// in the default style and as G5.2, then the file is byte for byte what
// read_gcode + smooth_program + write_gcode give.
TEST(ProgramStream, CliWritesWhatTheWholeProgramFunctionsWrite) {
    const fs::path dir = test::scratch_dir("program-stream");
    for (const std::string& file : test::bundled_programs()) {
        for (const char* style : {"auto", "g5.2"}) {
            SCOPED_TRACE(file + " " + style);
            const fs::path out = dir / "out.ngc";
            const auto r = test::run_cli(fmt::format("smooth '{}' -o '{}' -R 0.05 --jobs 2 --gcode-style {}", file,
                                                     out.string(), style));
            ASSERT_EQ(r.status, 0) << r.err;
            io::WriteOptions w;
            if (std::string(style) == "g5.2") w.gcode_style = io::GcodeStyle::g5_2;
            w.chord = w.blend = 0.05 / 10;  // the CLI's defaults: R/10 each
            w.servo_period = feed::Machine{}.servo_period;
            // Or, where LinuxCNC's model runs the result no faster as a whole,
            // the input itself, byte for byte.
            if (r.out.find("not faster as a whole: written as it was") != std::string::npos) {
                EXPECT_EQ(test::slurp(out), test::slurp(file));
            } else if (r.out.find("not faster as a whole: written as programmed") != std::string::npos) {
                // The input's passes as programmed, with G64 P Q around them.
                EXPECT_EQ(test::without_path_modes(test::slurp(out)), test::without_path_modes(as_programmed(file, w)));
            } else {
                EXPECT_EQ(test::slurp(out), smoothed_whole(file, 0.05, w));
            }
        }
    }
}

// Given a G-code file with a 10 MB line, then smooth exits with status 2 and
// FILE:LINE:COL at the line, without reading it all, and writes nothing.
TEST(ProgramStream, TenMegabyteLineIsAClearError) {
    const fs::path dir = test::scratch_dir("program-long-line");
    const fs::path in = dir / "long.ngc";
    {
        std::ofstream f(in, std::ios::binary);
        f << "G21 G90\n(" << std::string(10'000'000, 'x') << ")\nM2\n";
    }
    for (const char* command : {"smooth", "info"}) {
        SCOPED_TRACE(command);
        const fs::path out = dir / "out.ngc";
        const std::string args = std::string(command) == "smooth"
                                     ? fmt::format("smooth '{}' -o '{}' -R 0.05", in.string(), out.string())
                                     : fmt::format("info '{}'", in.string());
        const auto r = test::run_cli(args);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find(in.string() + ":2:65537: error: line longer than 65536 characters"), std::string::npos)
            << r.err;
        EXPECT_FALSE(fs::exists(out));
        EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1) << "no temporary left";
    }
}

// Given --max-memory 16 (MiB, 4096 moves per pass at 4 KiB a move) and a
// pass of 5000 moves, then smooth refuses it at its 4097th move with status
// 2 and writes nothing; a bound below 16 MiB is a usage error.
TEST(ProgramStream, MaxMemoryBoundsThePassSize) {
    const fs::path dir = test::scratch_dir("program-max-memory");
    const fs::path in = dir / "long-pass.ngc";
    {
        std::ofstream f(in, std::ios::binary);
        f << "G21 G90 G17\nG0 X0 Y0\nG1 Z-1 F100\nG1 X0.1 Y0 F600\n";
        for (int k = 2; k <= 5000; ++k) f << fmt::format("X{:.1f} Y{:.4f}\n", 0.1 * k, 0.002 * (k % 3));
        f << "G0 Z5\nM2\n";
    }
    const fs::path out = dir / "out.ngc";
    const auto r = test::run_cli(fmt::format("smooth '{}' -o '{}' -R 0.01 --max-memory 16", in.string(), out.string()));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(in.string() + ":4100:1: error: pass starting at line 4 has more than 4096 moves"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out));
    const auto bad = test::run_cli(fmt::format("smooth '{}' -o '{}' -R 0.01 --max-memory 1", in.string(), out.string()));
    EXPECT_EQ(bad.status, 2) << bad.err;
    EXPECT_NE(bad.err.find("--max-memory"), std::string::npos) << bad.err;
}

// Given tasks with and without work, then every `then` runs once, in
// submission order, for any number of threads; at most `window` tasks with
// work are in flight; a failing work is rethrown at its turn, after the
// thens before it.
TEST(ProgramStream, OrderedPipelineKeepsOrderWindowAndErrors) {
    for (int jobs : {1, 2, 3}) {
        SCOPED_TRACE(jobs);
        std::vector<int> order;
        std::atomic<int> running{0}, most{0};
        {
            smooth::OrderedPipeline pipeline(jobs, 4, 1000);
            for (int i = 0; i < 200; ++i) {
                if (i % 3 == 0) {
                    pipeline.submit({}, [&order, i] { order.push_back(i); });
                    continue;
                }
                pipeline.submit(
                    [&] {
                        const int now = ++running;
                        int seen = most.load();
                        while (now > seen && !most.compare_exchange_weak(seen, now)) {
                        }
                        --running;
                    },
                    [&order, i] { order.push_back(i); }, 10);
            }
            pipeline.finish();
        }
        ASSERT_EQ(order.size(), 200u);
        for (int i = 0; i < 200; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
        EXPECT_LE(most.load(), std::max(1, jobs));

        std::vector<int> before;
        try {
            smooth::OrderedPipeline pipeline(jobs, 4, 25);  // budget: two tasks of 10 bytes
            for (int i = 0; i < 50; ++i) {
                pipeline.submit([i] { if (i == 17 || i == 30) throw Error("task " + std::to_string(i)); },
                                [&before, i] { before.push_back(i); }, 10);
            }
            pipeline.finish();
            FAIL() << "no error";
        } catch (const Error& e) {
            EXPECT_STREQ(e.what(), "task 17");
        }
        ASSERT_EQ(before.size(), 17u);
        EXPECT_EQ(before.back(), 16);
    }
}
