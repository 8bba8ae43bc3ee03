#include "tpsmooth/io/dxf.hpp"

#include <dl_creationadapter.h>
#include <dl_dxf.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "tpsmooth/bspline/arc.hpp"
#include "tpsmooth/bspline/interpolate.hpp"
#include "tpsmooth/bspline/knots.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/io/atomic_file.hpp"
#include "io/numbers.hpp"
#include "io/text_position.hpp"
#include "tpsmooth/tolerances.hpp"

// Reading is two passes over the same text. dxflib is permissive: a value
// that is not a number reads as 0, a missing knot as 0, extra knots are
// dropped, and it keeps no line numbers. So a scan of our own first checks
// every group code / value pair (numbers, counts, weights, the EOF marker)
// and records where each entity starts; dxflib then delivers the geometry,
// and its n-th SPLINE (POLYLINE/LWPOLYLINE, LINE) callback is matched with
// the scan's n-th entity of that type for line numbers.

namespace tpsmooth::io {
namespace fs = std::filesystem;

namespace detail {
namespace {

// ---------------------------------------------------------------- scanning

struct Group {
    int code;
    std::string_view value;  // trimmed
    int line;                // line of the group code, 1-based
};

struct Entity {
    std::string_view type;
    int line = 0;      // line of its "0" group code
    int end_line = 0;  // last line of the entity (for POLYLINE: of its SEQEND)
    bool in_blocks = false;
    std::size_t first = 0;  // groups [first, last) after the "0" group
    std::size_t last = 0;
};

struct Scan {
    std::vector<Group> groups;
    std::vector<Entity> entities;  // of the ENTITIES and BLOCKS sections, in order
    std::optional<Group> insunits;  // the 70 group after "9 $INSUNITS"
    int entities_line = 1;          // line of the ENTITIES section (for "no path" errors)
};

using detail::trim_blanks;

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

[[noreturn]] void fail(const std::string& file, int line, const std::string& message) {
    throw ParseError(file, line, 1, message);
}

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

// ------------------------------------------------------------ dxflib side

struct SplineEvent {
    std::vector<Vec3> points;
    std::vector<double> knots;
};
struct PolylineEvent {
    int flags = 0;
    std::vector<DL_VertexData> vertices;
};
struct LineEvent {
    Vec3 a, b;
};
struct ArcEvent {};  // ARC or CIRCLE: its values are read from the scan's groups
using Event = std::variant<SplineEvent, PolylineEvent, LineEvent, ArcEvent>;

class Collector : public DL_CreationAdapter {
public:
    std::vector<Event> events;

