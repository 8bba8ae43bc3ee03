#include "tpsmooth/io/gcode_time.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"

namespace tpsmooth::io {
namespace {

// Counts the distinct program lines of the moves it is given (dwells and
// queue stops aside).
struct MotionLines {
    std::vector<bool> seen;
    std::size_t count = 0;
    void add(const feed::Move& m) {
        if (m.kind == feed::MoveKind::dwell || m.kind == feed::MoveKind::stop || m.line == 0) return;
        if (m.line >= seen.size()) seen.resize(std::max(m.line + 1, 2 * seen.size()), false);
        if (!seen[m.line]) seen[m.line] = true, ++count;
    }
};

feed::ControllerTime stream_time(std::istream& in, const std::string& path, ReadOptions read,
                                 const feed::Machine& machine, std::size_t* motion_lines) {
    feed::LinuxcncTimer timer(machine);
    MotionLines lines;
    read.on_move = [&](const feed::Move& m) {
        timer.add(m);
        if (motion_lines) lines.add(m);
    };
    read_gcode(in, path, read, [](GcodeItem&&) {});  // streamed: no pass is held
    if (motion_lines) *motion_lines = lines.count;
    return timer.finish();
}

}  // namespace

feed::ControllerTime gcode_file_time(const std::string& path, ReadOptions read, const feed::Machine& machine,
                                     std::size_t* motion_lines) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path, fmt::format("cannot open ({})", std::strerror(errno)));
    return stream_time(in, path, std::move(read), machine, motion_lines);
}

feed::ControllerTime gcode_text_time(std::string_view text, const std::string& path, ReadOptions read,
                                     const feed::Machine& machine, std::size_t* motion_lines) {
    std::istringstream in{std::string(text)};
    return stream_time(in, path, std::move(read), machine, motion_lines);
}

}  // namespace tpsmooth::io
