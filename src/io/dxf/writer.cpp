// DXF writer: every pass as an R2000 SPLINE entity, numbers in shortest
// round-trip form.
#include <dl_dxf.h>

#include <fstream>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "io/dxf/dxf_parts.hpp"
#include "tpsmooth/error.hpp"

namespace tpsmooth::io::detail::dxf {
namespace {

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
void write_sections(DL_Dxf& dxf, DL_WriterA& dw, const Program& program) {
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

void write_file(const std::string& file, const std::string& path, const Program& program) {
    {
        DL_Dxf dxf;
        std::unique_ptr<DL_WriterA> dw(dxf.out(file.c_str(), DL_Codes::AC1015));
        if (!dw) throw IoError(path, "cannot create a temporary file in its folder, expected a writable folder");
        write_sections(dxf, *dw, program);
        dw->close();
    }
    // DL_WriterA hides its stream, so check that the file is complete
    // (a full disk cuts it short) by reading its end back.
    std::ifstream check(file, std::ios::binary | std::ios::ate);
    const auto size = static_cast<long long>(check.tellg());
    std::string tail(4, '\0');
    if (check && size >= 4) {
        check.seekg(size - 4);
        check.read(tail.data(), 4);
    }
    if (!check || tail != "EOF\n")
        throw IoError(path, "writing the temporary file failed, expected a complete DXF file");
}

}  // namespace tpsmooth::io::detail::dxf