    void addSpline(const DL_SplineData&) override { events.emplace_back(SplineEvent{}); }
    void addControlPoint(const DL_ControlPointData& d) override {
        if (auto* s = last<SplineEvent>()) s->points.emplace_back(d.x, d.y, d.z);
    }
    void addKnot(const DL_KnotData& d) override {
        if (auto* s = last<SplineEvent>()) s->knots.push_back(d.k);
    }
    void addPolyline(const DL_PolylineData& d) override { events.emplace_back(PolylineEvent{d.flags, {}}); }
    void addVertex(const DL_VertexData& d) override {
        if (auto* p = last<PolylineEvent>()) p->vertices.push_back(d);
    }
    void addLine(const DL_LineData& d) override {
        events.emplace_back(LineEvent{Vec3(d.x1, d.y1, d.z1), Vec3(d.x2, d.y2, d.z2)});
    }
    void addArc(const DL_ArcData&) override { events.emplace_back(ArcEvent{}); }
    void addCircle(const DL_CircleData&) override { events.emplace_back(ArcEvent{}); }

private:
    template <class T>
    T* last() {
        return events.empty() ? nullptr : std::get_if<T>(&events.back());
    }
};

// ------------------------------------------------------------ geometry

// Millimetres per unit of $INSUNITS (DXF reference, header variables).
double mm_per_unit(const std::string& file, const std::optional<Group>& insunits) {
    if (!insunits) return 1.0;
    switch (integer_of(*insunits)) {
        case 0: return 1.0;  // unitless: read as mm, like a file without $INSUNITS
        case 1: return 25.4;
        case 2: return 304.8;
        case 4: return 1.0;
        case 5: return 10.0;
        case 6: return 1000.0;
        case 8: return 25.4e-6;
        case 9: return 0.0254;
        case 13: return 1e-3;
        case 14: return 100.0;
        default:
            fail(file, insunits->line,
                 fmt::format("$INSUNITS {} is not a unit tpsmooth converts, expected 0 (unitless, read as mm), "
                             "1 (inch), 2 (foot), 4 (mm), 5 (cm), 6 (m), 8 (microinch), 9 (mil), 13 (micron) "
                             "or 14 (decimetre)",
                             insunits->value));
    }
}

// The object coordinate system of a planar entity with extrusion direction
// n (DXF reference, "Arbitrary Axis Algorithm"); columns are its axes.
Eigen::Matrix3d ocs_to_wcs(Vec3 n) {
    n.normalize();
    const double limit = 1.0 / 64.0;
    Vec3 ax = (std::abs(n.x()) < limit && std::abs(n.y()) < limit) ? Vec3::UnitY().cross(n) : Vec3::UnitZ().cross(n);
    ax.normalize();
    const Vec3 ay = n.cross(ax).normalized();
    Eigen::Matrix3d m;
    m.col(0) = ax;
    m.col(1) = ay;
    m.col(2) = n;
    return m;
}

int dimension_of(std::span<const Vec3> points) {
    return std::all_of(points.begin(), points.end(), [](const Vec3& p) { return p.z() == 0.0; }) ? 2 : 3;
}

BSpline transformed(const BSpline& s, const Eigen::Matrix3d& m) {
    std::vector<Vec3> pts;
    pts.reserve(s.size());
    for (const Vec3& p : s.control_points()) pts.push_back(m * p);
    const BSpline s3 = s.with_dimension(3).with_control_points(std::move(pts));
    return s3.with_dimension(dimension_of(s3.control_points()));
}

// The arc of a polyline segment from a to b with bulge = tan(sweep / 4)
// (DXF reference, LWPOLYLINE group code 42), in the plane z = a.z.
Arc bulge_arc(const Vec3& a, const Vec3& b, double bulge) {
    const double sweep = 4.0 * std::atan(bulge);
    const Eigen::Vector2d a2(a.x(), a.y()), b2(b.x(), b.y());
    const Eigen::Vector2d chord = b2 - a2;
    const double c = chord.norm();
    const Eigen::Vector2d left(-chord.y() / c, chord.x() / c);
    // The centre lies on the chord's bisector, (c/2)·cot(sweep/2) to the
    // left: negative (right) for clockwise or major arcs. With the bulge
    // b = tan(sweep/4), (c/2)·cot(sweep/2) = (c/4)(1/b - b) and the radius
    // (c/2)/|sin(sweep/2)| = (c/4)(|b| + 1/|b|): exact for any b, where the
    // trigonometric form loses the digits of a near-full circle (sweep/2 near pi).
    const Eigen::Vector2d centre = 0.5 * (a2 + b2) + left * (0.25 * c * (1.0 / bulge - bulge));
    Arc arc;
    arc.center = Vec3(centre.x(), centre.y(), 0.0);
    arc.radius = 0.25 * c * (std::abs(bulge) + 1.0 / std::abs(bulge));
    arc.start_angle = std::atan2(a.y() - centre.y(), a.x() - centre.x());
    arc.sweep = sweep;
    arc.z_start = a.z();
    arc.z_end = b.z();
    return arc;
}

// Turns an unclamped (closed or periodic) knot vector into the clamped one
// of the same curve over [u_p, u_n] by inserting u_p and u_n until each has
// multiplicity p (Boehm), then dropping the knots and control points outside
// that range. Exact: insertion does not move the curve.
bool clamp_in_place(int degree, std::vector<double>& knots, std::vector<Vec3>& points) {
    const auto p = static_cast<std::size_t>(degree);
    const std::size_t n = points.size();
    if (degree < min_degree || degree > max_degree || n < p + 1 || knots.size() != n + p + 1) return false;
    if (!std::is_sorted(knots.begin(), knots.end())) return false;
    const double u_start = knots[p];
    const double u_end = knots[n];
    if (!(u_start < u_end)) return false;

    const auto mult = [&](double u) { return static_cast<std::size_t>(std::count(knots.begin(), knots.end(), u)); };
    // Boehm: u once more, in span k (knots[k] <= u < knots[k+1]).
    const auto insert = [&](double u) {
        const auto k = static_cast<std::size_t>(std::upper_bound(knots.begin(), knots.end(), u) - knots.begin()) - 1;
        const std::size_t s = mult(u);
        std::vector<Vec3> q;
        q.reserve(points.size() + 1);
        for (std::size_t i = 0; i <= points.size(); ++i) {
            if (i + p <= k) {
                q.push_back(points[i]);
            } else if (i + s > k) {
                q.push_back(points[i - 1]);
            } else {
                const double alpha = (u - knots[i]) / (knots[i + p] - knots[i]);
                q.push_back(alpha * points[i] + (1.0 - alpha) * points[i - 1]);
            }
        }
        points = std::move(q);
        knots.insert(knots.begin() + static_cast<std::ptrdiff_t>(k + 1), u);
    };
    while (mult(u_start) < p) insert(u_start);
    while (mult(u_end) < p) insert(u_end);
    // c: last index of u_start, where C(u_start) = P[c - p]; d: first index
    // of u_end, where C(u_end) = P[d - 1].
    const auto c = static_cast<std::size_t>(std::upper_bound(knots.begin(), knots.end(), u_start) - knots.begin()) - 1;
    const auto d = static_cast<std::size_t>(std::lower_bound(knots.begin(), knots.end(), u_end) - knots.begin());
    if (c < p || d <= c || d > points.size()) return false;
    std::vector<double> k2(p + 1, u_start);
    k2.insert(k2.end(), knots.begin() + static_cast<std::ptrdiff_t>(c + 1), knots.begin() + static_cast<std::ptrdiff_t>(d));
    k2.insert(k2.end(), p + 1, u_end);
    std::vector<Vec3> p2(points.begin() + static_cast<std::ptrdiff_t>(c - p), points.begin() + static_cast<std::ptrdiff_t>(d));
    knots = std::move(k2);
    points = std::move(p2);
    return true;
}

std::string spline_message(const std::string& type, const Error& e) {
    return fmt::format("invalid {}: {}", type, e.what());
}

class Builder {
public:
    Builder(const std::string& file, const Scan& s, double scale) : file_(file), scan_(s), scale_(scale) {}

