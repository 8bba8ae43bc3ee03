// DXF scan: group code / value pairs checked against their types, the
// sections and the entities found, entity counts and weights checked.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/core.h>

#include "io/dxf/dxf_parts.hpp"
#include "io/numbers.hpp"
#include "io/text_position.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth::io::detail::dxf {
namespace {

enum class ValueKind { text, real, integer };

// The value type of a group code (DXF reference, "Group code value types").
ValueKind kind_of(int code) {
    const auto in = [code](int a, int b) { return code >= a && code <= b; };
    if (in(10, 59) || in(110, 149) || in(210, 239) || in(460, 469) || in(1010, 1059)) return ValueKind::real;
    if (in(60, 99) || in(160, 179) || in(270, 299) || in(370, 389) || in(400, 409) || in(420, 429) ||
        in(440, 459) || in(1060, 1071))
        return ValueKind::integer;
    return ValueKind::text;
}

std::optional<long long> parse_integer(std::string_view s) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

}  // namespace

[[noreturn]] void fail(const std::string& file, int line, const std::string& message) {
    throw ParseError(file, line, 1, message);
}

namespace {

// Splits the text into group code / value pairs and checks each value
// against the type of its group code.
std::vector<Group> scan_groups(const std::string& file, std::string_view text) {
    if (trim_blanks(text).find_first_not_of("\n") == std::string_view::npos)
        fail(file, 1, "empty file, expected DXF group code / value pairs ending with 0 EOF");
    if (text.substr(0, 18) == "AutoCAD Binary DXF")
        fail(file, 1, "binary DXF, expected an ASCII DXF file");

    std::vector<std::string_view> lines;
    for_each_line(text, [&](std::string_view line) { lines.push_back(line); });

    std::vector<Group> groups;
    groups.reserve(lines.size() / 2);
    for (std::size_t i = 0; i < lines.size(); i += 2) {
        const int line = static_cast<int>(i) + 1;
        const std::string_view code_text = trim_blanks(lines[i]);
        const auto code = parse_integer(code_text);
        if (!code || *code < 0 || *code > 1071)
            fail(file, line,
                 fmt::format("group code '{}' is not a group code, expected an integer from 0 to 1071 "
                             "(DXF alternates group code lines and value lines)",
                             printable(code_text)));
        if (i + 1 >= lines.size())
            fail(file, line,
                 fmt::format("truncated file: group code {} has no value line, expected a value after "
                             "every group code",
                             *code));
        const Group g{static_cast<int>(*code), trim_blanks(lines[i + 1]), line};
        // dxflib reads lines as C strings: a NUL would silently cut the value short.
        if (g.value.find('\0') != std::string_view::npos)
            fail(file, line + 1, fmt::format("NUL byte in the value of group code {}, expected a text DXF file", g.code));
        switch (kind_of(g.code)) {
            case ValueKind::real: {
                const auto v = parse_real(g.value);
                if (!v)
                    fail(file, line, fmt::format("value '{}' of group code {} is not a number, expected a number",
                                                 printable(g.value), g.code));
                if (!std::isfinite(*v))
                    fail(file, line,
                         fmt::format("value '{}' of group code {} is not finite, expected a finite number",
                                     printable(g.value), g.code));
                break;
            }
            case ValueKind::integer:
                if (!parse_integer(g.value))
                    fail(file, line,
                         fmt::format("value '{}' of group code {} is not an integer, expected an integer",
                                     printable(g.value), g.code));
                break;
            case ValueKind::text:
                // dxflib takes a "999 dxflib V" comment for its own version stamp and
                // throws std::out_of_range when the version is missing.
                if (g.code == 999 && g.value == "dxflib")
                    fail(file, line, "comment 'dxflib' without a version, expected 'dxflib X.Y.Z.W' or another comment");
                break;
        }
        groups.push_back(g);
        if (g.code == 0 && g.value == "EOF") break;  // whatever follows EOF is not DXF
    }
    return groups;
}

}  // namespace

