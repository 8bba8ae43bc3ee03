#include "tpsmooth/io/json.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <ostream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "tpsmooth/error.hpp"
#include "io/text_position.hpp"
#include "tpsmooth/tolerances.hpp"

namespace tpsmooth::io {
namespace {

using nlohmann::json;
constexpr double mm_per_inch = 25.4;

class JsonReader {
public:
    JsonReader(std::string_view text, const std::string& file) : text_(text), file_(file) {}

    Program read() {
        if (text_.find_first_not_of(" \t\r\n") == std::string_view::npos)
            fail_at({1, 1}, "empty file, expected a tpsmooth-spline JSON object");
        json doc;
        try {
            doc = json::parse(text_.begin(), text_.end());
        } catch (const json::parse_error& e) {
            // e.byte is 1-based and points just past the offending character.
            const auto pos = detail::position_of(text_, e.byte > 0 ? e.byte - 1 : 0);
            fail_at(pos, fmt::format("{}, expected valid JSON", parser_reason(e.what())));
        } catch (const json::exception& e) {
            // Number overflow (1e999) and the like carry no position: locate
            // the quoted token the message names.
            const std::string what = e.what();
            const auto open = what.find('\'');
            const auto close = open == std::string::npos ? open : what.find('\'', open + 1);
            detail::TextPosition pos;
            if (close != std::string::npos) {
                const auto at = text_.find(what.substr(open + 1, close - open - 1));
                if (at != std::string_view::npos) pos = detail::position_of(text_, at);
            }
            fail_at(pos, fmt::format("{}, expected a finite number", parser_reason(what)));
        }
        if (!doc.is_object()) fail_at({1, 1}, "top level is not an object, expected a tpsmooth-spline JSON object");
        check_header(doc);
        Program program;
        const double scale = units_scale(doc);
        if (doc.contains("paths")) {
            if (doc.contains("control_points") || doc.contains("knots") || doc.contains("degree"))
                fail_key("paths", 0, "both \"paths\" and a single path's keys, expected one or the other");
            const json& paths = doc["paths"];
            if (!paths.is_array() || paths.empty())
                fail_key("paths", 0, "\"paths\" is not a non-empty array, expected an array of path objects");
            for (std::size_t i = 0; i < paths.size(); ++i) {
                if (!paths[i].is_object())
                    fail_key("paths", 0, fmt::format("path {} is not an object, expected {{degree, knots, control_points}}", i));
                check_keys(paths[i], {"degree", "knots", "control_points"}, "degree, knots or control_points");
                program.passes.push_back(Pass{read_path(paths[i], i, scale)});
            }
        } else {
            program.passes.push_back(Pass{read_path(doc, 0, scale)});
        }
        return program;
    }

private:
    [[noreturn]] void fail_at(detail::TextPosition p, const std::string& message) const {
        throw ParseError(file_, p.line, p.column, message);
    }
    [[noreturn]] void fail_key(std::string_view key, std::size_t occurrence, const std::string& message) const {
        fail_at(detail::json_key_position(text_, key, occurrence), message);
    }

    static std::string parser_reason(const std::string& what) {
        // nlohmann: "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
        // or "[json.exception.out_of_range.406] number overflow ...": the part after the tag.
        const auto colon = what.find(": ");
        const auto tag_end = what.rfind("] ", 60);
        std::string reason = colon != std::string::npos   ? what.substr(colon + 2)
                             : tag_end != std::string::npos ? what.substr(tag_end + 2)
                                                            : what;
        if (!reason.empty() && reason.back() == '.') reason.pop_back();
        return reason;
    }

    void check_header(const json& doc) const {
        if (!doc.contains("format"))
            fail_at({1, 1}, "no \"format\" key, expected \"format\": \"tpsmooth-spline\"");
        if (doc["format"] != "tpsmooth-spline")
            fail_key("format", 0, fmt::format("format {}, expected \"tpsmooth-spline\"", doc["format"].dump()));
        if (!doc.contains("version"))
            fail_at({1, 1}, "no \"version\" key, expected \"version\": 1");
        if (doc["version"] != 1)
            fail_key("version", 0, fmt::format("version {}, expected 1", doc["version"].dump()));
        // Version 1 has no other keys: an unknown one is a typo ("unit": "inch"
        // read as mm) or meant for another tool, never something to ignore.
        check_keys(doc, {"format", "version", "units", "degree", "knots", "control_points", "paths"},
                   "format, version, units, degree, knots, control_points or paths");
    }

    void check_keys(const json& obj, std::initializer_list<std::string_view> known, std::string_view expected) const {
        for (const auto& item : obj.items())
            if (std::find(known.begin(), known.end(), item.key()) == known.end())
                fail_key(item.key(), 0, fmt::format("unknown key \"{}\", expected {}", item.key(), expected));
    }

    double units_scale(const json& doc) const {
        if (!doc.contains("units")) return 1.0;
        const json& u = doc["units"];
        if (u == "mm") return 1.0;
        if (u == "inch" || u == "in") return mm_per_inch;
        fail_key("units", 0, fmt::format("units {}, expected \"mm\" or \"inch\"", u.dump()));
    }