    void spline(const Entity& e, SplineEvent ev) {
        flush_lines();
        const auto gs = groups_of(scan_, e);
        const int degree = static_cast<int>(integer_of(*find_group(gs, 71)));
        const Group* flag_group = find_group(gs, 70);
        const long long flags = flag_group ? integer_of(*flag_group) : 0;
        for (Vec3& p : ev.points) p *= scale_;
        const int dim = dimension_of(ev.points);
        try {
            add(e.line, e.end_line, BSpline(degree, ev.knots, ev.points, dim));
        } catch (const InvalidSpline& err) {
            // Closed (1) and periodic (2) splines may carry unclamped knots.
            if ((flags & 3) != 0 && clamp_in_place(degree, ev.knots, ev.points)) {
                try {
                    add(e.line, e.end_line, BSpline(degree, ev.knots, ev.points, dim));
                    return;
                } catch (const InvalidSpline&) {
                }
            }
            fail(file_, e.line, spline_message("SPLINE", err));
        }
    }

    void polyline(const Entity& e, const PolylineEvent& ev) {
        flush_lines();
        const auto gs = groups_of(scan_, e);
        const bool lw = e.type == "LWPOLYLINE";
        if (!lw && (ev.flags & (16 | 64)) != 0)
            fail(file_, e.line,
                 fmt::format("POLYLINE is a polygon or polyface mesh (flags {}), expected a 2-D or 3-D polyline",
                             ev.flags));
        const bool is3d = !lw && (ev.flags & 8) != 0;
        const bool closed = (ev.flags & 1) != 0;
        const Group* elevation_group = find_group(gs, lw ? 38 : 30);
        const double elevation = elevation_group ? real_of(*elevation_group) : 0.0;
        Vec3 normal = Vec3::UnitZ();
        if (!is3d)
            for (int axis = 0; axis < 3; ++axis)
                if (const Group* g = find_group(gs, 210 + 10 * axis)) normal[axis] = real_of(*g);
        if (normal.norm() == 0.0)
            fail(file_, e.line, fmt::format("{} with a zero extrusion direction, expected a unit vector", e.type));

        std::vector<Vec3> pts;
        std::vector<double> bulges;
        for (const DL_VertexData& v : ev.vertices) {
            pts.emplace_back(v.x * scale_, v.y * scale_, (is3d ? v.z : elevation) * scale_);
            bulges.push_back(is3d ? 0.0 : v.bulge);
        }
        if (closed && !pts.empty()) pts.push_back(pts.front());
        const int end_line = e.end_line;
        const bool transform = normal != Vec3::UnitZ();
        const Eigen::Matrix3d m = ocs_to_wcs(normal);
        try {
            const bool arcs = std::any_of(bulges.begin(), bulges.end(), [](double b) { return b != 0.0; });
            if (!arcs) {
                std::vector<Vec3> w;
                for (const Vec3& p : pts) w.push_back(transform ? Vec3(m * p) : p);
                add(e.line, end_line, interpolate_cubic(w, dimension_of(w)));
                return;
            }
            // Bulges describe the path exactly (lines and arcs): keep it so
            // rather than interpolating through the vertices.
            std::vector<BSpline> pieces;
            for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
                const Vec3& a = pts[i];
                const Vec3& b = pts[i + 1];
                if ((b - a).norm() < tol::same_point) continue;
                if (bulges[i] == 0.0)
                    pieces.push_back(BSpline::line(a, b, 3));
                else
                    pieces.push_back(arc_to_cubic(bulge_arc(a, b, bulges[i]), tol::arc_to_cubic, 3));
            }
            if (pieces.empty())
                fail(file_, e.line,
                     fmt::format("{} with fewer than two distinct vertices, expected a path", e.type));
            add(e.line, end_line, transformed(concatenate(pieces), m));
        } catch (const ParseError&) {
            throw;
        } catch (const Error& err) {  // a bad spline or arc, or an arc too large for its pieces
            fail(file_, e.line, spline_message(std::string(e.type), err));
        }
    }

