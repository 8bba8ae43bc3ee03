// Files from Windows editors: a UTF-8 byte order mark and CRLF line ends are
// accepted in every text format and read exactly like the plain file (a BOM
// before a CSV's first point once turned that point into a "header" and
// dropped it). Through the real binary: `info --json` is the same.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <fmt/core.h>

#include "support/run_cli.hpp"

namespace fs = std::filesystem;

namespace {

std::string crlf(const std::string& s) {
    std::string out;
    for (const char c : s) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
    return out;
}

}  // namespace

TEST(CliTextEncoding, ByteOrderMarkAndCrlfReadLikeThePlainFile) {
    const fs::path dir = tpsmooth::test::scratch_dir("encoding");
    const std::string data = TPSMOOTH_TEST_DATA;
    const std::vector<std::pair<std::string, std::string>> plain{
        {"points.csv", "0,0\n1,1\n2,0\n3,1\n"},  // no header: the BOM sits right before the first number
        {"header.csv", tpsmooth::test::slurp(data + "/good/points.csv")},
        {"part.ngc", "G21 G90\nG0 X0 Y0\nG1 X10 Y0 F600\nX20 Y5\nX30 Y0\nM2\n"},
        {"quarter.json", tpsmooth::test::slurp(data + "/good/quarter.json")},
        {"lines.dxf", tpsmooth::test::slurp(data + "/dxf/lines.dxf")},
        {"spline.dxf", tpsmooth::test::slurp(data + "/dxf/spline_2d.dxf")},
    };
    for (const auto& [file, text] : plain) {
        const std::string& name = file;  // a lambda captures a variable, not a binding (clang 14)
        SCOPED_TRACE(name);
        const auto read = [&](const std::string& prefix, const std::string& body) {
            const fs::path p = dir / (prefix + name);
            std::ofstream(p, std::ios::binary) << body;
            const auto r = tpsmooth::test::run_cli(fmt::format("info --json '{}'", p.string()));
            EXPECT_EQ(r.status, 0) << prefix << ": " << r.err;
            return r.out;
        };
        const std::string expected = read("plain-", text);
        ASSERT_FALSE(expected.empty());
        EXPECT_EQ(read("bom-", "\xEF\xBB\xBF" + text), expected);
        EXPECT_EQ(read("crlf-", crlf(text)), expected);
        EXPECT_EQ(read("bom-crlf-", "\xEF\xBB\xBF" + crlf(text)), expected);
    }
}