    double number(const json& v, std::string_view key, std::size_t path, const std::string& what) const {
        if (!v.is_number())
            fail_key(key, path, fmt::format("{} is {}, expected a number", what, v.dump()));
        const double x = v.get<double>();
        if (!std::isfinite(x)) fail_key(key, path, fmt::format("{} is {}, expected a finite number", what, x));
        return x;
    }

    BSpline read_path(const json& obj, std::size_t index, double scale) const {
        // Keys of path `index` are its index-th occurrences in the text.
        const std::string where = index == 0 && !obj.contains("paths") ? "" : fmt::format("path {}: ", index);
        for (const char* key : {"degree", "knots", "control_points"})
            if (!obj.contains(key))
                fail_at(index == 0 ? detail::TextPosition{1, 1} : detail::json_key_position(text_, "degree", index),
                        fmt::format("{}no \"{}\" key, expected degree, knots and control_points", where, key));
        const json& deg = obj["degree"];
        if (!deg.is_number_integer())
            fail_key("degree", index, fmt::format("{}degree {}, expected an integer from 1 to 7", where, deg.dump()));
        const int degree = deg.get<int>();
        if (degree < min_degree || degree > max_degree)
            fail_key("degree", index, fmt::format("{}degree {}, expected an integer from 1 to 7", where, degree));

        const json& jk = obj["knots"];
        if (!jk.is_array()) fail_key("knots", index, fmt::format("{}knots is not an array, expected an array of numbers", where));
        std::vector<double> knots;
        knots.reserve(jk.size());
        for (std::size_t i = 0; i < jk.size(); ++i)
            knots.push_back(number(jk[i], "knots", index, fmt::format("{}knot {}", where, i)));

        const json& jp = obj["control_points"];
        if (!jp.is_array() || jp.empty())
            fail_key("control_points", index,
                     fmt::format("{}control_points is not a non-empty array, expected [[x,y],...] or [[x,y,z],...]", where));
        std::vector<Vec3> points;
        points.reserve(jp.size());
        std::size_t dim = 0;
        for (std::size_t i = 0; i < jp.size(); ++i) {
            const json& p = jp[i];
            if (!p.is_array() || (p.size() != 2 && p.size() != 3))
                fail_key("control_points", index,
                         fmt::format("{}control point {} is {}, expected [x,y] or [x,y,z]", where, i, p.dump()));
            if (dim == 0) dim = p.size();
            if (p.size() != dim)
                fail_key("control_points", index,
                         fmt::format("{}control point {} has {} coordinates, expected {} like the first one", where, i,
                                     p.size(), dim));
            Vec3 v(0, 0, 0);
            for (std::size_t c = 0; c < dim; ++c) {
                const auto k = static_cast<Eigen::Index>(c);
                v[k] = scale * number(p[c], "control_points", index, fmt::format("{}control point {}", where, i));
                // The bound of every reader (tolerances.hpp), in mm after the units.
                if (std::abs(v[k]) > tol::max_coordinate)
                    fail_key("control_points", index,
                             fmt::format("{}control point {} has a coordinate of {:.6g} mm, expected at most {:g} mm "
                                         "in magnitude",
                                         where, i, v[k], tol::max_coordinate));
            }
            points.push_back(v);
        }
        try {
            return BSpline(degree, std::move(knots), std::move(points), static_cast<int>(dim));
        } catch (const InvalidSpline& e) {
            fail_key("knots", index, where + e.what());
        }
    }

    std::string_view text_;
    const std::string& file_;
};

}  // namespace

Program read_json(std::string_view text, const std::string& file_name) {
    return JsonReader(text, file_name).read();
}

void write_json(std::ostream& out, const Program& program) {
    // Written by hand rather than json::dump so that each control point sits on
    // its own line; fmt's "{}" prints the shortest text that reads back exactly.
    auto path_body = [&](const BSpline& s, const std::string& indent) {
        out << indent << "\"degree\": " << s.degree() << ",\n";
        out << indent << "\"knots\": [";
        for (std::size_t i = 0; i < s.knots().size(); ++i) out << (i ? ", " : "") << fmt::format("{}", s.knots()[i]);
        out << "],\n" << indent << "\"control_points\": [\n";
        const auto& pts = s.control_points();
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const Vec3& p = pts[i];
            if (s.dimension() == 2)
                out << indent << "  " << fmt::format("[{}, {}]", p.x(), p.y());
            else
                out << indent << "  " << fmt::format("[{}, {}, {}]", p.x(), p.y(), p.z());
            out << (i + 1 < pts.size() ? ",\n" : "\n");
        }
        out << indent << "]";
    };
    out << "{\n  \"format\": \"tpsmooth-spline\",\n  \"version\": 1,\n  \"units\": \"mm\",\n";
    if (program.passes.size() == 1) {
        path_body(program.passes.front().path, "  ");
        out << "\n}\n";
        return;
    }
    out << "  \"paths\": [\n";
    for (std::size_t i = 0; i < program.passes.size(); ++i) {
        out << "    {\n";
        path_body(program.passes[i].path, "      ");
        out << "\n    }" << (i + 1 < program.passes.size() ? ",\n" : "\n");
    }
    out << "  ]\n}\n";
}

}  // namespace tpsmooth::io