    void line(const Entity& e, const LineEvent& ev) {
        const Vec3 a = ev.a * scale_;
        const Vec3 b = ev.b * scale_;
        if (!chain_.empty() && (a - chain_.back().b).norm() > tol::same_point) flush_lines();
        append(e, ChainPiece{a, b, std::nullopt});
    }

    // ARC (counter-clockwise from angle 50 to angle 51, degrees, about the
    // extrusion 210/220/230) joins the chain at either end: CAD files do not
    // orient arcs along a contour. CIRCLE is a pass of its own, from angle 0.
    void arc(const Entity& e) {
        const bool circle = e.type == "CIRCLE";
        if (circle) flush_lines();
        const auto gs = groups_of(scan_, e);
        const auto value = [&](int code) {
            const Group* g = find_group(gs, code);
            return g ? real_of(*g) : 0.0;
        };
        if (!find_group(gs, 40) || !(value(40) > 0.0))
            fail(file_, e.line, fmt::format("{} with radius {}, expected a radius > 0 (group 40)", e.type, value(40)));
        Vec3 normal(value(210), value(220), find_group(gs, 230) ? value(230) : 1.0);
        if (normal.norm() == 0.0)
            fail(file_, e.line, fmt::format("{} with a zero extrusion direction, expected a unit vector", e.type));
        constexpr double degree = std::numbers::pi / 180.0;
        double sweep = 360.0;
        if (!circle) {
            sweep = std::fmod(value(51) - value(50), 360.0);
            if (sweep <= 0.0) sweep += 360.0;  // equal angles: the full circle
        }
        const Vec3 centre = Vec3(value(10), value(20), value(30)) * scale_;
        if (centre.cwiseAbs().maxCoeff() > tol::max_coordinate)  // before the work of a far-out arc
            fail(file_, e.line,
                 fmt::format("{} centre at a coordinate of {:.6g} mm, expected at most {:g} mm in magnitude", e.type,
                             centre.cwiseAbs().maxCoeff(), tol::max_coordinate));
        Arc a;
        a.center = Vec3(centre.x(), centre.y(), 0.0);
        a.radius = value(40) * scale_;
        a.start_angle = circle ? 0.0 : value(50) * degree;
        a.sweep = sweep * degree;
        a.z_start = a.z_end = centre.z();
        BSpline s = [&] {
            try {
                const BSpline ocs = arc_to_cubic(a, tol::arc_to_cubic, 3);
                return normal == Vec3::UnitZ() ? ocs.with_dimension(dimension_of(ocs.control_points()))
                                               : transformed(ocs, ocs_to_wcs(normal));
            } catch (const Error& err) {  // a bad arc, or one too large for its pieces
                fail(file_, e.line, spline_message(std::string(e.type), err));
            }
        }();
        if (circle) {
            add(e.line, e.end_line, std::move(s));
            return;
        }
        if (!chain_.empty() && (s.front() - chain_.back().b).norm() > tol::same_point) {
            if ((s.back() - chain_.back().b).norm() <= tol::same_point) {
                s = s.reversed();
            } else {
                flush_lines();
            }
        }
        const Vec3 from = s.front(), to = s.back();
        append(e, ChainPiece{from, to, std::move(s)});
    }

