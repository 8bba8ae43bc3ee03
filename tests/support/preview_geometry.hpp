#pragma once
// LinuxCNC's own geometry of a program (shared/tools/linuxcnc/
// lcnc_preview_dump.py: the AXIS preview's canonical moves) as feed
// polylines in mm, and the largest distance from one program's feed
// geometry to another's.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "support/run_cli.hpp"
#include "tpsmooth/geometry.hpp"

namespace tpsmooth::test {

inline const std::filesystem::path linuxcnc_tools =
    std::filesystem::path(TPSMOOTH_SOURCE_DIR) / ".." / "shared" / "tools" / "linuxcnc";

struct Segment {
    Vec3 a, b;
};

// One T (rapid), L (line) or A (arc) row of a preview dump, from where the
// row before it ended. An arc's values are first, second, centre_first,
// centre_second, turns, axis_end in the order of `plane` (first, second,
// normal axis): the plane whose start and end radii agree.
struct DumpMove {
    std::string tag;
    Vec3 start = Vec3::Zero();
    Vec3 end = Vec3::Zero();
    std::vector<double> v;
    std::array<int, 3> plane{0, 1, 2};
};

// Calls `move` with every T, L and A row of a dump, in order.
inline void for_each_dump_move(const std::string& dump, const std::function<void(const DumpMove&)>& move) {
    std::istringstream in(dump);
    Vec3 at = Vec3::Zero();
    for (std::string line; std::getline(in, line);) {
        std::istringstream row(line);
        DumpMove m;
        long number = 0;
        row >> m.tag >> number;
        for (double x; row >> x;) m.v.push_back(x);
        const auto& v = m.v;
        m.start = at;
        if ((m.tag == "T" || m.tag == "L") && v.size() >= 3) {
            m.end = Vec3(v[0], v[1], v[2]);
        } else if (m.tag == "A" && v.size() >= 6) {
            static constexpr std::array<std::array<int, 3>, 3> planes{{{0, 1, 2}, {2, 0, 1}, {1, 2, 0}}};
            double best_err = std::numeric_limits<double>::infinity();
            for (const auto& p : planes) {
                const double r0 = std::hypot(at[p[0]] - v[2], at[p[1]] - v[3]);
                const double r1 = std::hypot(v[0] - v[2], v[1] - v[3]);
                const double err = std::abs(r0 - r1) / std::max(r1, 1e-9);
                if (err < best_err - 1e-9) best_err = err, m.plane = p;
            }
            m.end[m.plane[0]] = v[0], m.end[m.plane[1]] = v[1], m.end[m.plane[2]] = v[5];
        } else {
            continue;
        }
        move(m);
        at = m.end;
    }
}

// The feed moves (lines, and arcs as chords within 1e-4 mm) of the preview
// dump's rows; rapids only move the start of the next feed.
inline std::vector<Segment> feed_segments(const std::string& dump) {
    std::vector<Segment> out;
    for_each_dump_move(dump, [&](const DumpMove& m) {
        if (m.tag == "L") out.push_back({m.start, m.end});
        if (m.tag != "A") return;
        const auto& v = m.v;
        const auto& best = m.plane;
        const Vec3& at = m.start;
        const double u0 = at[best[0]] - v[2], w0 = at[best[1]] - v[3];
        const double r = std::hypot(u0, w0);
        const double a0 = std::atan2(w0, u0);
        const double a1 = std::atan2(v[1] - v[3], v[0] - v[2]);
        const int turns = static_cast<int>(v[4]);
        double sweep = a1 - a0;
        const double two_pi = 2 * std::numbers::pi;
        if (turns > 0) {
            while (sweep <= 1e-12) sweep += two_pi;
            sweep += (turns - 1) * two_pi;
        } else {
            while (sweep >= -1e-12) sweep -= two_pi;
            sweep += (turns + 1) * two_pi;
        }
        const double step = r > 1e-4 ? 2.0 * std::acos(std::max(-1.0, 1.0 - 1e-4 / r)) : two_pi;
        const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / step)));
        const double h0 = at[best[2]], h1 = v[5];
        Vec3 prev = at;
        for (int k = 1; k <= n; ++k) {
            const double t = static_cast<double>(k) / n;
            Vec3 q;
            q[best[0]] = v[2] + r * std::cos(a0 + t * sweep);
            q[best[1]] = v[3] + r * std::sin(a0 + t * sweep);
            q[best[2]] = h0 + t * (h1 - h0);
            if (k == n) q = m.end;
            out.push_back({prev, q});
            prev = q;
        }
    });
    return out;
}

