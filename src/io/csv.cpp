#include "tpsmooth/io/csv.hpp"

#include <cmath>
#include <ostream>
#include <string>

#include <fmt/core.h>

#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/error.hpp"
#include "io/numbers.hpp"
#include "io/text_position.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io {
namespace {

using detail::trim_blanks;

struct Field {
    std::string_view text;
    int column;  // 1-based
};

std::vector<Field> split_fields(std::string_view line) {
    std::vector<Field> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        const std::string_view raw = line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
        std::size_t lead = 0;
        while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
        out.push_back({trim_blanks(raw), static_cast<int>(start + lead) + 1});
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    return out;
}

struct Block {
    std::vector<Vec3> points;
    int first_line = 0;
};

}  // namespace

Program read_csv(std::string_view text, const std::string& file) {
    text = detail::without_bom(text);
    std::vector<Block> blocks;
    Block cur;
    std::size_t dim = 0;
    int line_no = 0;
    bool seen_data = false;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t nl = text.find('\n', pos);
        const std::string_view line = trim_blanks(text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos));
        ++line_no;
        pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
        if (!line.empty() && line.front() == '#') continue;
        if (line.empty()) {
            if (!cur.points.empty()) blocks.push_back(std::move(cur));
            cur = Block{};
            continue;
        }
        const auto fields = split_fields(line);
        // A header is a first line whose first field is not a number.
        if (!seen_data && blocks.empty() && cur.points.empty() && !detail::parse_real(fields.front().text)) {
            seen_data = true;
            continue;
        }
        seen_data = true;
        if (fields.size() != 2 && fields.size() != 3)
            throw ParseError(file, line_no, 1,
                             fmt::format("{} fields, expected x,y or x,y,z", fields.size()));
        if (dim == 0) dim = fields.size();
        if (fields.size() != dim)
            throw ParseError(file, line_no, 1,
                             fmt::format("{} fields, expected {} like the first data line", fields.size(), dim));
        Vec3 p(0, 0, 0);
        for (std::size_t c = 0; c < dim; ++c) {
            static constexpr const char* axis[] = {"x", "y", "z"};
            if (fields[c].text.empty())
                throw ParseError(file, line_no, fields[c].column,
                                 fmt::format("missing {} coordinate, expected a number", axis[c]));
            const auto v = detail::parse_real(fields[c].text);
            if (!v)
                throw ParseError(file, line_no, fields[c].column,
                                 fmt::format("'{}' is not a number, expected a decimal coordinate", fields[c].text));
            if (!std::isfinite(*v))
                throw ParseError(file, line_no, fields[c].column,
                                 fmt::format("coordinate {}, expected a finite number", fields[c].text));
            if (std::abs(*v) > tol::max_coordinate)
                throw ParseError(file, line_no, fields[c].column,
                                 fmt::format("coordinate {}, expected at most {:g} mm in magnitude", fields[c].text,
                                             tol::max_coordinate));
            p[static_cast<Eigen::Index>(c)] = *v;
        }
        if (cur.points.empty()) cur.first_line = line_no;
        cur.points.push_back(p);
    }
    if (!cur.points.empty()) blocks.push_back(std::move(cur));
    if (blocks.empty()) throw ParseError(file, 1, 1, "no points, expected lines of x,y or x,y,z");

    Program program;
    for (const Block& b : blocks) {
        if (without_repeated_points(b.points).size() < 2)
            throw ParseError(file, b.first_line, 1,
                             fmt::format("a path of {} point(s) ({} distinct), expected at least two distinct points",
                                         b.points.size(), without_repeated_points(b.points).size()));
        Pass pass{interpolate_cubic(b.points, static_cast<int>(dim))};
        pass.source_line = static_cast<std::size_t>(b.first_line);
        program.passes.push_back(std::move(pass));
    }
    return program;
}

void write_csv(std::ostream& out, const Program& program) {
    const bool three_d = std::any_of(program.passes.begin(), program.passes.end(),
                                     [](const Pass& p) { return p.path.dimension() == 3; });
    out << (three_d ? "x,y,z\n" : "x,y\n");
    for (std::size_t i = 0; i < program.passes.size(); ++i) {
        if (i > 0) out << '\n';
        const BSpline& s = program.passes[i].path;
        for (double t : s.breakpoints()) {
            const Vec3 p = s.eval(t);
            out << (three_d ? fmt::format("{},{},{}\n", p.x(), p.y(), p.z()) : fmt::format("{},{}\n", p.x(), p.y()));
        }
    }
}

}  // namespace tpsmooth::io