    // A chain of LINEs alone is interpolated through its vertices; with an
    // ARC in it, it is kept exactly, line and arc pieces end to end (as an
    // LWPOLYLINE with bulges is).
    void flush_lines() {
        if (chain_.empty()) return;
        std::vector<ChainPiece> chain;
        std::swap(chain, chain_);
        const bool arcs = std::any_of(chain.begin(), chain.end(), [](const ChainPiece& p) { return p.arc.has_value(); });
        try {
            if (!arcs) {
                std::vector<Vec3> pts{chain.front().a};
                for (const ChainPiece& p : chain) pts.push_back(p.b);
                add(chain_line_, chain_end_line_, interpolate_cubic(pts, dimension_of(pts)));
                return;
            }
            std::vector<BSpline> pieces;
            for (const ChainPiece& p : chain) {
                if (p.arc) {
                    pieces.push_back(*p.arc);
                } else if ((p.b - p.a).norm() >= tol::same_point) {
                    pieces.push_back(BSpline::line(p.a, p.b, 3));
                }
            }
            BSpline joined = concatenate(pieces);
            add(chain_line_, chain_end_line_, joined.with_dimension(dimension_of(joined.control_points())));
        } catch (const ParseError&) {
            throw;
        } catch (const Error& err) {  // a bad spline, or an interpolation that fails
            fail(file_, chain_line_, spline_message(arcs ? "LINE and ARC chain" : "LINE chain", err));
        }
    }

    std::vector<Pass> take() {
        flush_lines();
        return std::move(passes_);
    }

private:
    void add(int line, int end_line, BSpline s) {
        // The same bound as the G-code and CSV readers, in mm after $INSUNITS
        // and the extrusion transform (what the writers must handle).
        const double far = s.max_coordinate_magnitude();
        if (far > tol::max_coordinate)
            fail(file_, line,
                 fmt::format("entity reaches a coordinate of {:.6g} mm, expected at most {:g} mm in magnitude", far,
                             tol::max_coordinate));
        Pass p(std::move(s), static_cast<std::size_t>(line));
        p.source_line_end = static_cast<std::size_t>(end_line);
        passes_.push_back(std::move(p));
    }

    const std::string& file_;
    const Scan& scan_;
    double scale_;
    std::vector<Pass> passes_;
    struct ChainPiece {
        Vec3 a, b;                 // start and end, mm
        std::optional<BSpline> arc;  // an ARC (else a LINE from a to b)
    };
    void append(const Entity& e, ChainPiece piece) {
        if (chain_.empty()) chain_line_ = e.line;
        chain_.push_back(std::move(piece));
        chain_end_line_ = e.end_line;
    }

