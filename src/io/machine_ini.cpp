#include "tpsmooth/io/machine_ini.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/core.h>

#include "tpsmooth/error.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "io/text_position.hpp"

namespace tpsmooth::io {
namespace {

using detail::trim_blanks;

struct Value {
    std::string text;
    int line = 0;
    int column = 0;
};

}  // namespace

feed::Machine read_machine_ini(std::string_view text, const std::string& file_name) {
    // "SECTION/KEY" -> value; LinuxCNC takes the first of repeated keys.
    std::map<std::string, Value> values;
    std::string section;
    int number = 0;
    detail::for_each_line(detail::without_bom(text), [&](std::string_view raw) {
        ++number;
        const std::string_view line = trim_blanks(raw);
        if (line.empty() || line.front() == '#' || line.front() == ';') return;
        const int indent = static_cast<int>(raw.find_first_not_of(" \t")) + 1;
        if (line.front() == '[') {
            const std::size_t close = line.find(']');
            if (close == std::string_view::npos)
                throw ParseError(file_name, number, indent, "section header without ']', expected [NAME]");
            section = std::string(line.substr(1, close - 1));
            return;
        }
        const std::size_t eq = line.find('=');
        if (eq == std::string_view::npos)
            throw ParseError(file_name, number, indent, "line without '=', expected KEY = VALUE");
        const std::string key = section + "/" + std::string(trim_blanks(line.substr(0, eq)));
        const std::string_view value = trim_blanks(line.substr(eq + 1));
        const int column = indent + static_cast<int>(value.data() - line.data());
        values.emplace(key, Value{std::string(value), number, column});
    });

    const auto number_of = [&](const std::string& key) -> std::optional<double> {
        const auto it = values.find(key);
        if (it == values.end()) return std::nullopt;
        const Value& v = it->second;
        double x = 0.0;
        const char* end = v.text.data() + v.text.size();
        const auto [ptr, ec] = std::from_chars(v.text.data(), end, x);
        if (ec != std::errc() || ptr != end || !std::isfinite(x) || !(x > 0.0))
            throw ParseError(file_name, v.line, v.column,
                             fmt::format("{} = {}, expected a positive number", key.substr(key.find('/') + 1), v.text));
        return x;
    };

    double unit = 1.0;  // machine units to mm
    if (const auto it = values.find("TRAJ/LINEAR_UNITS"); it != values.end()) {
        const std::string& u = it->second.text;
        if (u == "inch" || u == "in" || u == "imperial") {
            unit = 25.4;
        } else if (u == "mm" || u == "metric") {
            unit = 1.0;
        } else {
            throw ParseError(file_name, it->second.line, it->second.column,
                             fmt::format("LINEAR_UNITS = {}, expected mm or inch", u));
        }
    }
    feed::Machine m;
    const auto traj_velocity = number_of("TRAJ/MAX_LINEAR_VELOCITY");
    const auto traj_acceleration = number_of("TRAJ/MAX_LINEAR_ACCELERATION");
    const auto servo = number_of("EMCMOT/SERVO_PERIOD");
    const auto depth = number_of("TRAJ/ARC_BLEND_OPTIMIZATION_DEPTH");
    const char axes[3] = {'X', 'Y', 'Z'};
    for (int i = 0; i < 3; ++i) {
        const std::string axis = fmt::format("AXIS_{}/", axes[i]);
        const std::string joint = fmt::format("JOINT_{}/", i);
        const auto v = number_of(axis + "MAX_VELOCITY");
        const auto a = number_of(axis + "MAX_ACCELERATION");
        const auto vj = v ? v : number_of(joint + "MAX_VELOCITY");
        const auto aj = a ? a : number_of(joint + "MAX_ACCELERATION");
        if (!vj || !aj) {
            throw ParseError(file_name, 1, 1,
                             fmt::format("no [AXIS_{0}] (or [JOINT_{1}]) MAX_{2}, expected the {0} axis's limits",
                                         axes[i], i, vj ? "ACCELERATION" : "VELOCITY"));
        }
        m.axis_velocity[i] = *vj * unit;
        m.axis_acceleration[i] = *aj * unit;
    }
    // Without a [TRAJ] limit the axes alone bound the path.
    m.max_velocity = traj_velocity.value_or(m.axis_velocity.maxCoeff() / unit) * unit;
    m.max_acceleration = traj_acceleration.value_or(m.axis_acceleration.maxCoeff() / unit) * unit;
    m.servo_period = servo.value_or(1e6) * 1e-9;
    if (depth) m.lookahead = static_cast<int>(*depth);
    return m;
}

feed::Machine read_machine_ini_file(const std::string& path) { return read_machine_ini(read_file(path), path); }

}  // namespace tpsmooth::io
