#pragma once
// The DXF reader's and writer's parts (internal to io): scan.cpp checks the
// group code / value pairs and finds the entities, entities.cpp turns each
// entity into a spline, reader.cpp runs dxflib and gathers the passes,
// writer.cpp writes SPLINE entities. The public face is io/dxf.cpp.
//
// Reading is two passes over the same text. dxflib is permissive: a value
// that is not a number reads as 0, a missing knot as 0, extra knots are
// dropped, and it keeps no line numbers. So a scan of our own first checks
// every group code / value pair (numbers, counts, weights, the EOF marker)
// and records where each entity starts; dxflib then delivers the geometry,
// and its n-th SPLINE (POLYLINE/LWPOLYLINE, LINE) callback is matched with
// the scan's n-th entity of that type for line numbers.

#include <dl_entities.h>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tpsmooth/bspline/bspline.hpp"
#include "tpsmooth/geometry.hpp"
#include "tpsmooth/io/format.hpp"

namespace tpsmooth::io::detail::dxf {

// ---------------------------------------------------------------- scan.cpp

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

// Throws ParseError at `line`, column 1.
[[noreturn]] void fail(const std::string& file, int line, const std::string& message);

// Checks every group of `text` and finds the entities of ENTITIES and BLOCKS.
Scan scan(const std::string& file, std::string_view text);

std::span<const Group> groups_of(const Scan& s, const Entity& e);
const Group* find_group(std::span<const Group> gs, int code);
std::size_t count_groups(std::span<const Group> gs, int code);
long long integer_of(const Group& g);  // of a group the scan checked
double real_of(const Group& g);

// A declared count (group code `count_code`) must match the groups present,
// or dxflib would silently pad with zeros or drop values.
void check_count(const std::string& file, const Entity& e, std::span<const Group> gs, int count_code,
                 int item_code, const char* what);
// Degree, counts and weights of a SPLINE entity.
void check_spline(const std::string& file, const Entity& e, std::span<const Group> gs);

// ------------------------------------------------------------ entities.cpp

// What dxflib delivers for each entity.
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

// Entities (outside BLOCKS, in file order) -> passes in mm; LINE and ARC
// entities that meet end to end join one chain.
class Builder {
public:
    Builder(const std::string& file, const Scan& s, double scale) : file_(file), scan_(s), scale_(scale) {}

    void spline(const Entity& e, SplineEvent ev);
    void polyline(const Entity& e, const PolylineEvent& ev);
    void line(const Entity& e, const LineEvent& ev);
    void arc(const Entity& e);
    std::vector<Pass> take();

private:
    struct ChainPiece {
        Vec3 a, b;                 // start and end, mm
        std::optional<BSpline> arc;  // an ARC (else a LINE from a to b)
    };

    void flush_lines();
    void add(int line, int end_line, BSpline s);
    void append(const Entity& e, ChainPiece piece);

    const std::string& file_;
    const Scan& scan_;
    double scale_;
    std::vector<Pass> passes_;
    std::vector<ChainPiece> chain_;
    int chain_line_ = 0;
    int chain_end_line_ = 0;
};

// -------------------------------------------------------------- reader.cpp

// The program of a DXF text (without a byte order mark).
Program read_document(std::string_view text, const std::string& path);

// -------------------------------------------------------------- writer.cpp

// Writes the passes as an R2000 DXF file to `file`; errors name `path`.
void write_file(const std::string& file, const std::string& path, const Program& program);

}  // namespace tpsmooth::io::detail::dxf
