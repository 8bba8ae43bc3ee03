// The report in a real browser: `tpsmooth smooth --report` and `bench`-style
// pages rendered by headless Chromium (Debian package chromium, installed by
// `make test`): a screenshot that is not blank, the plots in the DOM after
// the script ran, and no console errors.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <fmt/core.h>
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::uint32_t be32(const std::string& s, std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

struct Browser {
    fs::path dir;
    // Runs chromium on `url` with `mode` (--screenshot=... or --dump-dom),
    // stdout to `out`, the log to `log`. Returns the exit status.
    int run(const std::string& mode, const std::string& url, const fs::path& out, const fs::path& log) const {
        const fs::path profile = dir / fmt::format("profile{}", runs++);
        fs::create_directories(profile);
        const std::string cmd = fmt::format(
            "cd '{}' && timeout 120 chromium --headless --no-sandbox --disable-gpu --no-first-run "
            "--disable-background-networking --disable-component-update --disable-sync --enable-logging=stderr "
            "--v=0 --user-data-dir='{}' --window-size=1400,1000 {} '{}' > '{}' 2> '{}'",
            dir.string(), profile.string(), mode, url, out.string(), log.string());
        return std::system(cmd.c_str());
    }
    mutable int runs = 0;
};

// Console messages Chromium logs with --enable-logging: uncaught errors and
// any console output the page makes (the report's script makes none).
std::string console_errors(const std::string& log) {
    std::string found;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);)
        if (line.find("CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos) found += line + "\n";
    return found;
}

TEST(ReportBrowser, SmoothReportRendersInChromium) {
    ASSERT_EQ(std::system("command -v chromium > /dev/null 2>&1"), 0)
        << "chromium is not installed: the browser test of the HTML report needs the Debian package chromium "
           "(make test installs it; or apt-get install -y --no-install-recommends chromium)";
    Browser b{fs::temp_directory_path() / fmt::format("tpsmooth_browser_test_{}", ::getpid())};
    fs::remove_all(b.dir);
    fs::create_directories(b.dir);
    // Given a report of the paper's test case 2 smoothed within R = 0.125 mm,
    const fs::path report = b.dir / "report.html";
    const std::string make = fmt::format(
        "'{}' smooth '{}/examples/cases/case2-medium.json' -o '{}' -R 0.125 --method paper --report '{}' > '{}' 2>&1",
        TPSMOOTH_CLI, TPSMOOTH_SOURCE_DIR, (b.dir / "out.json").string(), report.string(),
        (b.dir / "cli.txt").string());
    ASSERT_EQ(std::system(make.c_str()), 0) << read(b.dir / "cli.txt");
    const std::string url = "file://" + report.string();

    // when Chromium takes a screenshot of it and of a blank page,
    const fs::path shot = b.dir / "shot.png", blank = b.dir / "blank.png";
    ASSERT_EQ(b.run("--screenshot=" + shot.string(), url, b.dir / "s.out", b.dir / "s.log"), 0)
        << read(b.dir / "s.log");
    ASSERT_EQ(b.run("--screenshot=" + blank.string(), "about:blank", b.dir / "b.out", b.dir / "b.log"), 0)
        << read(b.dir / "b.log");
    // then the screenshot is a 1400 x 1000 PNG with much more in it than a
    // blank page (PNG compresses a uniform page to a few kilobytes).
    const std::string png = read(shot);
    ASSERT_GT(png.size(), 33u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(png.substr(12, 4), "IHDR");
    EXPECT_EQ(be32(png, 16), 1400u);
    EXPECT_EQ(be32(png, 20), 1000u);
    const std::size_t blank_size = read(blank).size();
    EXPECT_GT(png.size(), 4 * blank_size) << "report " << png.size() << " bytes, blank page " << blank_size;
    EXPECT_EQ(console_errors(read(b.dir / "s.log")), "");

    // And the DOM after the script ran holds every plot of the pass.
    ASSERT_EQ(b.run("--dump-dom", url, b.dir / "dom.html", b.dir / "d.log"), 0) << read(b.dir / "d.log");
    const std::string dom = read(b.dir / "dom.html");
    EXPECT_NE(dom.find("data-ready=\"1\""), std::string::npos) << "the report's script did not run to its end";
    for (const char* id : {"plan-1", "kappa-1", "kappa-1-log", "feed-1", "scurve-1", "deviation-1"})
        EXPECT_NE(dom.find(fmt::format("id=\"{}\"", id)), std::string::npos) << id;
    EXPECT_NE(dom.find("class=\"pass shown\""), std::string::npos) << "no pass is shown";
    EXPECT_EQ(console_errors(read(b.dir / "d.log")), "");
    fs::remove_all(b.dir);
}

}  // namespace
