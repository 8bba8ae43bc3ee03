// DXF reader: the scan, then dxflib for the geometry, its entities matched
// with the scan's for line numbers, and the passes they make.
#include <dl_creationadapter.h>
#include <dl_dxf.h>

#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <fmt/core.h>

#include "io/dxf/dxf_parts.hpp"
#include "io/text_position.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth::io::detail::dxf {
namespace {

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

}  // namespace

Program read_document(std::string_view text_view, const std::string& path) {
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

}  // namespace tpsmooth::io::detail::dxf