Scan scan(const std::string& file, std::string_view text) {
    Scan s;
    s.groups = scan_groups(file, text);
    const auto& gs = s.groups;

    // Empty outside a section (section names are never empty: checked below).
    std::string_view section;
    int section_line = 0;
    bool eof = false;
    constexpr std::size_t none = static_cast<std::size_t>(-1);
    std::size_t open = none;      // index into s.entities of the entity being read
    std::size_t polyline = none;  // last POLYLINE, to extend to its SEQEND
    for (std::size_t i = 0; i < gs.size(); ++i) {
        const Group& g = gs[i];
        if (g.code != 0) {
            if (section == "HEADER" && g.code == 9 && g.value == "$INSUNITS" && i + 1 < gs.size() &&
                gs[i + 1].code == 70)
                s.insunits = gs[i + 1];
            continue;
        }
        if (open != none) {
            Entity& e = s.entities[open];
            e.last = i;
            e.end_line = g.line - 1;
            if (e.type == "POLYLINE") polyline = open;
            if (e.type == "SEQEND" && polyline != none) s.entities[polyline].end_line = e.end_line;
            open = none;
        }
        if (g.value == "EOF") {
            if (!section.empty())
                fail(file, g.line,
                     fmt::format("EOF inside section {} (line {}), expected 0 ENDSEC first", section,
                                 section_line));
            eof = true;
            break;
        }
        if (g.value == "SECTION") {
            if (!section.empty())
                fail(file, g.line,
                     fmt::format("SECTION inside section {} (line {}), expected 0 ENDSEC first", section,
                                 section_line));
            if (i + 1 >= gs.size() || gs[i + 1].code != 2)
                fail(file, g.line, "SECTION without a name, expected group code 2 with the section name");
            section = gs[i + 1].value;
            if (section.empty()) fail(file, gs[i + 1].line, "SECTION with an empty name, expected a section name");
            section_line = g.line;
            if (section == "ENTITIES") s.entities_line = g.line;
            ++i;
            continue;
        }
        if (g.value == "ENDSEC") {
            if (section.empty()) fail(file, g.line, "ENDSEC outside a section, expected 0 SECTION before it");
            section = {};
            continue;
        }
        if (section.empty())
            fail(file, g.line, fmt::format("'{}' outside a section, expected 0 SECTION before it", printable(g.value)));
        if (section == "ENTITIES" || section == "BLOCKS") {
            Entity e;
            e.type = g.value;
            e.line = g.line;
            e.in_blocks = section == "BLOCKS";
            e.first = i + 1;
            open = s.entities.size();
            s.entities.push_back(e);
        }
    }
    if (!eof) {
        if (open != none)
            fail(file, s.entities[open].line,
                 fmt::format("truncated file: it ends inside this {} entity, expected the rest of the entity, "
                             "0 ENDSEC and 0 EOF",
                             s.entities[open].type));
        if (!section.empty())
            fail(file, section_line,
                 fmt::format("truncated file: section {} is not closed, expected 0 ENDSEC and 0 EOF", section));
        fail(file, gs.empty() ? 1 : gs.back().line, "truncated file: no EOF marker, expected 0 EOF at the end");
    }
    return s;
}

std::span<const Group> groups_of(const Scan& s, const Entity& e) {
    return std::span<const Group>(s.groups).subspan(e.first, e.last - e.first);
}

const Group* find_group(std::span<const Group> gs, int code) {
    for (const Group& g : gs)
        if (g.code == code) return &g;
    return nullptr;
}

std::size_t count_groups(std::span<const Group> gs, int code) {
    return static_cast<std::size_t>(std::count_if(gs.begin(), gs.end(), [code](const Group& g) { return g.code == code; }));
}

long long integer_of(const Group& g) { return *parse_integer(g.value); }
double real_of(const Group& g) { return *parse_real(g.value); }

// A declared count (group code `count_code`) must match the groups present,
// or dxflib would silently pad with zeros or drop values.
void check_count(const std::string& file, const Entity& e, std::span<const Group> gs, int count_code,
                 int item_code, const char* what) {
    const Group* declared = find_group(gs, count_code);
    const std::size_t present = count_groups(gs, item_code);
    if (!declared) {
        if (present == 0) return;
        fail(file, e.line,
             fmt::format("{} with {} {} but no group code {}, expected the number of {} in group code {}", e.type,
                         present, what, count_code, what, count_code));
    }
    const long long n = integer_of(*declared);
    if (n < 0)
        fail(file, declared->line,
             fmt::format("{} count {} (group code {}), expected a count >= 0", what, n, count_code));
    if (static_cast<std::size_t>(n) != present)
        fail(file, declared->line,
             fmt::format("{} declares {} {} (group code {}) but has {} (group code {}), expected as many as "
                         "declared",
                         e.type, n, what, count_code, present, item_code));
}

void check_spline(const std::string& file, const Entity& e, std::span<const Group> gs) {
    if (!find_group(gs, 71)) fail(file, e.line, "SPLINE without a degree, expected group code 71");
    check_count(file, e, gs, 72, 40, "knots");
    check_count(file, e, gs, 73, 10, "control points");
    check_count(file, e, gs, 74, 11, "fit points");
    if (count_groups(gs, 10) == 0 && count_groups(gs, 11) > 0)
        fail(file, e.line, "SPLINE defined by fit points only, expected control points (group code 10) and knots");
    if (e.in_blocks) return;  // not a pass: a rational block entity does not stop the file
    std::size_t index = 0;
    for (const Group& g : gs) {
        if (g.code != 41) continue;
        const double w = real_of(g);
        if (w != 1.0)
            fail(file, g.line,
                 fmt::format("rational spline (weight {} at control point {}), expected weights of 1", w, index));
        ++index;
    }
}

}  // namespace tpsmooth::io::detail::dxf