    std::vector<ChainPiece> chain_;
    int chain_line_ = 0;
    int chain_end_line_ = 0;
};

// ------------------------------------------------------------ writing

// Shortest text that reads back as the same double. dxflib's dxfReal
// prints "%.16f": it loses values below 1e-16 and overflows its buffer
// above ~1e240, so the numbers of a SPLINE are written here.
std::string real_text(double v) {
    std::string s = fmt::format("{}", v);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

void write_entities(DL_Dxf& dxf, DL_WriterA& dw, const Program& program) {
    const DL_Attributes attributes("0", 256, -1, "BYLAYER", 1.0);
    for (const Pass& pass : program.passes) {
        const BSpline& s = pass.path;
        const bool planar = s.dimension() == 2;
        // Flag 8 = planar (DXF reference, SPLINE group code 70).
        DL_SplineData data(s.degree(), static_cast<int>(s.knots().size()), static_cast<int>(s.size()), 0,
                           planar ? 8 : 0);
        dxf.writeSpline(dw, data, attributes);
        for (double k : s.knots()) dw.dxfString(40, real_text(k));
        for (const Vec3& p : s.control_points()) {
            dw.dxfString(10, real_text(p.x()));
            dw.dxfString(20, real_text(p.y()));
            dw.dxfString(30, real_text(p.z()));
        }
    }
}

// The file layout of dxflib's own documentation for R2000 (AC1015), the
// first version with SPLINE entities in this form.
void write_document(DL_Dxf& dxf, DL_WriterA& dw, const Program& program) {
    dxf.writeHeader(dw);
    dw.dxfString(9, "$INSUNITS");
    dw.dxfInt(70, 4);  // millimetres: passes are always held in mm
    dw.dxfString(9, "$MEASUREMENT");
    dw.dxfInt(70, 1);
    dw.sectionEnd();

    dw.sectionTables();
    dxf.writeVPort(dw);
    dw.tableLinetypes(3);
    dxf.writeLinetype(dw, DL_LinetypeData("BYBLOCK", "", 0, 0, 0.0));
    dxf.writeLinetype(dw, DL_LinetypeData("BYLAYER", "", 0, 0, 0.0));
    dxf.writeLinetype(dw, DL_LinetypeData("CONTINUOUS", "Solid line", 0, 0, 0.0));
    dw.tableEnd();
    dw.tableLayers(1);
    dxf.writeLayer(dw, DL_LayerData("0", 0), DL_Attributes("", 7, 100, "CONTINUOUS", 1.0));
    dw.tableEnd();
    dw.tableStyle(1);
    dxf.writeStyle(dw, DL_StyleData("standard", 0, 2.5, 1.0, 0.0, 0, 2.5, "txt", ""));
    dw.tableEnd();
    dxf.writeView(dw);
    dxf.writeUcs(dw);
    dw.tableAppid(1);
    dxf.writeAppid(dw, "ACAD");
    dw.tableEnd();
    dxf.writeDimStyle(dw, 1, 1, 1, 1, 1);
    dxf.writeBlockRecord(dw);
    dw.tableEnd();
    dw.sectionEnd();

    dw.sectionBlocks();
    dxf.writeBlock(dw, DL_BlockData("*Model_Space", 0, 0.0, 0.0, 0.0));
    dxf.writeEndBlock(dw, "*Model_Space");
    dxf.writeBlock(dw, DL_BlockData("*Paper_Space", 0, 0.0, 0.0, 0.0));
    dxf.writeEndBlock(dw, "*Paper_Space");
    dxf.writeBlock(dw, DL_BlockData("*Paper_Space0", 0, 0.0, 0.0, 0.0));
    dxf.writeEndBlock(dw, "*Paper_Space0");
    dw.sectionEnd();

    dw.sectionEntities();
    write_entities(dxf, dw, program);
    dw.sectionEnd();

    dxf.writeObjects(dw);
    dxf.writeObjectsEnd(dw);
    dw.dxfEOF();
}

}  // namespace
}  // namespace detail

Program read_dxf(const std::string& path, const ReadOptions& options) {
    return read_dxf_text(read_file(path), path, options);
}

Program read_dxf_text(std::string_view text_view, const std::string& path, const ReadOptions&) {
    using namespace detail;
    const std::string text(without_bom(text_view));
    const Scan s = scan(path, text);
    for (const Entity& e : s.entities) {
        if (e.type == "SPLINE") check_spline(path, e, groups_of(s, e));
        if (e.type == "LWPOLYLINE") check_count(path, e, groups_of(s, e), 90, 10, "vertices");
    }
    const double scale = mm_per_unit(path, s.insunits);

    Collector collector;
    {
        // dxflib reads on past EOF (and hung on what followed it): it gets
        // only what the scan checked, which ends with the "0 EOF" group.
        const Group& eof = s.groups.back();
        std::istringstream in(text.substr(0, static_cast<std::size_t>(eof.value.data() + eof.value.size() - text.data())) + "\n");
        DL_Dxf dxf;
        if (!dxf.in(in, &collector)) throw IoError(path, "dxflib could not read the file, expected a DXF file");
    }

    std::vector<const Entity*> splines, polylines, lines, arcs;
    for (const Entity& e : s.entities) {
        if (e.type == "SPLINE") splines.push_back(&e);
        if (e.type == "POLYLINE" || e.type == "LWPOLYLINE") polylines.push_back(&e);
        if (e.type == "LINE") lines.push_back(&e);
        if (e.type == "ARC" || e.type == "CIRCLE") arcs.push_back(&e);
    }
    std::size_t n_spline = 0, n_polyline = 0, n_line = 0, n_arc = 0;
    for (const Event& ev : collector.events) {
        if (std::holds_alternative<SplineEvent>(ev)) ++n_spline;
        if (std::holds_alternative<PolylineEvent>(ev)) ++n_polyline;
        if (std::holds_alternative<LineEvent>(ev)) ++n_line;
        if (std::holds_alternative<ArcEvent>(ev)) ++n_arc;
    }
    if (n_spline != splines.size() || n_polyline != polylines.size() || n_line != lines.size() ||
        n_arc != arcs.size())
        throw Error(path, fmt::format(
            "internal: dxflib reported {} SPLINE, {} POLYLINE, {} LINE and {} ARC/CIRCLE entities where "
            "the scan found {}, {}, {} and {}",
            n_spline, n_polyline, n_line, n_arc, splines.size(), polylines.size(), lines.size(), arcs.size()));

    Builder builder(path, s, scale);
    std::size_t i_spline = 0, i_polyline = 0, i_line = 0, i_arc = 0;
    for (Event& ev : collector.events) {
        if (auto* sp = std::get_if<SplineEvent>(&ev)) {
            const Entity& e = *splines[i_spline++];
            if (!e.in_blocks) builder.spline(e, std::move(*sp));
        } else if (auto* pl = std::get_if<PolylineEvent>(&ev)) {
            const Entity& e = *polylines[i_polyline++];
            if (!e.in_blocks) builder.polyline(e, *pl);
        } else if (auto* ln = std::get_if<LineEvent>(&ev)) {
            const Entity& e = *lines[i_line++];
            if (!e.in_blocks) builder.line(e, *ln);
        } else if (std::holds_alternative<ArcEvent>(ev)) {
            const Entity& e = *arcs[i_arc++];
            if (!e.in_blocks) builder.arc(e);
        }
    }

    Program program;
    program.passes = builder.take();
    if (program.passes.empty())
        fail(path, s.entities_line, "no SPLINE, LWPOLYLINE, POLYLINE, LINE, ARC or CIRCLE entity, expected at least one path");
    program.units = s.insunits && integer_of(*s.insunits) == 1 ? "inch" : "mm";
    return program;
}

void write_dxf(const std::string& path, const Program& program) {
    using namespace detail;
    write_path_atomically(path, [&](const std::string& tmp) {
        {
            DL_Dxf dxf;
            std::unique_ptr<DL_WriterA> dw(dxf.out(tmp.c_str(), DL_Codes::AC1015));
            if (!dw) throw IoError(path, "cannot create a temporary file in its folder, expected a writable folder");
            write_document(dxf, *dw, program);
            dw->close();
        }
        // DL_WriterA hides its stream, so check that the file is complete
        // (a full disk cuts it short) by reading its end back.
        std::ifstream check(tmp, std::ios::binary | std::ios::ate);
        const auto size = static_cast<long long>(check.tellg());
        std::string tail(4, '\0');
        if (check && size >= 4) {
            check.seekg(size - 4);
            check.read(tail.data(), 4);
        }
        if (!check || tail != "EOF\n")
            throw IoError(path, "writing the temporary file failed, expected a complete DXF file");
    });
}

}  // namespace tpsmooth::io
