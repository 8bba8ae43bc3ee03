#pragma once
// What every fuzz target checks. A reader may reject any input, but only by
// throwing tpsmooth::Error (the CLI turns it into FILE:LINE:COL, status 2);
// anything else escaping a target (std::out_of_range, bad_alloc, a crash, a
// sanitizer report) is a bug, and so is a program that breaks the model's
// invariants. Violations abort, which libFuzzer records as a crash.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "tpsmooth/io/program.hpp"

namespace tpsmooth::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

[[noreturn]] inline void violated(const std::string& what) {
    std::fprintf(stderr, "fuzz invariant violated: %s\n", what.c_str());
    std::abort();
}

template <class... Args>
[[noreturn]] void violated_fmt(fmt::format_string<Args...> format, Args&&... args) {
    violated(fmt::format(format, std::forward<Args>(args)...));
}

// Runs `read`; a tpsmooth::Error is a clean rejection (returns false).
template <class Read>
bool accepted(Read&& read) {
    try {
        read();
        return true;
    } catch (const tpsmooth::Error&) {
        return false;
    }
}

inline void check_spline(const BSpline& s, const std::string& what) {
    for (const Vec3& p : s.control_points())
        if (!p.allFinite()) violated(what + ": control point not finite");
    for (double k : s.knots())
        if (!std::isfinite(k)) violated(what + ": knot not finite");
    if (!(s.t_min() < s.t_max())) violated(what + ": empty parameter range");
}

// What a reader promises: finite splines with a parameter range, and an
// item list (G-code) that refers to every pass exactly once, in order.
inline void check_program(const io::Program& program) {
    // Only G-code (which keeps its other lines) may hold no feed pass at all.
    if (program.passes.empty() && program.items.empty()) violated("reader accepted a program without passes");
    for (const io::Pass& pass : program.passes) {
        check_spline(pass.path, "pass path");
        if (pass.programmed) {
            check_spline(*pass.programmed, "programmed path");
            if (pass.programmed->t_min() != pass.path.t_min() || pass.programmed->t_max() != pass.path.t_max())
                violated("programmed path and pass path on different parameter ranges");
        }
        if (!(pass.programmed_error >= 0.0) || !std::isfinite(pass.programmed_error))
            violated("programmed_error not a finite non-negative number");
    }
    if (program.items.empty()) return;
    std::size_t refs = 0;
    for (const auto& item : program.items) {
        if (const auto* ref = std::get_if<io::PassRef>(&item)) {
            if (ref->index != refs) violated("pass references out of order");
            ++refs;
        }
    }
    if (refs != program.passes.size()) violated("items do not refer to every pass once");
}

// What a writer promises: its own output reads back.
template <class Write, class Read>
void check_written_reads_back(const io::Program& program, Write&& write, Read&& read) {
    std::ostringstream out;
    write(out, program);
    const std::string text = out.str();
    try {
        const io::Program again = read(text);
        if (again.passes.size() != program.passes.size()) violated("written program reads back with another pass count");
    } catch (const tpsmooth::Error& e) {
        violated(std::string("written program does not read back: ") + e.what() + "\n--- written:\n" + text);
    }
}

// A reader target: read, check the program, write it and read it back.
template <class Read, class Write>
int read_write_read(const std::uint8_t* data, std::size_t size, Read&& read, Write&& write) {
    io::Program program;
    if (!accepted([&] { program = read(as_text(data, size)); })) return 0;
    check_program(program);
    check_written_reads_back(program, write, read);
    return 0;
}

}  // namespace tpsmooth::fuzz