// |start radius - end radius| of every arc of a preview dump (Grbl refuses
// one over 0.005 mm).
inline std::vector<double> arc_radius_mismatches(const std::string& dump) {
    std::vector<double> out;
    for_each_dump_move(dump, [&](const DumpMove& m) {
        if (m.tag != "A") return;
        const auto& p = m.plane;
        const auto& v = m.v;
        out.push_back(std::abs(std::hypot(m.start[p[0]] - v[2], m.start[p[1]] - v[3]) - std::hypot(v[0] - v[2], v[1] - v[3])));
    });
    return out;
}

// Runs the preview dump on `program` (with T, M6, G43, H and D words
// removed: the preview stops at a tool change and has no tool table, which
// G43 H and G41/G42 D look up). Empty on failure.
inline std::string preview_dump(const std::filesystem::path& program, const std::filesystem::path& work) {
    std::ifstream in(program, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::regex tool_words(R"((^|[^A-Za-z_<])([TtDd]\s*(#<[^>]*>|#?\d+)|[Mm]\s*0*6(?![\d.])|[Gg]\s*43(\.\d)?|[Hh]\s*\d+))");
    std::ostringstream stripped;
    for (std::string line; std::getline(text, line);) stripped << std::regex_replace(line, tool_words, "$1") << '\n';
    const auto copy = work / (program.filename().string() + ".preview.ngc");
    { std::ofstream(copy, std::ios::binary) << stripped.str(); }
    const auto dump = work / (program.filename().string() + ".dump");
    const std::string cmd = "cd '" + linuxcnc_tools.string() + "' && /usr/bin/python3 lcnc_preview_dump.py '" +
                            copy.string() + "' > '" + dump.string() + "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) return {};
    return slurp(dump);
}

// The largest distance from any point of `from` (sampled at `spacing`) to
// the segments of `to`: a grid of cells `cell` wide holds `to`.
class SegmentGrid {
public:
    SegmentGrid(const std::vector<Segment>& segments, double cell) : cell_(cell) {
        for (const Segment& s : segments) {
            const double len = (s.b - s.a).norm();
            const int pieces = std::max(1, static_cast<int>(std::ceil(len / cell_)));
            for (int k = 0; k < pieces; ++k) {
                const Vec3 a = s.a + (s.b - s.a) * (static_cast<double>(k) / pieces);
                const Vec3 b = s.a + (s.b - s.a) * (static_cast<double>(k + 1) / pieces);
                segs_.push_back({a, b});
                grid_[key(0.5 * (a + b))].push_back(segs_.size() - 1);
            }
        }
    }
    // Distance to the nearest segment, searched in the neighbouring cells:
    // exact up to the cell width (a piece is at most a cell long and filed
    // by its midpoint), +inf or an upper bound beyond.
    double distance(const Vec3& p) const {
        double best = std::numeric_limits<double>::infinity();
        const auto c = cell_of(p);
        for (long dx = -1; dx <= 1; ++dx)
            for (long dy = -1; dy <= 1; ++dy)
                for (long dz = -1; dz <= 1; ++dz) {
                    const auto it = grid_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
                    if (it == grid_.end()) continue;
                    for (const std::size_t i : it->second) best = std::min(best, to_segment(p, segs_[i]));
                }
        return best;
    }

private:
    static double to_segment(const Vec3& p, const Segment& s) {
        const Vec3 d = s.b - s.a;
        const double l2 = d.squaredNorm();
        const double t = l2 > 0 ? std::clamp((p - s.a).dot(d) / l2, 0.0, 1.0) : 0.0;
        return (s.a + t * d - p).norm();
    }
    std::array<long, 3> cell_of(const Vec3& p) const {
        return {static_cast<long>(std::floor(p.x() / cell_)), static_cast<long>(std::floor(p.y() / cell_)),
                static_cast<long>(std::floor(p.z() / cell_))};
    }
    static long long pack(long x, long y, long z) {
        return (static_cast<long long>(x & 0x1fffff) << 42) | (static_cast<long long>(y & 0x1fffff) << 21) |
               static_cast<long long>(z & 0x1fffff);
    }
    long long key(const Vec3& p) const {
        const auto c = cell_of(p);
        return pack(c[0], c[1], c[2]);
    }
    double cell_;
    std::vector<Segment> segs_;
    std::unordered_map<long long, std::vector<std::size_t>> grid_;
};

// Largest distance from `from` (its vertices, and points `spacing` apart
// along it) to `to`.
inline double largest_distance(const std::vector<Segment>& from, const SegmentGrid& to, double spacing) {
    double worst = 0.0;
    for (const Segment& s : from) {
        const double len = (s.b - s.a).norm();
        const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
        for (int k = 0; k <= n; ++k) worst = std::max(worst, to.distance(s.a + (s.b - s.a) * (static_cast<double>(k) / n)));
    }
    return worst;
}

// The largest distance from `from` (sampled `spacing` apart) to `to` beyond
// what R allows, where a corner of `from` (a joint turning by more than
// `min_turn`) may have been rounded within R: the arc tangent to both legs
// within R of them leaves the corner's tip R / cos(turn/2) away, and points
// of the legs within R tan(turn/2) / (1 - cos(turn/2)) of the tip less.
// 0 when every point is covered so.
inline double uncovered_beyond_rounding(const std::vector<Segment>& from, const std::vector<Segment>& to, double R,
                                        double spacing, double min_turn_deg = 30.0) {
    struct Tip {
        Vec3 at;
        double reach;    // how far along the legs the rounding goes
        double allowed;  // the distance allowed at the tip
    };
    std::vector<Tip> tips;
    for (std::size_t i = 0; i + 1 < from.size(); ++i) {
        const Segment& a = from[i];
        const Segment& b = from[i + 1];
        if ((a.b - b.a).norm() > 1e-9) continue;
        const Vec3 da = a.b - a.a, db = b.b - b.a;
        if (da.norm() == 0.0 || db.norm() == 0.0) continue;
        const double turn = std::acos(std::clamp(da.normalized().dot(db.normalized()), -1.0, 1.0));
        if (turn * 180.0 / std::numbers::pi <= min_turn_deg) continue;
        const double c = std::cos(turn / 2.0);
        tips.push_back({a.b, R * std::tan(turn / 2.0) / (1.0 - c) + 1e-6, R / c});
    }
    const SegmentGrid near(to, 2 * R);
    std::optional<SegmentGrid> far;
    double worst = 0.0;
    for (const Segment& s : from) {
        const double len = (s.b - s.a).norm();
        const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
        for (int k = 0; k <= n; ++k) {
            const Vec3 p = s.a + (s.b - s.a) * (static_cast<double>(k) / n);
            double d = near.distance(p);
            if (d <= R) continue;
            double allowed = R;
            double widest = 0.0;
            for (const Tip& t : tips) {
                if ((p - t.at).norm() <= t.reach) allowed = std::max(allowed, t.allowed);
                widest = std::max(widest, t.allowed);
            }
            if (!far) far.emplace(to, std::max(2 * R, widest));
            d = std::min(d, far->distance(p));
            worst = std::max(worst, d - allowed);
        }
    }
    return worst;
}

}  // namespace tpsmooth::test
